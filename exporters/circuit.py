"""Boolean circuits over Slugs bits, printed in ``slugsin`` prefix notation.

Gates are hash-consed and constant-folded. Integer terms become two's-complement bit vectors
of one width per comparison, wide enough that no intermediate value overflows (so the circuit
computes over unbounded integers, as our semantics says). A formula whose circuit shares gates
is printed as a Slugs memory buffer ``$ n f0 ... f(n-1)``: every shared gate gets a slot, later
slots refer to earlier ones with ``? i``, and the value is that of the last slot.
"""

from __future__ import annotations

from dataclasses import dataclass, field

Gate = tuple[str, int, int]
"""("&"|"|"|"^", a, b), ("!", a, 0), ("var", index into ``names``, 0) or ("const", 0|1, 0)."""


@dataclass
class Circuit:
    gates: list[Gate] = field(default_factory=list)
    names: list[str] = field(default_factory=list)
    _index: dict[Gate, int] = field(default_factory=dict)
    _name_index: dict[str, int] = field(default_factory=dict)

    def __post_init__(self) -> None:
        self.false = self._add(("const", 0, 0))
        self.true = self._add(("const", 1, 0))

    def _add(self, gate: Gate) -> int:
        found = self._index.get(gate)
        if found is None:
            found = len(self.gates)
            self.gates.append(gate)
            self._index[gate] = found
        return found

    def var(self, name: str) -> int:
        if name not in self._name_index:
            self._name_index[name] = len(self.names)
            self.names.append(name)
        return self._add(("var", self._name_index[name], 0))

    def const(self, value: bool) -> int:
        return self.true if value else self.false

    def not_(self, a: int) -> int:
        if a == self.true:
            return self.false
        if a == self.false:
            return self.true
        gate = self.gates[a]
        if gate[0] == "!":
            return gate[1]
        return self._add(("!", a, 0))

    def and_(self, a: int, b: int) -> int:
        if self.false in (a, b):
            return self.false
        if a == self.true or a == b:
            return b
        if b == self.true:
            return a
        return self._add(("&", min(a, b), max(a, b)))

    def or_(self, a: int, b: int) -> int:
        if self.true in (a, b):
            return self.true
        if a == self.false or a == b:
            return b
        if b == self.false:
            return a
        return self._add(("|", min(a, b), max(a, b)))

    def xor(self, a: int, b: int) -> int:
        if a == self.false:
            return b
        if b == self.false:
            return a
        if a == self.true:
            return self.not_(b)
        if b == self.true:
            return self.not_(a)
        if a == b:
            return self.false
        return self._add(("^", min(a, b), max(a, b)))

    def iff(self, a: int, b: int) -> int:
        return self.not_(self.xor(a, b))

    def implies(self, a: int, b: int) -> int:
        return self.or_(self.not_(a), b)

    # Bit vectors, least significant bit first, two's complement of a fixed width.
    def constant_vector(self, value: int, width: int) -> list[int]:
        return [self.const(bool((value >> k) & 1)) for k in range(width)]

    def add(self, a: list[int], b: list[int], carry: int | None = None) -> list[int]:
        """``a + b (+ carry)`` modulo 2**width."""
        c = self.false if carry is None else carry
        result = []
        for x, y in zip(a, b, strict=True):
            result.append(self.xor(self.xor(x, y), c))
            c = self.or_(self.and_(x, y), self.and_(c, self.xor(x, y)))
        return result

    def sub(self, a: list[int], b: list[int]) -> list[int]:
        return self.add(a, [self.not_(y) for y in b], self.true)

    def is_zero(self, a: list[int]) -> int:
        result = self.true
        for bit in a:
            result = self.and_(result, self.not_(bit))
        return result

    # Printing.
    def prefix(self, root: int) -> str:
        """The formula of gate ``root`` in slugsin prefix notation."""
        counts: dict[int, int] = {}
        self._count(root, counts)
        shared = [g for g in sorted(counts) if counts[g] > 1 and self._is_gate(g) and g != root]
        if not shared:
            return " ".join(self._tokens(root, {}))
        slots = {g: k for k, g in enumerate(shared)}
        parts = [" ".join(self._tokens(g, slots, top=g)) for g in shared]
        parts.append(" ".join(self._tokens(root, slots)))
        return f"$ {len(parts)} " + " ".join(parts)

    def _is_gate(self, g: int) -> bool:
        return self.gates[g][0] in ("&", "|", "^", "!")

    def _count(self, root: int, counts: dict[int, int]) -> None:
        stack = [root]
        while stack:
            g = stack.pop()
            counts[g] = counts.get(g, 0) + 1
            if counts[g] == 1 and self._is_gate(g):
                gate = self.gates[g]
                stack.append(gate[1])
                if gate[0] != "!":
                    stack.append(gate[2])

    def _tokens(self, g: int, slots: dict[int, int], top: int | None = None) -> list[str]:
        # Iterative, so that deep circuits do not hit Python's recursion limit.
        out: list[str] = []
        stack = [g]
        while stack:
            n = stack.pop()
            if n in slots and n != top:
                out += ["?", str(slots[n])]
                continue
            gate = self.gates[n]
            if gate[0] == "var":
                out.append(self.names[gate[1]])
            elif gate[0] == "const":
                out.append(str(gate[1]))
            elif gate[0] == "!":
                out.append("!")
                stack.append(gate[1])
            else:
                out.append(gate[0])
                stack.append(gate[2])
                stack.append(gate[1])
        return out
