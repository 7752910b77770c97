"""Benchmarks of mtdra against its peers, omega and Slugs (``python -m bench --help``).

Every measurement runs in a fresh process; ``bench.cli`` describes the command, and
``bench.omega_peer`` is the command that runs omega. Importing this package imports nothing else.
"""
