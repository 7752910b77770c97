"""A sweep stopped by a signal (SIGTERM, Ctrl-C's SIGINT) ends its workers at once instead of
waiting for the points they hold, keeps every row that arrived, and exits with the signal's
code; the next run computes only what is missing."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from sweep_files import write

from mtdra.sweep.store import RESULTS, Store

SLOW_AND_FAST = """\
base: small.yaml
mode: zip
axes:
  grid.rows: [24, 4]
  grid.cols: [24, 4]
set: {rules.capture: swap}
"""
"""Two points: a 24 x 24 grid that takes far longer than the test waits, even on a quiet
machine, so that it is still being solved when the signal comes, and a 4 x 4 one that takes a
fraction of a second."""


def _wait_for_rows(results: Path, count: int, process: subprocess.Popen[bytes]) -> None:
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and process.poll() is None:
        if results.exists() and results.read_bytes().count(b"\n") >= count:
            return
        time.sleep(0.05)
    raise AssertionError(f"{count} row(s) did not arrive in {results}")


@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGINT])
def test_a_signal_ends_the_pool_at_once_and_keeps_the_rows_that_arrived(
        tmp_path: Path, signum: int) -> None:
    path = write(tmp_path, SLOW_AND_FAST)
    out = tmp_path / "out"
    # A shell starts background jobs with SIGINT ignored, and Python then leaves it ignored:
    # the child gets the default disposition back, as a program run from a terminal has it.
    process = subprocess.Popen(
        [sys.executable, "-m", "mtdra", "sweep", str(path), "-o", str(out), "--workers", "2",
         "--no-figures", "--no-progress"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, env={**os.environ, "PYTHONPATH": ""},
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    try:
        _wait_for_rows(out / RESULTS, 1, process)
        sent = time.monotonic()
        process.send_signal(signum)
        _, err = process.communicate(timeout=30)
        took = time.monotonic() - sent
    finally:
        if process.poll() is None:
            process.kill()
            process.wait()
    assert process.returncode == 128 + signum, err
    # Waiting for the slow point took 11 s and more; ending the workers takes well under a
    # second on a quiet machine, and the bound leaves room for a busy one.
    assert took < 8, f"the sweep took {took:.1f} s to stop: {err!r}"
    (row,) = Store(out).load().values()
    assert row["index"] == 1 and row["verdict"] == "unrealizable"
    summary = (out / "summary.csv").read_text(encoding="utf-8").splitlines()
    assert len(summary) == 2 and summary[1].startswith("1,4,4,")


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
def test_a_signal_ends_the_child_processes_of_limited_points_too(tmp_path: Path) -> None:
    path = write(tmp_path, SLOW_AND_FAST)
    out = tmp_path / "out"
    mark = f"mtdra-sweep-test-{os.getpid()}-{time.monotonic_ns()}"
    process = subprocess.Popen(
        [sys.executable, "-m", "mtdra", "sweep", str(path), "-o", str(out), "--workers", "2",
         "--time-limit", "600", "--no-figures", "--no-progress"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE,
        env={**os.environ, "PYTHONPATH": "", "MTDRA_TEST_MARK": mark})
    try:
        _wait_for_rows(out / RESULTS, 1, process)
        assert _marked(mark) >= 2  # the sweep, its workers, the slow point's child
        process.send_signal(signal.SIGTERM)
        _, err = process.communicate(timeout=30)
    finally:
        if process.poll() is None:
            process.kill()
            process.wait()
    assert process.returncode == 128 + signal.SIGTERM, err
    deadline = time.monotonic() + 5
    while _marked(mark) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert _marked(mark) == 0


def _marked(mark: str) -> int:
    """Processes whose environment holds ``mark`` (this test's sweep and its descendants)."""
    found = 0
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            if f"MTDRA_TEST_MARK={mark}".encode() in (entry / "environ").read_bytes():
                found += 1
        except OSError:
            continue
    return found
