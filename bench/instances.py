"""The benchmark instances and their input files.

Two families:

* ``gridN``: the scaling family, an N x N grid with targets ``[1, N/2]``, ``[N/2, N/2]``,
  ``[N/2, 1]`` (halves rounded down), the attacker starting in ``[1, 1]``, one defender in
  ``[N, N]``, both allowed to stay, same-cell capture, four neighbours, Mealy, integer encoding;
* ``paper-ENCODING-SEMANTICS``: the paper's Example 1 (``examples/paper_example1.yaml``) in both
  encodings (``int``, ``onehot``) and both semantics (``mealy``, ``moore``).

Cells are written as ``[row, col]`` lists, the form the scenario reader accepts on every grid
(``P23`` only works below ten rows and columns). ``prepare`` writes, per instance, the scenario,
the spec (with ``mtdra generate``), and what the peers read: the Slugs input (with ``mtdra
export --format slugsin``) and omega's translation (``bench.omega_peer``).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from bench.omega_peer import write_translation
from mtdra.cli import main as mtdra

ROOT = Path(__file__).resolve().parent.parent
PAPER_EXAMPLE = ROOT / "examples" / "paper_example1.yaml"
MIN_GRID = 4
"""The smallest grid whose three targets are distinct cells."""


@dataclass(frozen=True)
class Instance:
    name: str
    family: str
    """``grid`` (the scaling family) or ``paper``."""
    n: int | None
    """The grid's side for the scaling family, None for the paper's example."""
    encoding: str
    semantics: str
    scenario: dict[str, Any]


@dataclass(frozen=True)
class Files:
    """The input files of one instance, all in the instance folder."""

    scenario: Path
    spec: Path
    slugsin: Path | None
    omega: Path | None


def grid_scenario(n: int) -> dict[str, Any]:
    """The scenario of the n x n instance of the scaling family (see the module docstring)."""
    if n < MIN_GRID:
        raise ValueError(f"grid size {n}: the scaling family needs n >= {MIN_GRID}")
    half = n // 2
    return {
        "name": f"grid{n}",
        "grid": {"rows": n, "cols": n, "cell_width": 1.0, "cell_height": 1.0},
        "targets": [[1, half], [half, half], [half, 1]],
        "attacker": {"start": [1, 1]},
        "defenders": [{"start": [n, n]}],
        "obstacles": [],
        "rules": {"defender_may_stay": True, "attacker_may_stay": True,
                  "capture": "same_cell", "neighbourhood": 4},
        "optimal_rules": {"enabled": False, "alpha": 1.0, "beta": 5.0},
        "semantics": "mealy",
        "vmax": 1.0,
    }


def grid_instances(sizes: list[int]) -> list[Instance]:
    return [Instance(f"grid{n}", "grid", n, "int", "mealy", grid_scenario(n))
            for n in sorted(set(sizes))]


def paper_instances(example: Path = PAPER_EXAMPLE) -> list[Instance]:
    base = yaml.safe_load(example.read_text(encoding="utf-8"))
    out = []
    for encoding in ("int", "onehot"):
        for semantics in ("mealy", "moore"):
            scenario = dict(base, semantics=semantics)
            out.append(Instance(f"paper-{encoding}-{semantics}", "paper", None, encoding,
                                semantics, scenario))
    return out


def scenario_text(instance: Instance) -> str:
    header = (f"# Benchmark instance {instance.name}, written by python -m bench.\n"
              f"# Encoding {instance.encoding}, semantics {instance.semantics}.\n")
    body = yaml.safe_dump(instance.scenario, sort_keys=False, default_flow_style=None)
    return header + body


def prepare(instance: Instance, folder: Path, *, slugs: bool, omega: bool) -> Files:
    """Write the input files of ``instance`` into ``folder``; the peers' files only if asked.

    The spec and the Slugs file are written by the ``mtdra`` command line, in this process.
    Raises ``RuntimeError`` if a command fails (a bug of the generator, not of the user).
    """
    folder.mkdir(parents=True, exist_ok=True)
    scenario = folder / f"{instance.name}.yaml"
    scenario.write_text(scenario_text(instance), encoding="utf-8")
    spec = folder / f"{instance.name}.gr1"
    _check(mtdra(["generate", str(scenario), "--encoding", instance.encoding, "-o", str(spec)]),
           "generate", scenario)
    slugsin = None
    if slugs:
        slugsin = folder / f"{instance.name}.slugsin"
        _check(mtdra(["export", str(spec), "--format", "slugsin", "-o", str(slugsin)]),
               "export --format slugsin", spec)
    omega_file = None
    if omega:
        omega_file = folder / f"{instance.name}.omega.json"
        write_translation(spec, instance.semantics, omega_file)
    return Files(scenario, spec, slugsin, omega_file)


def _check(code: int, what: str, path: Path) -> None:
    if code != 0:
        raise RuntimeError(f"mtdra {what} {path} exited {code}")
