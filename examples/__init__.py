"""The example scenarios and specifications, installed as ``mtdra.examples`` (the source folder
is ``examples/``), so that ``mtdra demo`` and ``mtdra reproduce`` find them after ``pip install``.
:func:`mtdra.inputs.example_path` gives a file's path."""
