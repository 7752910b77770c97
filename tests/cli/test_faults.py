"""Fault injection: every way a run can go wrong ends with the exit code that says so.

Each case runs a real ``python -m mtdra`` (or ``mtdra.verify.cli``) process and asserts its exact
exit code, the one line it prints on standard error (``PROG: error: ...`` or the located
``FILE: error: ...``, never a traceback), and that the output file that existed before the run
is unchanged, with no temporary file left beside it. Exit codes (``mtdra.process``): 0 success,
1 a negative answer, 2 bad input or I/O on a user's path or stream, 3 an internal error or an
exhausted resource, 130 SIGINT, 143 SIGTERM.
"""

from __future__ import annotations

import os
import re
import resource
import signal
import subprocess
import sys
import textwrap
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import pytest

from mtdra.inputs import example_path

OLD = '{"old": "output"}\n'


@dataclass(frozen=True)
class Case:
    name: str
    argv: list[str]
    code: int
    message: str
    """A regular expression that the first line of standard error must match."""
    module: str = "mtdra"
    setup: Callable[[Path], None] | None = None
    stdout: str = "pipe"
    """``pipe`` (read to the end), ``closed`` (a pipe whose reader is gone), ``full``
    (``/dev/full``)."""
    stderr: str = "pipe"
    limits: dict[int, int] = field(default_factory=dict)


def _generated(work: Path) -> None:
    """The specs every case may use: ``real.gr1`` (realizable), ``unreal.gr1`` (not)."""
    for name, scenario in (("real", "paper_example1.yaml"), ("unreal", "defender_may_stay.yaml")):
        subprocess.run([sys.executable, "-m", "mtdra", "generate", str(example_path(scenario)),
                        "-o", str(work / f"{name}.gr1")], check=True)


@pytest.fixture(scope="module")
def specs(tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp("specs")
    _generated(folder)
    return folder


def _run(case: Case, work: Path) -> subprocess.CompletedProcess[str]:
    argv = [sys.executable, "-m", case.module, *case.argv]
    stdout: int | object = (open("/dev/full", "w")  # noqa: SIM115 - closed below
                            if case.stdout == "full" else subprocess.PIPE)
    stderr: int | object = (open("/dev/full", "w")  # noqa: SIM115 - closed below
                            if case.stderr == "full" else subprocess.PIPE)

    def limit() -> None:
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)  # a write past RLIMIT_FSIZE fails instead
        for which, value in case.limits.items():
            resource.setrlimit(which, (value, value))

    process = subprocess.Popen(argv, cwd=work, stdout=stdout, stderr=stderr, text=True,
                               preexec_fn=limit)
    try:
        if case.stdout == "closed":
            assert process.stdout is not None
            process.stdout.close()
            assert process.stderr is not None
            err = process.stderr.read()
            process.stderr.close()
            process.wait(timeout=120)
            out = ""
        else:
            out, err = process.communicate(timeout=120)
    finally:
        for stream in (stdout, stderr):
            if hasattr(stream, "close"):
                stream.close()  # type: ignore[union-attr]
    return subprocess.CompletedProcess(argv, process.returncode, out or "", err or "")


def _make(name: str, text: str = OLD) -> Callable[[Path], None]:
    def setup(work: Path) -> None:
        (work / name).write_text(text, encoding="utf-8")
    return setup


def _fifo(work: Path) -> None:
    os.mkfifo(work / "fifo")


def _folder(work: Path) -> None:
    (work / "adir").mkdir()


def _deep_yaml(work: Path) -> None:
    (work / "deep.yaml").write_text("name: deep\ngrid: " + "[" * 10_000 + "]" * 10_000 + "\n")


def _deep_json(work: Path) -> None:
    (work / "deep.json").write_text("[" * 10_000 + "]" * 10_000 + "\n")


def _big_yaml(work: Path) -> None:
    (work / "big.yaml").write_text("name: big\ngrid: {rows: " + "9" * 5000 + ", cols: 3}\n")


def _big_json(work: Path) -> None:
    (work / "big.json").write_text('{"format": ' + "9" * 5000 + "}\n")


def _bomb(key: str) -> Callable[[Path], None]:
    def setup(work: Path) -> None:
        items = ["&a0 [x, x, x, x, x, x, x, x, x]"]
        items += [f"&a{k} [" + ", ".join([f"*a{k - 1}"] * 9) + "]" for k in range(1, 10)]
        bomb = "[" + ", ".join(items) + "]"
        rules = f"rules: {{capture: {bomb}}}\n" if key == "capture" else ""
        semantics = f"semantics: {bomb}\n" if key == "semantics" else ""
        (work / "bomb.yaml").write_text(
            "name: bomb\ngrid: {rows: 3, cols: 3}\ntargets: [P11]\nattacker: {start: P22}\n"
            "defenders: [{start: P33}]\n" + rules + semantics)
    return setup


def _deep_slugs(work: Path) -> None:
    (work / "deep.structuredslugs").write_text(
        "[OUTPUT]\ny\n\n[SYS_LIVENESS]\n" + "(" * 10_000 + "y" + ")" * 10_000 + "\n")


def _empty(work: Path) -> None:
    (work / "empty.json").write_text("")


def _copy_real(work: Path) -> None:
    (work / "self.gr1").write_text((work / "real.gr1").read_text())


CASES = [
    # Output paths, refused before the solve.
    Case("missing folder", ["synth", "real.gr1", "-o", "no/such/s.json"], 2,
         r"^no/such/s\.json: error: cannot write: the folder 'no/such' does not exist$"),
    Case("a folder", ["synth", "real.gr1", "-o", "adir"], 2,
         r"^adir: error: cannot write: it is a folder$", setup=_folder),
    Case("under a file", ["synth", "real.gr1", "-o", "out.json/x"], 2,
         r"^out\.json/x: error: cannot write: 'out\.json' is not a folder$"),
    Case("empty path", ["synth", "real.gr1", "-o", ""], 2,
         r"^'': error: cannot write: the output path is empty$"),
    Case("a device", ["synth", "real.gr1", "-o", "/dev/null"], 2,
         r"^/dev/null: error: cannot write: it exists and is not a regular file$"),
    Case("a fifo", ["synth", "real.gr1", "-o", "fifo"], 2,
         r"^fifo: error: cannot write: it exists and is not a regular file$", setup=_fifo),
    Case("over the input", ["synth", "self.gr1", "-o", "self.gr1"], 2,
         r"^self\.gr1: error: cannot write: it is an input of this command$",
         setup=_copy_real),
    Case("counterstrategy, missing folder", ["synth", "unreal.gr1", "--counterstrategy",
                                             "no/c.json"], 2,
         r"^no/c\.json: error: cannot write: the folder 'no' does not exist$"),
    Case("symbolic, a folder", ["synth", "real.gr1", "--symbolic", "adir"], 2,
         r"^adir: error: cannot write: it is a folder$", setup=_folder),
    Case("two outputs, one file", ["synth", "real.gr1", "-o", "s.json", "--symbolic", "s.json"],
         2, r"error: two outputs name the same file"),
    Case("simulate into a file", ["simulate", str(example_path("paper_example1.yaml")), "-o",
                                  "out.json/x"], 2,
         r"^out\.json/x: error: cannot write: Not a directory$"),
    Case("demo into a file", ["demo", "--out", "out.json"], 2,
         r"^out\.json: error: cannot write: it exists and is not a folder$"),
    # A full disk (here: the file size limit) while writing: the old file stays.
    Case("disk full", ["synth", "real.gr1", "-o", "out.json"], 2,
         r"^out\.json: error: cannot write: File too large$",
         limits={resource.RLIMIT_FSIZE: 20_000}),
    # Standard streams.
    Case("closed stdout, realizable", ["synth", "real.gr1", "-v"], 2,
         r"^mtdra: error: cannot write standard output: Broken pipe$", stdout="closed"),
    Case("closed stdout, unrealizable", ["synth", "unreal.gr1", "-v"], 2,
         r"^mtdra: error: cannot write standard output: Broken pipe$", stdout="closed"),
    Case("closed stdout, verifier", ["out.json"], 2,
         r"^mtdra-verify: error: cannot write standard output: Broken pipe$",
         module="mtdra.verify.cli", stdout="closed",
         setup=lambda work: _strategy(work)),
    Case("check to /dev/full", ["check", "real.gr1"], 2,
         r"^mtdra: error: cannot write standard output: No space left on device$",
         stdout="full"),
    Case("export to /dev/full", ["export", "real.gr1", "--format", "smv"], 2,
         r"cannot write standard output: No space left on device$", stdout="full"),
    Case("generate to /dev/full", ["generate", str(example_path("paper_example1.yaml"))], 2,
         r"cannot write standard output: No space left on device$", stdout="full"),
    Case("game to /dev/full", ["game", str(example_path("paper_example1.yaml")), "--attacker",
                               "P11", "--defender", "P61", "--target", "P23"], 2,
         r"cannot write standard output: No space left on device$", stdout="full"),
    Case("broken stderr on bad input", ["check", "missing.gr1"], 2, r"^$", stderr="full"),
    # Deep, huge and hostile inputs.
    Case("deep YAML", ["generate", "deep.yaml"], 2,
         r"^deep\.yaml:2:106: error: nested more than 100 levels deep$", setup=_deep_yaml),
    Case("deep JSON", ["deep.json"], 2,
         r"^deep\.json:1:101: error: nested more than 100 levels deep$",
         module="mtdra.verify.cli", setup=_deep_json),
    Case("huge YAML integer", ["generate", "big.yaml"], 2,
         r"^big\.yaml:2:14: error: an integer of 5000 digits \(at most 4300\)$",
         setup=_big_yaml),
    Case("huge JSON integer", ["big.json"], 2,
         r"^big\.json: error: not valid JSON: Exceeds the limit \(4300 digits\)",
         module="mtdra.verify.cli", setup=_big_json),
    Case("huge cell", ["game", str(example_path("paper_example1.yaml")), "--attacker",
                       "9" * 5000, "--defender", "P61", "--target", "P23"], 2,
         r"^mtdra game: error: --attacker: '9{20,60}\.\.\.9+' is not a cell"),
    Case("alias bomb in semantics", ["generate", "bomb.yaml"], 2,
         r"^bomb\.yaml: error: semantics: \[\[.{0,200}\] is not one of mealy, moore$",
         setup=_bomb("semantics")),
    Case("alias bomb in the capture rule", ["generate", "bomb.yaml"], 2,
         r"^bomb\.yaml: error: rules\.capture: \[\[.{0,200}\] is not one of same_cell, swap, "
         r"adjacent$", setup=_bomb("capture")),
    Case("deep Slugs formula", ["import", "deep.structuredslugs", "-o", "d.gr1"], 2,
         r"^deep\.structuredslugs: error: a formula is nested too deeply to import",
         setup=_deep_slugs),
    Case("huge Slugs integer", ["import", "big.structuredslugs", "-o", "b.gr1"], 2,
         r"^big\.structuredslugs: error: an integer of more than 4300 digits$",
         setup=_make("big.structuredslugs", "[INPUT]\nx:0..." + "9" * 5000
                     + "\n\n[OUTPUT]\ny\n\n[SYS_LIVENESS]\ny\n")),
    Case("import to /dev/full", ["import", "s.structuredslugs"], 2,
         r"cannot write standard output: No space left on device$", stdout="full",
         setup=_make("s.structuredslugs", "[OUTPUT]\ny\n\n[SYS_LIVENESS]\ny\n")),
    Case("empty strategy for simulate", ["simulate", "empty.json", "--scenario",
                                         str(example_path("paper_example1.yaml")), "-o", "sim"],
         2, r"^empty\.json:1:1: error: not valid JSON: Expecting value$", setup=_empty),
    # Sizes past the documented limits (mtdra.spec.limits, the scenario's MAX_CELLS).
    Case("a billion array elements", ["check", "big.gr1"], 2,
         r"^big\.gr1:1:5: error: this declaration makes the spec's variables more than 65,536 "
         r"\(it declares 1,000,000,000\)$",
         setup=_make("big.gr1", "sys a[1..1000000000] : bool\n")),
    Case("a hundred million instances", ["check", "big.gr1"], 2,
         r"^big\.gr1:2:21: error: this quantifier expands to 100,000,000 instances or more",
         setup=_make("big.gr1", "sys a\nguarantee G (forall i in 1..100000000: a)\n")),
    Case("an exponential chain of defines", ["synth", "big.gr1", "-o", "out.json"], 2,
         r"^big\.gr1:42:1: error: with its defines and quantifiers expanded, this part has more "
         r"than 4,294,967,296 operators",
         setup=_make("big.gr1", "sys a\ndefine d0 := a\n"
                     + "".join(f"define d{k} := (d{k - 1} & d{k - 1}) | d{k - 1}\n"
                               for k in range(1, 40))
                     + "guarantee G d39\n")),
    Case("a domain of 10^18 values", ["synth", "big.gr1", "-o", "out.json"], 2,
         r"^big\.gr1:1:9: error: a domain of 1,000,000,000,000,000,001 values \(at most "
         r"1,048,576\)$", setup=_make("big.gr1", "sys x : 0..1000000000000000000\n")),
    Case("10^5 variables", ["check", "big.gr1"], 2,
         r"^big\.gr1:1:\d+: error: this declaration makes the spec's variables more than 65,536",
         setup=_make("big.gr1", "sys " + ", ".join(f"a{k}" for k in range(100_000)) + "\n")),
    Case("a 100000 x 100000 grid", ["generate", "big.yaml"], 2,
         r"^big\.yaml: error: grid: 100000 x 100000 is 10,000,000,000 cells \(at most 262,144",
         setup=_make("big.yaml", "name: huge\ngrid: {rows: 100000, cols: 100000}\n"
                                 "targets: [[1, 2]]\nattacker: {start: [1, 1]}\n"
                                 "defenders: [{start: [3, 3]}]\n")),
    Case("a deep formula", ["check", "deep.gr1"], 2,
         r"^deep\.gr1:2:\d+: error: this formula nests more than 400 operators deep$",
         setup=_make("deep.gr1", "sys a\nguarantee G (" + " -> ".join(["a"] * 20_000) + ")\n")),
    # Resources.
    Case("memory limit", ["synth", "real.gr1", "--memory-limit", "1", "-o", "out.json"], 3,
         r"^mtdra: error: out of memory in the BDD library \(--memory-limit 1 MB\)$"),
    Case("memory limit, verifier", ["out.json", "--symbolic", "--memory-limit", "1"], 3,
         r"^mtdra-verify: error: out of memory in the BDD library \(--memory-limit 1 MB\)$",
         module="mtdra.verify.cli", setup=lambda work: _strategy(work)),
    Case("bad limit", ["synth", "real.gr1", "--time-limit", "0"], 2,
         r"error: --time-limit must be positive$"),
]


@pytest.mark.skipif(os.geteuid() == 0, reason="root may write into a read-only folder")
def test_a_read_only_folder_is_refused_before_the_solve(specs: Path, tmp_path: Path) -> None:
    folder = tmp_path / "ro"
    folder.mkdir()
    folder.chmod(0o555)
    done = subprocess.run([sys.executable, "-m", "mtdra", "synth", str(specs / "real.gr1"),
                           "-o", str(folder / "s.json")], capture_output=True, text=True,
                          check=False)
    assert (done.returncode, done.stderr) == (
        2, f"{folder / 's.json'}: error: cannot write: permission denied in the folder "
           f"'{folder}'\n")


def _strategy(work: Path) -> None:
    """A strategy file ``out.json`` (so the output the cases keep is a real strategy)."""
    subprocess.run([sys.executable, "-m", "mtdra", "synth", "real.gr1", "-o", "out.json"],
                   cwd=work, check=True, capture_output=True)


@pytest.mark.parametrize("case", CASES, ids=lambda c: c.name)
def test_a_fault_gives_its_exit_code_and_one_line(case: Case, specs: Path, tmp_path: Path
                                                  ) -> None:
    for spec in specs.iterdir():
        (tmp_path / spec.name).write_text(spec.read_text())
    if case.setup is not None:
        case.setup(tmp_path)
    target = tmp_path / "out.json"
    if not target.exists():
        target.write_text(OLD, encoding="utf-8")
    before = target.read_bytes()
    done = _run(case, tmp_path)
    assert done.returncode == case.code, done.stderr
    lines = [line for line in done.stderr.splitlines() if ": progress: " not in line]
    if case.stderr == "pipe":
        assert lines, "no message"
        assert re.search(case.message, lines[0]), lines[0]
        # One message: a located one may show the offending line, a caret and a hint.
        assert all(line.startswith(("    ", "hint: ")) for line in lines[1:]), done.stderr
    assert "Traceback" not in done.stderr
    assert target.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".")] == []


def _grid(tmp_path: Path, n: int) -> Path:
    sys.path.append(str(Path(__file__).resolve().parents[2]))
    import yaml

    from bench.instances import grid_scenario

    scenario = tmp_path / f"grid{n}.yaml"
    scenario.write_text(yaml.safe_dump(grid_scenario(n), sort_keys=False))
    spec = tmp_path / f"grid{n}.gr1"
    subprocess.run([sys.executable, "-m", "mtdra", "generate", str(scenario), "-o", str(spec)],
                   check=True)
    return spec


@pytest.mark.parametrize(("sig", "code", "word"), [(signal.SIGINT, 130, "interrupted"),
                                                    (signal.SIGTERM, 143, "terminated")])
def test_a_signal_mid_run_leaves_the_old_file_and_no_temporary_one(
        tmp_path: Path, sig: signal.Signals, code: int, word: str) -> None:
    spec = _grid(tmp_path, 64)
    target = tmp_path / "out.json"
    target.write_text(OLD)
    # A shell starts background jobs with SIGINT ignored, and Python then leaves it ignored:
    # the child gets the default disposition back, as a program run from a terminal has it.
    process = subprocess.Popen([sys.executable, "-m", "mtdra", "synth", str(spec), "-o",
                                str(target)], stdout=subprocess.DEVNULL,
                               stderr=subprocess.PIPE, text=True,
                               preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    # The signal comes while the strategy (136,495 states) is being written: once its hidden
    # temporary file exists beside the target.
    deadline = time.monotonic() + 120
    while not any(p.name.startswith(".out.json.") for p in tmp_path.iterdir()):
        assert process.poll() is None, "the run ended before it wrote"
        assert time.monotonic() < deadline
        time.sleep(0.005)
    process.send_signal(sig)
    _, err = process.communicate(timeout=60)
    assert (process.returncode, err) == (code, f"mtdra: {word}\n")
    assert target.read_text() == OLD
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".")] == []


def test_the_time_limit_stops_the_solve(tmp_path: Path) -> None:
    spec = _grid(tmp_path, 64)
    done = subprocess.run([sys.executable, "-m", "mtdra", "synth", str(spec), "-o",
                           str(tmp_path / "s.json"), "--time-limit", "0.3"],
                          capture_output=True, text=True, check=False)
    assert (done.returncode, done.stderr) == (
        3, "mtdra: error: time limit of 0.3 s reached (--time-limit)\n")
    assert not (tmp_path / "s.json").exists()


def _program(body: str, *args: str) -> subprocess.CompletedProcess[str]:
    code = "from mtdra.process import run_program\n" + textwrap.dedent(body)
    return subprocess.run([sys.executable, "-c", code, *args], capture_output=True, text=True,
                          check=False)


def test_an_internal_error_is_one_line_and_its_traceback_needs_debug() -> None:
    body = """
        def main():
            return {}[0]
        run_program("mtdra", main)
    """
    done = _program(body)
    assert (done.returncode, done.stderr) == (
        3, "mtdra: internal error: KeyError: 0 (run with --debug for the traceback)\n")
    done = _program(body, "--debug")
    assert done.returncode == 3
    assert done.stderr.startswith("Traceback (most recent call last):")
    assert done.stderr.endswith("mtdra: internal error: KeyError: 0\n")


def test_the_exit_code_and_all_buffered_output_get_out() -> None:
    done = _program("""
        import sys
        def main():
            sys.stdout.write("x" * 100000)
            return 1
        run_program("mtdra", main)
    """)
    assert (done.returncode, len(done.stdout), done.stderr) == (1, 100000, "")


def test_system_exit_keeps_its_meaning() -> None:
    done = _program("""
        def main():
            raise SystemExit(2)
        run_program("mtdra", main)
    """)
    assert done.returncode == 2


def test_a_hostile_file_in_the_old_cache_folder_is_never_run(tmp_path: Path,
                                                              specs: Path) -> None:
    """Nothing is loaded from a cache: files where earlier versions kept compiled code are
    ignored."""
    cache = tmp_path / "cache" / "mtdra"
    cache.mkdir(parents=True)
    marker = tmp_path / "ran"
    payload = f"open({str(marker)!r}, 'w').write('payload')"
    # The names under which earlier versions kept lark's parser and dataclasses' methods.
    for name in ("parser-307b31a3.code", "dataclass-code-5950c4b6.marshal"):
        (cache / name).write_text(payload)
    os.mkfifo(cache / "parser-00000000.code")
    before = sorted(p.name for p in cache.iterdir())
    env = {**os.environ, "XDG_CACHE_HOME": str(tmp_path / "cache")}
    done = subprocess.run([sys.executable, "-m", "mtdra", "check", str(specs / "real.gr1")],
                          capture_output=True, text=True, env=env, check=False, timeout=60)
    assert done.returncode == 0, done.stderr
    assert not marker.exists()
    assert sorted(p.name for p in cache.iterdir()) == before


def test_progress_lines_report_the_fixpoint_and_the_file_being_written(tmp_path: Path) -> None:
    spec = _grid(tmp_path, 16)
    done = subprocess.run([sys.executable, "-m", "mtdra", "synth", str(spec), "-o",
                           str(tmp_path / "s.json"), "--progress"],
                          capture_output=True, text=True, check=False)
    assert done.returncode == 0, done.stderr
    lines = done.stderr.splitlines()
    assert lines[0] == "mtdra: progress: z iteration 1, goal 1 of 1: y 1, x 0"
    assert any(re.fullmatch(r"mtdra: progress: writing .*s\.json: \d+ MiB", line)
               for line in lines)
    quiet = subprocess.run([sys.executable, "-m", "mtdra", "synth", str(spec)],
                           capture_output=True, text=True, check=False)
    assert quiet.stderr == ""  # not a terminal: no progress unless asked


@pytest.mark.slow
def test_a_run_that_ends_in_time_stands_the_watchdog_down(specs: Path) -> None:
    """In a process that goes on after the command (a script, the tests), the time limit's
    watchdog must not end it later."""
    done = _program(f"""
        import time
        from mtdra import resources
        from mtdra.cli import main
        resources.GRACE = 0.1
        assert main(["synth", {str(specs / "real.gr1")!r}, "--time-limit", "5"]) == 0
        assert main(["synth", {str(specs / "real.gr1")!r}, "--time-limit", "0.5"]) == 0
        time.sleep(6)  # past both limits and their grace
        print("alive")
    """)
    assert done.returncode == 0, done.stderr
    assert done.stdout.endswith("alive\n")
