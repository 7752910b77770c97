"""Independent re-check of mtdra's results; it knows nothing of ``mtdra.gr1``, ``mtdra.symbolic``,
``mtdra.strategy`` or ``dd`` (only the symbolic mode, ``mtdra.verify.symbolic_check``, loads
``dd``), and it does not import ``mtdra.exporters``: what the two share, the strategy file reader
and Slugs' names, is in ``mtdra.formats`` (tests/cli/test_independence.py enforces all this).

* ``mtdra.verify.evaluate``: core formulas on explicit valuations (exact and three-valued);
* ``mtdra.verify.explicit_solver``: brute-force explicit GR(1) solver, the oracle for small games;
* ``mtdra.verify.strategy_check``: ``check_strategy(data, spec)``, strategy × every environment;
* ``mtdra.verify.cli`` / ``mtdra.verify.command``: ``mtdra-verify`` and the ``mtdra verify``
  subcommand.
"""
