"""``mtdra generate SCENARIO.yaml``: write the GR(1) specification of a grid scenario."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from mtdra.output import write_text
from mtdra.scenario.generate import generate, generate_literal
from mtdra.scenario.insights import explain
from mtdra.scenario.model import load_scenario
from mtdra.spec import check_text


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        "generate", help="write the GR(1) spec of a grid scenario",
        description="Generate the specification (Eqs. 9-17 of the paper, defects fixed) of a "
                    "scenario YAML file. Exit 0 on success, 2 on a bad scenario.")
    parser.add_argument("scenario", help="scenario file (.yaml)")
    parser.add_argument("-o", "--output", metavar="SPEC", help="write here instead of stdout")
    parser.add_argument("--encoding", choices=["int", "onehot"], default="int",
                        help="integer positions and phase (default), or the paper's one-hot "
                             "propositions")
    parser.add_argument("--literal", action="store_true",
                        help="the formulas exactly as printed in the paper, defects included "
                             "(one-hot; for study only)")
    parser.add_argument("--explain", action="store_true",
                        help="also print what can be said of the game before solving it "
                             "(parity, a defender camping on a target, reachable positions)")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    scenario = load_scenario(args.scenario)
    text = generate_literal(scenario) if args.literal else generate(scenario, args.encoding)
    # The generated text must pass our own checker; a failure here is a bug, not user error.
    check_text(text, f"<generated from {args.scenario}>")
    if args.output:
        write_text(args.output, text)
    else:
        sys.stdout.write(text)
    if args.explain:
        report = sys.stderr if not args.output else sys.stdout
        for fact in explain(scenario):
            report.write(f"explain: {fact}\n")
    return 0
