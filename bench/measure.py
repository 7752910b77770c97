"""One measured run of a command in a fresh process: wall time, peak memory, exit code.

The wall time is taken with ``time.perf_counter`` from just before the process is started to
just after it has ended. The peak memory is the resident set size of that one child, from the
resource usage ``os.wait4`` returns when it reaps the child (``ru_maxrss``), so it does not add
up earlier children. A run that exceeds its time limit is killed with its whole process group
and marked as timed out.

One trap: on Linux a child's ``ru_maxrss`` starts at the peak memory of the process that
started it (the kernel keeps the high-water mark of the memory the child had before ``exec``,
which is the parent's). The benchmark runner has mtdra and matplotlib loaded, more than Slugs
needs for a whole run. So the runner does not start the children itself: ``Measurer`` starts a
small helper process (``python -S -m bench.measure``, this module and the standard library
only) once, and the helper starts and measures every run. The helper's own peak is the floor
of every reported peak (its size is in ``docs/performance.md``).
"""

from __future__ import annotations

import contextlib
import json
import os
import resource
import signal
import subprocess
import sys
import threading
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path


@dataclass(frozen=True)
class Measurement:
    seconds: float
    """Wall time of the run; for a timed-out run, the time until it was killed."""
    peak_rss_mib: float
    """Peak resident set size of the child in MiB (2**20 bytes)."""
    exit_code: int
    """The child's exit code; minus the signal number if a signal ended it."""
    timed_out: bool


def _rss_mib(ru_maxrss: int) -> float:
    # Linux reports kibibytes, macOS bytes.
    return ru_maxrss / 2**20 if sys.platform == "darwin" else ru_maxrss / 2**10


def _wait(pid: int, lock: threading.Lock,
          state: dict[str, bool]) -> tuple[int, resource.struct_rusage]:
    """Wait for the child to end and reap it; its wait status and resource usage.

    Before it is reaped, what is left of its process group (children of the child) is killed.
    """
    if hasattr(os, "waitid"):
        # Wait for the end without reaping, so that the process number stays ours ...
        os.waitid(os.P_PID, pid, os.WEXITED | os.WNOWAIT)
        with lock:
            state["exited"] = True
            _kill_group(pid)
        # ... then reap it and read its resource usage.
        _, status, usage = os.wait4(pid, 0)
        return status, usage
    while True:  # no waitid (macOS): poll, reaping only under the lock
        with lock:
            done, status, usage = os.wait4(pid, os.WNOHANG)
            if done:
                state["exited"] = True
                return status, usage
        time.sleep(0.001)


def _kill_group(pid: int) -> None:
    with contextlib.suppress(ProcessLookupError, PermissionError):
        os.killpg(pid, signal.SIGKILL)


def run_measured(command: Sequence[str], *, timeout: float | None, stdout: Path, stderr: Path,
                 env: Mapping[str, str] | None = None, cwd: Path | None = None) -> Measurement:
    """Run ``command`` with its output going to the files ``stdout`` and ``stderr``."""
    stdout.parent.mkdir(parents=True, exist_ok=True)
    stderr.parent.mkdir(parents=True, exist_ok=True)
    with stdout.open("wb") as out, stderr.open("wb") as err:
        started = time.perf_counter()
        child = subprocess.Popen(list(command), stdin=subprocess.DEVNULL, stdout=out, stderr=err,
                                 env=None if env is None else dict(env), cwd=cwd,
                                 start_new_session=True)
        # The killer may only signal the child while it has not been reaped, so that it never
        # signals a process that reused the number; the lock and the flag guarantee that.
        lock = threading.Lock()
        state = {"exited": False, "killed": False}

        def kill() -> None:
            with lock:
                if not state["exited"]:
                    state["killed"] = True
                    _kill_group(child.pid)

        timer = threading.Timer(timeout, kill) if timeout is not None else None
        if timer is not None:
            timer.daemon = True
            timer.start()
        try:
            status, usage = _wait(child.pid, lock, state)
            elapsed = time.perf_counter() - started
        except BaseException:
            kill()
            child.wait()
            raise
        finally:
            if timer is not None:
                timer.cancel()
        code = os.waitstatus_to_exitcode(status)
        child.returncode = code  # reaped here, so that Popen does not wait for it again
    return Measurement(seconds=elapsed, peak_rss_mib=_rss_mib(usage.ru_maxrss), exit_code=code,
                       timed_out=state["killed"])


class Measurer:
    """Runs commands through the helper process (see the module docstring); a context manager.

    ``measure`` has the arguments of ``run_measured`` and returns the same ``Measurement``.
    """

    def __init__(self) -> None:
        root = str(Path(__file__).resolve().parent.parent)
        env = dict(os.environ)
        env["PYTHONPATH"] = os.pathsep.join(p for p in (root, env.get("PYTHONPATH", "")) if p)
        self._helper = subprocess.Popen([sys.executable, "-S", "-m", "bench.measure"],
                                        stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                        env=env, text=True, encoding="utf-8")

    def measure(self, command: Sequence[str], *, timeout: float | None, stdout: Path,
                stderr: Path, env: Mapping[str, str] | None = None,
                cwd: Path | None = None) -> Measurement:
        assert self._helper.stdin is not None and self._helper.stdout is not None
        request = {"command": list(command), "timeout": timeout, "stdout": str(stdout),
                   "stderr": str(stderr), "env": None if env is None else dict(env),
                   "cwd": None if cwd is None else str(cwd)}
        self._helper.stdin.write(json.dumps(request) + "\n")
        self._helper.stdin.flush()
        reply = self._helper.stdout.readline()
        if not reply:
            raise RuntimeError("the measuring helper process ended unexpectedly")
        answer = json.loads(reply)
        if "error" in answer:
            raise RuntimeError(f"the measuring helper failed: {answer['error']}")
        return Measurement(**answer)

    def close(self) -> None:
        if self._helper.stdin is not None:
            self._helper.stdin.close()
        self._helper.wait()
        if self._helper.stdout is not None:
            self._helper.stdout.close()

    def __enter__(self) -> Measurer:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def serve() -> None:
    """The helper's loop: one JSON request per line on standard input, one JSON answer per
    line on standard output, until standard input ends."""
    for line in sys.stdin:
        request = json.loads(line)
        try:
            m = run_measured(request["command"], timeout=request["timeout"],
                             stdout=Path(request["stdout"]), stderr=Path(request["stderr"]),
                             env=request["env"],
                             cwd=None if request["cwd"] is None else Path(request["cwd"]))
            answer: dict[str, object] = {
                "seconds": m.seconds, "peak_rss_mib": m.peak_rss_mib,
                "exit_code": m.exit_code, "timed_out": m.timed_out}
        except OSError as error:  # the command cannot be started: a failed run, exit code 127
            Path(request["stderr"]).write_text(f"{request['command'][0]}: {error}\n",
                                               encoding="utf-8")
            answer = {"seconds": 0.0, "peak_rss_mib": 0.0, "exit_code": 127,
                      "timed_out": False}
        sys.stdout.write(json.dumps(answer) + "\n")
        sys.stdout.flush()


if __name__ == "__main__":
    serve()
