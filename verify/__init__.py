"""Independent re-check of mtdra's results; it knows nothing of ``mtdra.gr1``, ``mtdra.symbolic``,
``mtdra.strategy`` or ``dd`` (tests/test_independence.py enforces this).

* ``verify.evaluate``: core formulas on explicit valuations (exact and three-valued);
* ``verify.explicit_solver``: brute-force explicit GR(1) solver, the oracle for small games;
* ``verify.strategy_check``: ``check_strategy(data, spec)``, strategy × every environment;
* ``verify.cli`` / ``verify.command``: ``mtdra-verify`` and the ``mtdra verify`` subcommand.
"""
