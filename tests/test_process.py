"""How the programs start and end (``mtdra.process``): each program runs in a fresh interpreter
with its output on pipes, as a user's shell or script would see it."""

from __future__ import annotations

import gc
import os
import subprocess
import sys
import textwrap

from mtdra.process import STARTUP_THRESHOLD, input_read


def _program(body: str) -> subprocess.CompletedProcess[str]:
    code = "from mtdra.process import run_program, input_read\n" + textwrap.dedent(body)
    # Buffered output, as by default: what a missing flush would lose.
    env = {k: v for k, v in os.environ.items() if k != "PYTHONUNBUFFERED"}
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=60, env=env)


def test_the_exit_code_and_all_buffered_output_get_out() -> None:
    # Much more than a pipe's buffer, then a little, written without a flush.
    done = _program("""
        import sys
        def main():
            sys.stdout.write("x" * 200_000 + "\\n")
            sys.stdout.write("end\\n")  # small: stays in the buffer
            sys.stderr.write("note\\n")
            return 3
        run_program(main)
    """)
    assert done.returncode == 3
    assert done.stdout.endswith("x\nend\n") and len(done.stdout) == 200_005
    assert done.stderr == "note\n"


def test_exit_handlers_run_and_temporary_folders_are_removed() -> None:
    done = _program("""
        import atexit, os, sys, tempfile
        def main():
            folder = tempfile.TemporaryDirectory()  # removed by its finalizer at exit
            sys.stdout.write(folder.name + "\\n")
            atexit.register(lambda: sys.stdout.write("handler ran\\n"))
            main.folder = folder
            return 0
        run_program(main)
    """)
    folder, said = done.stdout.splitlines()
    assert done.returncode == 0 and said == "handler ran"
    assert not os.path.exists(folder)


def test_system_exit_keeps_its_meaning() -> None:
    for raised, code, stderr in (("None", 0, ""), ("4", 4, ""), ("'stopped here'", 1,
                                                                  "stopped here\n")):
        done = _program(f"""
            def main():
                raise SystemExit({raised})
            run_program(main)
        """)
        assert (done.returncode, done.stderr) == (code, stderr)


def test_an_error_still_gets_its_traceback() -> None:
    done = _program("""
        def main():
            raise RuntimeError("a bug")
        run_program(main)
    """)
    assert done.returncode == 1
    assert "Traceback" in done.stderr and "RuntimeError: a bug" in done.stderr


def test_running_threads_are_waited_for() -> None:
    done = _program("""
        import sys, threading, time
        def late():
            time.sleep(0.2)
            sys.stdout.write("thread done\\n")
        def main():
            threading.Thread(target=late).start()
            return 0
        run_program(main)
    """)
    assert (done.returncode, done.stdout) == (0, "thread done\n")


def test_the_collector_runs_less_often_until_the_input_is_read() -> None:
    done = _program("""
        import gc, sys
        usual = gc.get_threshold()
        def main():
            starting = gc.get_threshold()
            input_read()
            after = gc.get_threshold()
            input_read()  # a second call changes nothing
            sys.stdout.write(f"{starting[0]} {starting[1:] == usual[1:]} {after == usual} "
                             f"{gc.get_threshold() == usual} {gc.get_freeze_count() > 1000}\\n")
            return 0
        run_program(main)
    """)
    assert done.stdout == f"{STARTUP_THRESHOLD} True True True True\n"


def test_outside_a_program_input_read_does_nothing() -> None:
    before = (gc.get_threshold(), gc.get_freeze_count())
    input_read()
    assert (gc.get_threshold(), gc.get_freeze_count()) == before


def test_the_console_script_of_each_program_is_the_one_that_uses_it() -> None:
    from importlib.metadata import entry_points

    scripts = {e.name: e.value for e in entry_points(group="console_scripts")
               if e.name in ("mtdra", "mtdra-verify")}
    assert scripts == {"mtdra": "mtdra.cli:console", "mtdra-verify": "verify.cli:console"}
