"""Reading what a command is given: a spec file (.gr1), or a scenario (.yaml, .yml) that is
turned into a spec on the fly with the integer encoding."""

from __future__ import annotations

import os
from dataclasses import dataclass
from importlib.util import find_spec
from typing import TYPE_CHECKING

from mtdra.spec import GR1Spec, Semantics, parse_spec, read_source

if TYPE_CHECKING:
    from pathlib import Path

    from mtdra.scenario.model import Scenario

SCENARIO_SUFFIXES = (".yaml", ".yml")


def example_path(name: str) -> Path:
    """The path of a file shipped in ``mtdra.examples`` (the repository's ``examples/``), in a
    source checkout and in an installed package alike."""
    from pathlib import Path  # here only: at the top it would lengthen every program's start

    examples = find_spec("mtdra.examples")
    if examples is None or examples.origin is None:
        raise FileNotFoundError("the package mtdra.examples is not installed")
    return Path(examples.origin).parent / name


def is_scenario(path: str | Path) -> bool:
    return os.path.splitext(os.fspath(path))[1].lower() in SCENARIO_SUFFIXES


def spec_text(path: str | Path) -> str:
    """The spec text of ``path``: the file itself, or the spec generated from a scenario."""
    if is_scenario(path):
        # The scenario code (and yaml) is loaded only for a scenario: most runs read a spec.
        from mtdra.scenario.generate import generate_int
        from mtdra.scenario.model import load_scenario

        return generate_int(load_scenario(path))
    return read_source(path)


@dataclass(frozen=True)
class Input:
    """What a command reads: the checked spec, and the semantics its source asks for (a
    scenario's own; Mealy, the standard, for a spec file)."""

    spec: GR1Spec
    semantics: Semantics


def read_input(path: str | Path) -> Input:
    """The spec of a spec file or of a scenario, each file read once."""
    if is_scenario(path):
        from mtdra.scenario.model import load_scenario  # as in spec_text

        return scenario_input(load_scenario(path), path)
    return Input(parse_spec(read_source(path), str(path)), Semantics.MEALY)


def scenario_input(scenario: Scenario, path: str | Path) -> Input:
    """The spec generated from ``scenario`` (read from ``path``) in the integer encoding."""
    from mtdra.scenario.generate import generate_int  # as in spec_text

    return Input(parse_spec(generate_int(scenario), f"<generated from {path}>"),
                 scenario.semantics)


def load_spec_or_scenario(path: str | Path) -> GR1Spec:
    """The checked spec of ``path``."""
    return read_input(path).spec
