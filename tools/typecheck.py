"""Run mypy on the package as it installs, then report paths in the source tree.

``grammar/``, ``examples/``, ``exporters/`` and ``verify/`` live at the top of the repository
and install under ``mtdra`` (``[tool.setuptools.package-dir]`` in ``pyproject.toml``). mypy does
not follow setuptools' editable-install import hook, so it would see ``verify/`` as a package
named ``verify``. This script lays the installed layout out as symbolic links in
``build/typecheck/`` (``mtdra/`` with each mapped folder inside it), runs mypy on ``mtdra`` and
``bench`` there, and rewrites each reported file back to its path in the repository.

Usage: ``python tools/typecheck.py [MYPY_ARGS...]``; exits with mypy's code.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
TREE = ROOT / "build" / "typecheck"


def lay_out_tree() -> None:
    """``TREE/mtdra`` holds a link to every entry of ``mtdra/`` and to every folder that
    ``package-dir`` maps to a subpackage; ``TREE/bench`` links to ``bench/``."""
    config = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    mapping: dict[str, str] = config["tool"]["setuptools"]["package-dir"]
    if TREE.exists():
        shutil.rmtree(TREE)
    package = TREE / "mtdra"
    package.mkdir(parents=True)
    for entry in sorted((ROOT / "mtdra").iterdir()):
        if entry.name != "__pycache__":
            (package / entry.name).symlink_to(entry)
    for name, folder in sorted(mapping.items()):
        parent, _, leaf = name.rpartition(".")
        if parent != "mtdra":
            raise SystemExit(f"pyproject.toml: package-dir: {name!r} is not a subpackage of mtdra")
        (package / leaf).symlink_to(ROOT / folder)
    (TREE / "bench").symlink_to(ROOT / "bench")


def source_path(match: re.Match[str]) -> str:
    path = Path(match.group(1))
    real = (TREE / path).resolve() if not path.is_absolute() else path.resolve()
    try:
        return os.path.relpath(real, ROOT)
    except ValueError:
        return str(real)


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
