"""Check the import contracts of ``pyproject.toml`` (``[tool.importlinter]``) with import-linter.

The contracts are checked on the package as it installs (``tools/installed_layout.py``), where
``verify/`` and ``exporters/`` are ``mtdra.verify`` and ``mtdra.exporters``.

Usage: ``python tools/lint_imports.py [LINT_IMPORTS_ARGS...]``; exits with lint-imports' code.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys

from installed_layout import ROOT, TREE, lay_out_tree


def main(argv: list[str]) -> int:
    lay_out_tree()
    program = shutil.which("lint-imports", path=os.path.dirname(sys.executable))
    if program is None:
        sys.stderr.write("lint_imports.py: lint-imports is not installed (pip install "
                         "import-linter)\n")
        return 2
    env = {**os.environ, "PYTHONPATH": str(TREE)}
    command = [program, "--no-cache", "--no-logo", *argv, str(ROOT / "pyproject.toml")]
    return subprocess.run(command, cwd=TREE, env=env, check=False).returncode


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
