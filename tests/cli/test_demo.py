"""``mtdra demo``: every stage gives its expected answer and every listed artefact exists."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest


@pytest.mark.slow
def test_demo_runs_end_to_end(tmp_path: Path) -> None:
    out = tmp_path / "out"
    result = subprocess.run([sys.executable, "-m", "mtdra.cli", "demo", "--out", str(out)],
                            capture_output=True, text=True, check=False)
    assert result.returncode == 0, result.stdout + result.stderr
    assert "FAILED" not in result.stdout
    listed = [Path(line.split()[-1]) for line in
              result.stdout.split("summary: every artefact of this run\n")[1].splitlines()
              if line.startswith("  ")]
    assert len(listed) > 40
    for path in listed:
        assert path.is_file(), path
        # A command's log may be empty (generate -o prints nothing); every artefact is not.
        assert path.suffix == ".log" or path.stat().st_size > 0, path
    names = {p.name for p in listed}
    for expected in ("strategy.json", "counterstrategy.json", "paper_example1.slugsin",
                     "paper_example1.structuredslugs", "closed_loop.smv", "closed_loop.pml",
                     "fig3_trajectories.png", "run.gif", "verify.txt"):
        assert expected in names
    assert "verified" in (out / "verify.txt").read_text(encoding="utf-8")
    assert "unrealizable" in (out / "synth_defender_may_stay.txt").read_text(encoding="utf-8")
