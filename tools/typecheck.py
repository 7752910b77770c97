"""Run mypy on the package as it installs, then report paths in the source tree.

mypy checks ``mtdra`` and ``bench`` in the layout of ``tools/installed_layout.py`` and each
reported file is rewritten back to its path in the repository.

Usage: ``python tools/typecheck.py [MYPY_ARGS...]``; exits with mypy's code.
"""

from __future__ import annotations

import re
import subprocess
import sys

from installed_layout import ROOT, TREE, lay_out_tree, source_path


def main(argv: list[str]) -> int:
    lay_out_tree()
    command = [sys.executable, "-m", "mypy", "--config-file", str(ROOT / "pyproject.toml"),
               "-p", "mtdra", "-p", "bench", *argv]
    done = subprocess.run(command, cwd=TREE, capture_output=True, text=True, check=False)
    for stream, text in ((sys.stdout, done.stdout), (sys.stderr, done.stderr)):
        stream.write(re.sub(r"(?m)^((?:mtdra|bench)/[^:\n]+\.pyi?)(?=:)", source_path, text))
    return done.returncode


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
