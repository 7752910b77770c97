"""The DSL grammar, installed as ``mtdra.grammar`` (the source folder is ``grammar/``)."""
