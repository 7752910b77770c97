"""``python -m mtdra``: the ``mtdra`` program."""

from mtdra.cli import console

console()
