"""Reading what a command is given: a spec file (.gr1), or a scenario (.yaml, .yml) that is
turned into a spec on the fly with the integer encoding."""

from __future__ import annotations

import os
from typing import TYPE_CHECKING

from mtdra.process import input_read
from mtdra.spec import GR1Spec, Semantics, parse_spec, read_source

if TYPE_CHECKING:
    from pathlib import Path

SCENARIO_SUFFIXES = (".yaml", ".yml")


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
    """The checked spec of ``path``. For the programs this is the end of starting up
    (``mtdra.process.input_read``)."""
    name = str(path)
    label = f"<generated from {name}>" if is_scenario(path) else name
    spec = parse_spec(spec_text(path), label)
    input_read()
    return spec


def default_semantics(path: str | Path) -> Semantics:
    """The semantics a scenario asks for; Mealy (the standard) for a spec file."""
    if is_scenario(path):
        from mtdra.scenario.model import load_scenario

        return load_scenario(path).semantics
    return Semantics.MEALY
