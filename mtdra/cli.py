"""The ``mtdra`` command line.

Exit codes, for every subcommand: 0 success, 1 a negative answer (unrealizable, verification
failed), 2 bad input or usage. User errors are printed as ``file:line:col: error: ...`` without
a traceback.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Sequence
from importlib import import_module

from mtdra.errors import MtdraError

EXIT_OK = 0
EXIT_NEGATIVE = 1
EXIT_USAGE = 2

# Each module named here has ``register(subparsers) -> None``, which adds its subcommand and sets
# ``func`` (``args -> int``) as the parser default.
COMMAND_MODULES = (
    "mtdra.commands.check",
    "mtdra.commands.demo",
    "mtdra.commands.export",
    "mtdra.commands.game",
    "mtdra.commands.generate",
    "mtdra.commands.importer",
    "mtdra.commands.plot",
    "mtdra.commands.reproduce",
    "mtdra.commands.simulate",
    "mtdra.commands.synth",
    "verify.command",
)


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # type: ignore[override]
        self.print_usage(sys.stderr)
        sys.stderr.write(f"{self.prog}: error: {message}\n")
        raise SystemExit(EXIT_USAGE)


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="mtdra", description=__doc__.splitlines()[0] if __doc__ else None)
    subparsers = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    for module_name in COMMAND_MODULES:
        import_module(module_name).register(subparsers)
    return parser


def run(func: Callable[[argparse.Namespace], int], args: argparse.Namespace) -> int:
    """Run one subcommand, turning user errors into a message and exit code 2."""
    try:
        return func(args)
    except MtdraError as error:
        sys.stderr.write(f"{error}\n")
        return EXIT_USAGE
    except BrokenPipeError:
        return EXIT_OK


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    return run(args.func, args)


if __name__ == "__main__":
    raise SystemExit(main())
