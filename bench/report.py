"""The benchmark's outputs: the table (text and Markdown), ``results.csv``, ``runs.csv`` and the
plot of time against grid size.

Every number has a fixed format (seconds with three decimals, MiB with one, ratios with two),
and rows keep the schedule's order (instance, then phase, then tool), so two runs with the same
measurements write the same files. The ratio is a tool's median time over mtdra's median time on
the same instance and phase. A timed-out row shows ``> T s``: its time, and so its ratio, is a
lower bound.
"""

from __future__ import annotations

import csv
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from bench.runner import OK, TIMEOUT, Result, RunRecord

COLUMNS = ("instance", "tool", "phase", "verdict", "median s", "min s", "peak RSS MiB", "ratio")
RIGHT = {"median s", "min s", "peak RSS MiB", "ratio"}
CSV_COLUMNS = ("instance", "family", "n", "encoding", "semantics", "tool", "phase", "status",
               "verdict", "runs", "median_s", "min_s", "max_s", "peak_rss_mib", "ratio",
               "times_s", "note")
RUNS_COLUMNS = ("seq", "instance", "tool", "phase", "repetition", "status", "verdict",
                "seconds", "peak_rss_mib", "exit_code", "command")


@dataclass(frozen=True)
class Header:
    """What the Markdown table says about how it was made."""

    command: str
    date: str
    machine: str
    python: str
    cpus: int
    tools: list[str]
    notes: list[str]


def _mtdra_row(results: Sequence[Result], r: Result) -> Result | None:
    for other in results:
        if (other.tool == "mtdra" and other.instance.name == r.instance.name
                and other.phase == r.phase):
            return other
    return None


def ratio(results: Sequence[Result], r: Result, timeout: float | None) -> tuple[str, float | None]:
    """The ratio as shown in the table, and as a number when both times were measured."""
    base = _mtdra_row(results, r)
    if base is None:
        return "-", None
    mine, theirs = r.median, base.median
    if r.status in (OK, TIMEOUT) and base.status in (OK, TIMEOUT) and mine is not None \
            and theirs:
        return f"{mine / theirs:.2f}", mine / theirs
    if r.status == TIMEOUT and base.status == OK and theirs and timeout is not None:
        return f"> {timeout / theirs:.2f}", None
    if r.status == OK and base.status == TIMEOUT and mine is not None and timeout:
        return f"< {mine / timeout:.2f}", None
    return "-", None


def _seconds(x: float | None) -> str:
    return "-" if x is None else f"{x:.3f}"


def table_rows(results: Sequence[Result], timeout: float | None) -> list[list[str]]:
    rows = []
    for r in results:
        rss = "-" if r.peak_rss is None else f"{r.peak_rss:.1f}"
        if r.status == OK:
            verdict = r.verdict or "/".join(sorted(set(r.verdicts)))
            median, minimum = _seconds(r.median), _seconds(r.minimum)
        elif r.status == TIMEOUT:
            rss = "-" if r.peak_rss is None else f"> {r.peak_rss:.1f}"
            if r.median is None:
                verdict, median, minimum = "timeout", f"> {timeout:g} s", "-"
            else:  # fewer than half the runs were stopped: the median is one that ended
                runs = len(r.times) + r.stopped
                verdict = f"{r.verdict or 'mixed'} ({r.stopped} of {runs} stopped)"
                median, minimum = _seconds(r.median), _seconds(r.minimum)
        else:
            verdict, median, minimum = r.status, "-", "-"
        rows.append([r.instance.name, r.tool, r.phase, verdict, median, minimum, rss,
                     ratio(results, r, timeout)[0]])
    return rows


def text_table(results: Sequence[Result], timeout: float | None) -> str:
    """The table as aligned plain text, one line per tool and phase."""
    rows = [list(COLUMNS), *table_rows(results, timeout)]
    widths = [max(len(row[k]) for row in rows) for k in range(len(COLUMNS))]

    def line(row: list[str]) -> str:
        cells = [cell.rjust(w) if name in RIGHT else cell.ljust(w)
                 for cell, w, name in zip(row, widths, COLUMNS, strict=True)]
        return "  ".join(cells).rstrip()

    rule = "  ".join("-" * w for w in widths)
    return "\n".join([line(rows[0]), rule, *(line(row) for row in rows[1:])]) + "\n"


def markdown_table(results: Sequence[Result], timeout: float | None) -> str:
    align = ["---:" if name in RIGHT else "---" for name in COLUMNS]
    lines = ["| " + " | ".join(COLUMNS) + " |", "|" + "|".join(align) + "|"]
    for row in table_rows(results, timeout):
        lines.append("| " + " | ".join(cell.replace("|", "\\|") for cell in row) + " |")
    return "\n".join(lines) + "\n"


def markdown(results: Sequence[Result], timeout: float | None, header: Header,
             disagree: Sequence[str]) -> str:
    """``table.md``: how the table was made, the table, and the notes."""
    parts = [
        "# Benchmark: mtdra, omega and Slugs\n",
        f"Command: `{header.command}`\n",
        f"- date: {header.date}",
        f"- machine: `uname -m` {header.machine}, {header.cpus} CPUs, Python {header.python}",
        *(f"- {tool}" for tool in header.tools),
        "",
        markdown_table(results, timeout),
    ]
    if disagree:
        parts += ["Verdicts that differ:\n", *(f"- {line}" for line in disagree), ""]
    if header.notes:
        parts += ["Notes:\n", *(f"- {note}" for note in header.notes), ""]
    return "\n".join(parts).rstrip("\n") + "\n"


def _number(x: float | None, digits: int = 6) -> str:
    return "" if x is None else f"{x:.{digits}f}"


def write_results_csv(path: Path, results: Sequence[Result], timeout: float | None) -> None:
    with path.open("w", newline="", encoding="utf-8") as f:
        writer = csv.writer(f, lineterminator="\n")
        writer.writerow(CSV_COLUMNS)
        for r in results:
            i = r.instance
            writer.writerow([
                i.name, i.family, "" if i.n is None else i.n, i.encoding, i.semantics, r.tool,
                r.phase, r.status, r.verdict or "", len(r.times), _number(r.median),
                _number(r.minimum), _number(max(r.times) if r.times else None),
                _number(r.peak_rss, 1), _number(ratio(results, r, timeout)[1], 4),
                ";".join(f"{t:.6f}" for t in r.times), r.note])


def write_runs_csv(path: Path, records: Sequence[RunRecord]) -> None:
    with path.open("w", newline="", encoding="utf-8") as f:
        writer = csv.writer(f, lineterminator="\n")
        writer.writerow(RUNS_COLUMNS)
        for rec in records:
            writer.writerow([rec.seq, rec.instance, rec.tool, rec.phase, rec.repetition,
                             rec.status, rec.verdict or "", f"{rec.seconds:.6f}",
                             f"{rec.peak_rss_mib:.1f}", rec.exit_code, rec.command])


def write_plot(path: Path, results: Sequence[Result], timeout: float | None) -> None:
    """Median time against grid size on the scaling family, one line per tool and phase
    (log scale on both axes); a timeout is a cross on the dotted time-limit line."""
    # Here only: matplotlib is slow to import, and the backend is chosen before pyplot loads.
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    grid = [r for r in results if r.instance.family == "grid" and r.instance.n is not None]
    fig, ax = plt.subplots(figsize=(7, 4.5), dpi=120)
    series: dict[tuple[str, str], list[Result]] = {}
    for r in grid:
        series.setdefault((r.tool, r.phase), []).append(r)
    colours = {"mtdra": "tab:blue", "omega": "tab:orange", "slugs": "tab:green"}
    styles = {"realizability": "-", "synthesis": "--", "symbolic": "-."}
    sizes = sorted({r.instance.n for r in grid if r.instance.n is not None})
    for (tool, phase), rows in series.items():
        points = [(r.instance.n, r.median) for r in rows
                  if r.status in (OK, TIMEOUT) and r.instance.n is not None
                  and r.median is not None]
        colour = colours.get(tool, "tab:gray")
        if points:
            ax.plot([p[0] for p in points], [p[1] for p in points], styles.get(phase, ":"),
                    marker="o", color=colour, label=f"{tool} {phase}")
        late = [r.instance.n for r in rows if r.status == TIMEOUT and r.instance.n is not None
                and r.median is None]
        if late and timeout is not None:
            ax.plot(late, [timeout] * len(late), "x", color=colour, markersize=9,
                    label=None if points else f"{tool} {phase}")
    if timeout is not None and any(r.status == TIMEOUT for r in grid):
        ax.axhline(timeout, color="gray", linestyle=":", linewidth=1, label="time limit")
    if sizes:
        ax.set_xscale("log", base=2)
        ax.set_xticks(sizes, [str(n) for n in sizes])
        ax.set_yscale("log")
        ax.legend(fontsize=8)
    else:
        ax.text(0.5, 0.5, "no grid sizes measured", ha="center", va="center",
                transform=ax.transAxes)
    ax.set_xlabel("grid size n (n x n cells)")
    ax.set_ylabel("median wall time (s)")
    ax.set_title("Scaling family: one defender, three targets")
    ax.grid(True, which="both", linewidth=0.3)
    fig.tight_layout()
    fig.savefig(path, metadata={"Software": None})
    plt.close(fig)
