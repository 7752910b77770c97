"""The sizes a specification may have: each is checked before the work it would cost starts,
and reported as a located error that names the limit.

They are set above what the solver handles today (the largest benchmark instance is a 128 x 128
grid, 16,384 cells) and below what would exhaust a machine's memory, or run for ever, without a
word.
"""

MAX_VARIABLES = 2**16
"""Scalar variables of a spec, array elements included (65,536; each is at least one BDD
variable, and 10^5 booleans take the solver 2 GB before the first fixpoint step)."""

MAX_DOMAIN = 2**20
"""Values of one integer variable: integers are compiled value by value, so a domain of 2^20
values already takes seconds and hundreds of megabytes."""

MAX_INSTANCES = 2_000_000
"""Instances one quantifier expands to (the product of its ranges), and elements one array
declaration declares."""

MAX_PART_NODES = 2**32
"""Operators and operands of one part with its defines and quantifiers expanded, counted as a
tree (4,294,967,296). Expansions are shared where they repeat (a define used k times, the
segments of a quantifier), and the checker and the BDD compiler visit each shared node once;
but the exporters write, and the explicit verifier evaluates, a part as the tree it stands for.
The quantified rules of a one-hot 128 x 128 grid are about 2^30 nodes as a tree; a chain of
defines each using the one before twice doubles with every link, and is refused here, at once,
instead of running for ever."""
