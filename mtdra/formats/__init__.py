"""The file formats and names that the verifier (``mtdra.verify``) and the exporters
(``mtdra.exporters``) both read, so that neither imports the other.

* ``mtdra.formats.values``: the values of spec variables as files hold them;
* ``mtdra.formats.strategy_file``: strategy.json (version 1) read into checked, typed records;
* ``mtdra.formats.slugs_names``: Slugs' names for our variables and for the bits of integers.

This package imports only ``mtdra.errors``, ``mtdra.readers``, ``mtdra.spec`` and the standard
library: nothing of the solver, the verifier or the exporters (tests/cli/test_independence.py
enforces this).
"""
