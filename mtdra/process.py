"""How mtdra's command-line programs start and end.

A short run is mostly fixed cost: of the 0.14 s a 16 x 16 verdict took, the solve was 0.025 s.
Three parts of that fixed cost are the interpreter's own housekeeping, which a program that
runs once and exits does not need, or need not do again in every run:

* **The cyclic garbage collector while starting up.** Importing modules, making classes and
  parsing the input make tens of thousands of objects, which all live until the end. The
  collector runs every 700 new objects and, from time to time, walks everything made so far,
  looking for garbage that is not there. :func:`run_program` lets it run a hundred times less
  often until the program has read its input (:func:`input_read`). Then what exists is frozen
  (``gc.freeze``: left out of every later collection) and the usual thresholds come back.
  Garbage in reference cycles that exists at that point stays: on ``mtdra synth``, 57 objects
  that argparse leaves (help formatters and their sections). Collecting once before freezing
  would free them, at the price of most of the gain. ``mtdra synth`` imports dd before it
  reads its input, for the same reason (``mtdra.symbolic.load_dd``).
* **Compiling the methods of dataclasses.** ``dataclasses`` compiles them from text whenever a
  module that defines one is imported; :func:`run_program` keeps the compiled code in the
  cache folder (``mtdra.dataclass_code``).
* **Taking the interpreter apart at exit.** Python frees every module and object one by one and
  collects once more before it exits; the system gets the memory back with the process anyway.
  :func:`run_program` runs the exit handlers (``atexit``: the removal of temporary folders,
  logging's last flush), flushes standard output and error, and ends the process
  (``os._exit``). Every file mtdra writes is closed before that (written aside and renamed, in
  ``with`` blocks).

Measured on the 16 x 16 verdict (``mtdra synth grid16.gr1``), 50 fresh runs of each,
interleaved, medians: 155 ms with neither, 135 ms with the collector's change alone, 129 ms
with the quick exit alone, 128 ms with both; the code before this module, 152 ms. (The host
was busy; an earlier run of the code before and after gave 144 and 117 ms.)

Only the programs' entry points use this; ``main(argv)``, which the tests call in their own
process, does none of it, and :func:`input_read` does nothing there.
"""

from __future__ import annotations

import atexit
import contextlib
import gc
import os
import sys
from collections.abc import Callable
from typing import NoReturn

from mtdra.dataclass_code import CodeCache

STARTUP_THRESHOLD = 70_000
"""New objects between two runs of the collector's youngest generation while starting up
(Python's default: 700)."""

_usual_thresholds: tuple[int, ...] | None = None


def run_program(main: Callable[[], int]) -> NoReturn:
    """Run a program's ``main`` (which returns its exit code) and end the process with that
    code, without the interpreter's teardown. ``SystemExit`` (argparse's ``--help`` and usage
    errors) gives its code as usual. Any other exception propagates: Python prints the
    traceback and exits the usual way."""
    global _usual_thresholds
    _usual_thresholds = gc.get_threshold()
    gc.set_threshold(STARTUP_THRESHOLD, *_usual_thresholds[1:])
    CodeCache.in_cache_folder().install()
    try:
        code = main()
    except SystemExit as stop:
        code = _exit_code(stop.code)
    _end(code)


def input_read() -> None:
    """Say that the program has read its input: everything made so far is frozen and the
    collector's thresholds are the usual ones again. Does nothing outside :func:`run_program`,
    and after its first call."""
    global _usual_thresholds
    if _usual_thresholds is None:
        return
    gc.freeze()
    gc.set_threshold(*_usual_thresholds)
    _usual_thresholds = None


def _exit_code(code: object) -> int:
    # As Python reads SystemExit's argument: None is success, an integer is the code, anything
    # else is printed on standard error and gives 1.
    if code is None:
        return 0
    if isinstance(code, int):
        return code
    sys.stderr.write(f"{code}\n")
    return 1


def _end(code: int) -> NoReturn:
    if _threads_running():
        sys.exit(code)  # the usual exit waits for them
    # What the interpreter itself calls at exit; private by name, in every Python 3 (typeshed
    # declares it).
    atexit._run_exitfuncs()
    for stream in (sys.stdout, sys.stderr):
        # A closed pipe or stream: nothing more can be written there.
        with contextlib.suppress(OSError, ValueError):
            stream.flush()
    os._exit(code)


def _threads_running() -> bool:
    threading = sys.modules.get("threading")
    return threading is not None and threading.active_count() > 1
