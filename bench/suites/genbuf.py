"""GenBuf, the generalized buffer between ``n`` senders and two receivers, as a GR(1) spec in
mtdra's DSL.

Source: Bloem, Jobstmann, Piterman, Pnueli, Sa'ar, "Synthesis of Reactive(1) Designs",
J. Comput. Syst. Sci. 78(3), 2012, Section 8 (the generalized buffer), and the spec generator
distributed with RATSY (``genbuf_spec_generator.pl``), which is where the GR(1) encodings of the
properties that are not GR(1) come from. The spec for ``n`` reads the same variables as that
generator's instance with ``n`` senders, and each part means what the generator's formulas of the
same name mean (their BDDs are equal); the text is written in the DSL's own forms (an equivalence
where the generator lists the two implications, one implication per monitor state).

The buffer talks to each sender over a four-phase handshake (``StoB_REQ<i>`` / ``BtoS_ACK<i>``),
to each receiver over another (``BtoR_REQ<j>`` / ``RtoB_ACK<j>``), and stores the data in a FIFO
that the environment models through four signals: the buffer enqueues (``ENQ``) the data of the
sender selected by ``SLC`` and dequeues (``DEQ``); the FIFO answers ``FULL`` and ``EMPTY``.

Variables (all Boolean), with ``b = max(1, ceil(log2 n))``:

* inputs (``n + 4``): ``StoB_REQ0 .. StoB_REQ<n-1>`` (sender ``i`` requests to send),
  ``RtoB_ACK0``, ``RtoB_ACK1`` (receiver ``j`` acknowledges), ``FULL``, ``EMPTY`` (the FIFO's
  flags);
* outputs (``n + b + 7``): ``BtoS_ACK0 .. BtoS_ACK<n-1>`` (the buffer acknowledges sender
  ``i``), ``BtoR_REQ0``, ``BtoR_REQ1`` (the buffer requests receiver ``j``), ``stateG7_0``,
  ``stateG7_1`` (the monitor of G7), ``ENQ``, ``DEQ``, ``stateG12`` (the monitor of G12), and
  ``SLC0 .. SLC<b-1>`` (the sender whose data is enqueued, in binary, bit 0 the least
  significant).

Parts, one labelled statement per formula (the names of the generator; ``i`` ranges over the
senders, ``j`` over the two receivers):

* ``A0`` (env init): no request, no acknowledgement, the FIFO empty and not full;
* ``A1`` (env safety): ``G (StoB_REQ_i & !BtoS_ACK_i -> X StoB_REQ_i)`` and
  ``G (BtoS_ACK_i -> X !StoB_REQ_i)``: a sender keeps its request until acknowledged, then
  lowers it;
* ``A2`` (env liveness, one part per receiver): ``G F (BtoR_REQ_j <-> RtoB_ACK_j)``, which with A3
  and A4 encodes ``G (BtoR_REQ_j -> F RtoB_ACK_j)``;
* ``A3``: ``G (!BtoR_REQ_j -> X !RtoB_ACK_j)``; ``A4``: ``G (BtoR_REQ_j & RtoB_ACK_j -> X
  RtoB_ACK_j)``;
* ``A4_fifo`` (env safety; the generator labels it A4 as well): ``G (ENQ & !DEQ -> X !EMPTY)``,
  ``G (DEQ & !ENQ -> X !FULL)``, ``G ((ENQ <-> DEQ) -> (X FULL <-> FULL) & (X EMPTY <-> EMPTY))``;
* ``G0`` (sys init): every output low but ``stateG7_1``;
* ``G1`` (sys liveness, one part per sender): ``G F (StoB_REQ_i <-> BtoS_ACK_i)``, which with G2
  to G4 and A1 encodes ``G (StoB_REQ_i -> F BtoS_ACK_i)``;
* ``G2``: ``G (!StoB_REQ_i & X StoB_REQ_i -> X !BtoS_ACK_i)``; ``G3``:
  ``G (!BtoS_ACK_i & !StoB_REQ_i -> X !BtoS_ACK_i)``; ``G4``: ``G (BtoS_ACK_i & StoB_REQ_i -> X
  BtoS_ACK_i)``;
* ``G5`` (``n >= 2`` only): ``G (!BtoS_ACK_i | !BtoS_ACK_k)`` for ``i < k``;
* ``G6``: ``G (BtoR_REQ_j & !RtoB_ACK_j -> X BtoR_REQ_j)``;
* ``G7``: ``G !(BtoR_REQ0 & BtoR_REQ1)`` and the round robin ``G (rose_j -> X (!rose_j W
  rose_(1-j)))``, ``rose_j`` the rise of ``BtoR_REQ_j``, through the monitor ``stateG7``:
  ``stateG7_1`` says which receiver was requested last, ``stateG7_0`` that no request is up; a
  request may not rise for the receiver requested last (initially receiver 1 counts as
  requested and up);
* ``G8``: ``G (RtoB_ACK_j -> X !BtoR_REQ_j)``;
* ``G9``: ``G (X ENQ <-> OR_i rose(BtoS_ACK_i))``, ``G (rose(BtoS_ACK_0) -> X SLC = 0)`` and
  ``G (rose(BtoS_ACK_i) <-> X SLC = i)`` for ``i >= 1``;
* ``G10``: ``G (X DEQ <-> OR_j fell(RtoB_ACK_j))``;
* ``G11``: ``G (FULL & !DEQ -> !ENQ)`` and ``G (EMPTY -> !DEQ)``;
* ``G12``: ``G (!EMPTY -> F DEQ)`` through ``stateG12`` (set while the FIFO holds data and no
  ``DEQ`` came), with the sys liveness ``G12_live``: ``G F !stateG12``.

What the encoding follows: the FIFO is the environment's, as in the generator: the buffer
only drives ``ENQ``, ``DEQ`` and ``SLC``, and A4_fifo says how ``FULL`` and ``EMPTY`` answer;
the round robin of G7 is the generator's deterministic monitor. Two details of that encoding
stay as they are: ``SLC = 0`` is the selector's resting value, so G9 ties it to sender 0 in one
direction only, and the values of ``SLC`` above ``n - 1`` are never named. For one sender there
is no pair for G5, and no G5 part (the generator writes none either).

Sizes: ``n + 4`` inputs, ``n + b + 7`` outputs; parts: 1 env init, 4 env safety, 2 env liveness,
1 sys init, 11 sys safety (10 for ``n = 1``), ``n + 1`` sys liveness (``n + 20`` in all, ``20``
for ``n = 1``). The game grows with ``n`` in the senders' handshakes, their mutual exclusion
(``n (n - 1) / 2`` pairs) and the selector ``SLC``.
"""

from __future__ import annotations

from bench.suites import all_of, binary_literals, bit_width

SIZES = range(1, 65)
"""The sender counts the generator takes: SYNTCOMP's ``genbuf`` family has 1 to 16, and its
later sizes come in steps up to 64."""

RECEIVERS = (0, 1)
"""The receivers; the round robin of G7 is written for two, as in the paper."""


def genbuf_spec(n: int) -> str:
    """The spec text of GenBuf with ``n`` senders and two receivers (see the module docstring).

    Raises ``ValueError`` unless ``n >= 1``.
    """
    if n < 1:
        raise ValueError(f"GenBuf with {n} senders: the family needs n >= 1")
    b = bit_width(n)
    senders = range(n)
    recv = RECEIVERS
    pairs = [(i, k) for i in senders for k in senders if i < k]
    lines = [
        f"# GenBuf with {n} senders and two receivers (Bloem, Jobstmann, Piterman, Pnueli,",
        "# Sa'ar, Synthesis of Reactive(1) Designs, JCSS 78(3), 2012, Sect. 8),",
        "# by bench.suites.genbuf.",
        f"spec genbuf{n}",
        "",
        "env " + ", ".join(f"StoB_REQ{i}" for i in senders),
        "env RtoB_ACK0, RtoB_ACK1",
        "env FULL, EMPTY",
        "",
        "sys " + ", ".join(f"BtoS_ACK{i}" for i in senders),
        "sys BtoR_REQ0, BtoR_REQ1",
        "sys stateG7_0, stateG7_1",
        "sys ENQ, DEQ",
        "sys stateG12",
        "sys " + ", ".join(f"SLC{j}" for j in range(b)),
        "",
        "# a sender's acknowledgement rises, a receiver's acknowledgement falls",
        *(f"define rose{i} := !BtoS_ACK{i} & BtoS_ACK{i}'" for i in senders),
        *(f"define fell{j} := RtoB_ACK{j} & !RtoB_ACK{j}'" for j in recv),
        "# SLC = i",
        *(f"define slc{i} := {binary_literals('SLC', b, i)}" for i in senders),
        "# the monitor of G7: no request up since one to receiver 0, resp. 1",
        "define g7_after0 := !stateG7_1 & stateG7_0",
        "define g7_after1 := stateG7_1 & stateG7_0",
        "",
        "assume A0: " + all_of([*(f"!StoB_REQ{i}" for i in senders),
                               "!RtoB_ACK0", "!RtoB_ACK1", "!FULL", "EMPTY"]),
        "assume A1: " + all_of([f"G (StoB_REQ{i} & !BtoS_ACK{i} -> StoB_REQ{i}')"
                               f" & G (BtoS_ACK{i} -> !StoB_REQ{i}')" for i in senders]),
        *(f"assume A2_{j}: G F (BtoR_REQ{j} <-> RtoB_ACK{j})" for j in recv),
        "assume A3: " + all_of([f"G (!BtoR_REQ{j} -> !RtoB_ACK{j}')" for j in recv]),
        "assume A4: " + all_of([f"G (BtoR_REQ{j} & RtoB_ACK{j} -> RtoB_ACK{j}')" for j in recv]),
        "assume A4_fifo: G (ENQ & !DEQ -> !EMPTY') & G (DEQ & !ENQ -> !FULL')",
        "  & G ((ENQ <-> DEQ) -> (FULL' <-> FULL) & (EMPTY' <-> EMPTY))",
        "",
        "guarantee G0: " + all_of([*(f"!BtoS_ACK{i}" for i in senders), "!BtoR_REQ0",
                                  "!BtoR_REQ1", "!stateG7_0", "stateG7_1", "!ENQ", "!DEQ",
                                  "!stateG12", *(f"!SLC{j}" for j in range(b))]),
        *(f"guarantee G1_{i}: G F (StoB_REQ{i} <-> BtoS_ACK{i})" for i in senders),
        "guarantee G2: "
        + all_of([f"G (!StoB_REQ{i} & StoB_REQ{i}' -> !BtoS_ACK{i}')" for i in senders]),
        "guarantee G3: "
        + all_of([f"G (!BtoS_ACK{i} & !StoB_REQ{i} -> !BtoS_ACK{i}')" for i in senders]),
        "guarantee G4: "
        + all_of([f"G (BtoS_ACK{i} & StoB_REQ{i} -> BtoS_ACK{i}')" for i in senders]),
        *(["guarantee G5: " + all_of([f"G (!BtoS_ACK{i} | !BtoS_ACK{k})" for i, k in pairs])]
          if pairs else []),
        "guarantee G6: " + all_of([f"G (BtoR_REQ{j} & !RtoB_ACK{j} -> BtoR_REQ{j}')"
                                  for j in recv]),
        "guarantee G7: G !(BtoR_REQ0 & BtoR_REQ1)",
        "  & G (BtoR_REQ0 -> !g7_after0 & !stateG7_1' & !stateG7_0')",
        "  & G (BtoR_REQ1 -> !g7_after1 & stateG7_1' & !stateG7_0')",
        "  & G (!BtoR_REQ0 & !BtoR_REQ1 -> stateG7_0' & (stateG7_1' <-> stateG7_1))",
        "guarantee G8: " + all_of([f"G (RtoB_ACK{j} -> !BtoR_REQ{j}')" for j in recv]),
        "guarantee G9: G (ENQ' <-> " + " | ".join(f"rose{i}" for i in senders) + ")",
        "  & G (rose0 -> slc0')"
        + "".join(f"\n  & G (rose{i} <-> slc{i}')" for i in senders if i > 0),
        "guarantee G10: G (DEQ' <-> " + " | ".join(f"fell{j}" for j in recv) + ")",
        "guarantee G11: G (FULL & !DEQ -> !ENQ) & G (EMPTY -> !DEQ)",
        "guarantee G12: G (!stateG12 -> (stateG12' <-> !EMPTY & !DEQ))",
        "  & G (stateG12 -> (stateG12' <-> !DEQ))",
        "guarantee G12_live: G F !stateG12",
    ]
    return "\n".join(lines) + "\n"
