"""The package as users install it: the wheel built from the sdist holds ``mtdra`` and nothing
else at the top level, carries its examples, grammar and schema, and works from another folder:
``--version``, the programs, and the README's Python API example.

The wheel is built once per session (``python -m build``, which also proves that the sdist holds
everything the wheel needs) and installed with ``pip --target`` into a temporary folder; the
dependencies come from the test environment.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
import zipfile
from email.parser import Parser
from pathlib import Path

import pytest

import mtdra

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def wheel(tmp_path_factory: pytest.TempPathFactory) -> Path:
    dist = tmp_path_factory.mktemp("dist")
    done = subprocess.run([sys.executable, "-m", "build", "--outdir", str(dist), str(ROOT)],
                          capture_output=True, text=True, check=False)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    # Warnings of the project's own configuration (not those of an editable install).
    assert "BuildBackendWarning" not in done.stderr + done.stdout
    wheels = sorted(dist.glob("mtdra-*.whl"))
    assert len(wheels) == 1
    return wheels[0]


@pytest.fixture(scope="module")
def installed(wheel: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    target = tmp_path_factory.mktemp("site")
    subprocess.run([sys.executable, "-m", "pip", "install", "--quiet", "--no-deps",
                    "--no-index", "--target", str(target), str(wheel)], check=True)
    return target


def _run(installed: Path, cwd: Path, *argv: str) -> subprocess.CompletedProcess[str]:
    """Run this interpreter with the installed wheel first on the path, from ``cwd`` (never the
    checkout), without the script's folder on the path (-P)."""
    env = {**os.environ, "PYTHONPATH": str(installed)}
    return subprocess.run([sys.executable, "-P", *argv], cwd=cwd, env=env,
                          capture_output=True, text=True, check=False)


@pytest.mark.slow
def test_the_wheel_installs_one_top_level_package_with_its_data(wheel: Path) -> None:
    names = zipfile.ZipFile(wheel).namelist()
    tops = {n.split("/")[0] for n in names if not n.split("/")[0].endswith(".dist-info")}
    assert tops == {"mtdra"}
    for needed in ("mtdra/py.typed", "mtdra/grammar/mtdra.lark",
                   "mtdra/schema/strategy.schema.json", "mtdra/examples/paper_example1.yaml",
                   "mtdra/examples/defender_may_stay.yaml", "mtdra/examples/paper_example1.gr1",
                   "mtdra/verify/cli.py", "mtdra/exporters/registry.py"):
        assert needed in names
    assert not any(n.startswith(("mtdra/bench", "mtdra/tests")) for n in names)
    assert any(re.fullmatch(r"mtdra-[^/]+\.dist-info/licenses/LICENSE", n) for n in names)


@pytest.mark.slow
def test_the_wheel_metadata_names_the_version_licence_and_programs(wheel: Path) -> None:
    archive = zipfile.ZipFile(wheel)
    info = next(n for n in archive.namelist() if n.endswith(".dist-info/METADATA"))
    metadata = Parser().parsestr(archive.read(info).decode())
    assert metadata["Version"] == mtdra.__version__
    assert metadata["License-Expression"] == "BSD-3-Clause"
    points = archive.read(info.replace("METADATA", "entry_points.txt")).decode()
    assert "mtdra = mtdra.cli:console" in points
    assert "mtdra-verify = mtdra.verify.cli:console" in points


@pytest.mark.slow
def test_the_installed_package_runs_from_another_folder(installed: Path, tmp_path: Path) -> None:
    done = _run(installed, tmp_path, "-m", "mtdra", "--version")
    assert (done.returncode, done.stdout) == (0, f"mtdra {mtdra.__version__}\n")
    done = _run(installed, tmp_path, "-c",
                "import importlib.util as u, mtdra, mtdra.verify.cli\n"
                "print(mtdra.__file__)\n"
                "print([n for n in ('verify', 'exporters', 'bench', 'grammar', 'examples')"
                " if u.find_spec(n)])")
    assert done.returncode == 0, done.stderr
    where, stray = done.stdout.splitlines()
    assert Path(where).is_relative_to(installed)
    assert stray == "[]"
    example = _run(installed, tmp_path, "-c",
                   "import mtdra; print(mtdra.example_path('paper_example1.yaml'))")
    scenario = example.stdout.strip()
    assert Path(scenario).is_relative_to(installed)
    done = _run(installed, tmp_path, "-m", "mtdra", "synth", scenario, "-o", "s.json")
    assert done.returncode == 0, done.stderr
    done = _run(installed, tmp_path, "-m", "mtdra.verify.cli", "s.json")
    assert (done.returncode, done.stdout.split(":")[0]) == (0, "verified")


@pytest.mark.slow
def test_the_readme_api_example_runs_on_the_installed_package(installed: Path,
                                                              tmp_path: Path) -> None:
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    found = re.search(r"^## Python API\n.*?^```python\n(.*?)^```", readme, re.S | re.M)
    assert found is not None
    done = _run(installed, tmp_path, "-c", found.group(1))
    assert done.returncode == 0, done.stderr
    assert done.stdout.startswith("verified: 180 states")
    assert (tmp_path / "strategy.json").is_file()


def test_the_api_names_are_the_documented_ones() -> None:
    import mtdra.api

    assert set(mtdra.__all__) - {"__version__"} == set(mtdra._HOMES)
    assert set(mtdra.api.__all__) <= set(mtdra.__all__)
    for name in mtdra.__all__:
        assert getattr(mtdra, name) is not None
    with pytest.raises(AttributeError):
        _ = mtdra.no_such_name  # type: ignore[attr-defined]
