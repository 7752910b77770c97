"""Reading what a command is given: a spec file (.gr1), or a scenario (.yaml, .yml) that is
turned into a spec on the fly with the integer encoding."""

from __future__ import annotations

import os
from typing import TYPE_CHECKING

from mtdra.spec import GR1Spec, Semantics, parse_spec, read_source

if TYPE_CHECKING:
    from pathlib import Path

SCENARIO_SUFFIXES = (".yaml", ".yml")


def example_path(name: str) -> Path:
    """The path of a file shipped in ``mtdra.examples`` (the repository's ``examples/``), in a
    source checkout and in an installed package alike."""
    from importlib.util import find_spec
    from pathlib import Path

    examples = find_spec("mtdra.examples")
    if examples is None or examples.origin is None:
        raise FileNotFoundError("the package mtdra.examples is not installed")
    return Path(examples.origin).parent / name


def is_scenario(path: str | Path) -> bool:
    return os.path.splitext(os.fspath(path))[1].lower() in SCENARIO_SUFFIXES


def spec_text(path: str | Path) -> str:
    """The spec text of ``path``: the file itself, or the spec generated from a scenario."""
    if is_scenario(path):
        from mtdra.scenario.generate import generate_int
        from mtdra.scenario.model import load_scenario

        return generate_int(load_scenario(path))
    return read_source(path)


def load_spec_or_scenario(path: str | Path) -> GR1Spec:
    """The checked spec of ``path``."""
    name = str(path)
    label = f"<generated from {name}>" if is_scenario(path) else name
    return parse_spec(spec_text(path), label)


def default_semantics(path: str | Path) -> Semantics:
    """The semantics a scenario asks for; Mealy (the standard) for a spec file."""
    if is_scenario(path):
        from mtdra.scenario.model import load_scenario

        return load_scenario(path).semantics
    return Semantics.MEALY
