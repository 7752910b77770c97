"""One module per subcommand of ``mtdra``."""
