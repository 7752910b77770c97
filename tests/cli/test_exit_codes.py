"""The exit code of ``mtdra synth`` is the verdict, wherever its output goes.

For random specs, the program's exit code equals the explicit reference solver's verdict (0
realizable, 1 unrealizable) whether standard output is a file or a pipe read to the end; when
the pipe's reader has gone, the report cannot be written and the code is 2 whatever the
verdict, so a closed output never passes for an answer.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

from gen import gr1_specs
from hypothesis import HealthCheck, assume, given, settings
from profiles import examples

from mtdra.errors import SpecError
from mtdra.spec import parse_spec, print_expr
from mtdra.spec.gr1spec import GR1Spec, Kind
from mtdra.verify.explicit_solver import explicit_realizable


def spec_text(spec: GR1Spec) -> str:
    """``spec`` written in the DSL."""
    lines = []
    for v in spec.variables:
        lines.append(f"{v.owner.value} {v.name}" + ("" if v.is_bool else f" : {v.lo}..{v.hi}"))
    for part in spec.parts:
        body = print_expr(part.formula)
        formula = {Kind.INIT: body, Kind.SAFETY: f"G ({body})",
                   Kind.LIVENESS: f"G F ({body})"}[part.kind]
        lines.append(f"{part.side.value} {formula}")
    return "\n".join(lines) + "\n"


def _synth(spec: Path, stdout: str) -> int:
    argv = [sys.executable, "-m", "mtdra", "synth", str(spec), "-v"]
    if stdout == "file":
        with open(spec.with_suffix(".out"), "w") as out:
            return subprocess.run(argv, stdout=out, stderr=subprocess.DEVNULL,
                                  check=False).returncode
    if stdout == "pipe":
        return subprocess.run(argv, capture_output=True, check=False).returncode
    process = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL)
    assert process.stdout is not None
    process.stdout.close()
    return process.wait(timeout=120)


@settings(max_examples=examples(15), deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(spec=gr1_specs())
def test_the_exit_code_is_the_verdict_wherever_output_goes(spec: GR1Spec,
                                                           tmp_path: Path) -> None:
    text = spec_text(spec)
    try:  # the generator may compare with literals outside a domain, which the checker refuses
        parse_spec(text)
    except SpecError:
        assume(False)
    path = tmp_path / "random.gr1"
    path.write_text(text, encoding="utf-8")
    verdict = 0 if explicit_realizable(spec) else 1
    assert _synth(path, "file") == verdict
    assert _synth(path, "pipe") == verdict
    assert _synth(path, "closed") == 2
