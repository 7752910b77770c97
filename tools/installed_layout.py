"""The package as it installs, laid out as symbolic links, for tools that read source trees.

``grammar/``, ``examples/``, ``exporters/`` and ``verify/`` live at the top of the repository
and install under ``mtdra`` (``[tool.setuptools.package-dir]`` in ``pyproject.toml``). Tools
that find modules by walking folders (mypy, import-linter) do not follow setuptools'
editable-install import hook, so they would see ``verify/`` as a package named ``verify``.
:func:`lay_out_tree` builds ``build/installed/``: ``mtdra/`` with each mapped folder inside it,
and ``bench/``; :func:`source_path` maps a path in it back to the repository.
"""

from __future__ import annotations

import os
import re
import shutil
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
TREE = ROOT / "build" / "installed"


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
