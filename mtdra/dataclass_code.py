"""The code that ``dataclasses`` compiles, kept between runs of mtdra's programs.

For every class it makes, ``dataclasses`` writes the methods (``__init__``, ``__repr__``,
``__eq__``, ``__hash__`` and, for a frozen class, ``__setattr__`` and ``__delattr__``) as source
text and compiles that text, each time the module that defines the class is imported. Python
keeps the compiled code of modules (``.pyc`` files), not this. A 16 x 16 verdict (``mtdra
synth``) makes 34 dataclasses, 22 of them the nodes of the syntax tree; compiling their methods
was 16% of the run's instructions (97 M of 607 M; see `docs/performance.md`).

``dataclasses`` compiles and runs each text with ``exec``, which it looks up by name in its own
module. :meth:`CodeCache.install` binds that name, in the ``dataclasses`` module only, to
:meth:`CodeCache.exec`, which takes the compiled code of a text it has seen from the store and
compiles any other text exactly as ``exec`` would (same text, file name ``<string>``, and no
``__future__`` flags, as ``dataclasses`` itself has none), then runs it the same way. The
classes are the same; only the compiling is saved. New code is written to the store at exit.
A Python whose ``dataclasses`` does not call ``exec`` by that name never calls this one, and
runs as before.

Only the programs use this (``mtdra.process.run_program``); importing mtdra changes nothing
in ``dataclasses``.
"""

from __future__ import annotations

import atexit
import builtins
import os
import sys
import types
import zlib
from typing import Any

from mtdra import cache_folder

FORMAT = "dataclass code, marshal, 1"
"""Part of the key: a change of what the file holds must give a new key."""

MAX_ENTRIES = 4096
"""A store that would grow beyond this many texts keeps only those of the latest run (texts of
classes changed or removed since are never used again)."""


def key() -> str:
    """What compiled code depends on: the store's format and Python's exact version."""
    return f"{FORMAT}\0{sys.version}\0{sys.implementation.cache_tag}"


class CodeCache:
    """Compiled code by source text, read from ``path`` (None: nothing stored or to store)."""

    def __init__(self, path: str | None) -> None:
        self.path = path
        self.codes: dict[str, types.CodeType] = {}
        self.used: set[str] = set()
        self.compiled = 0
        if path is not None:
            self.codes = _read(path)

    @classmethod
    def in_cache_folder(cls) -> CodeCache:
        """The store of this Python in ``mtdra.cache_folder.path()``, or none."""
        folder = cache_folder.path()
        name = f"dataclass-code-{zlib.crc32(key().encode('utf-8')):08x}.marshal"
        return cls(None if folder is None else os.path.join(folder, name))

    def exec(self, source: Any, globals: Any = None, locals: Any = None, /) -> None:
        """``exec(source, globals, locals)``, taking the code of a text from the store."""
        if isinstance(source, str):
            code = self.codes.get(source)
            if not isinstance(code, types.CodeType):  # not stored, or a damaged store
                code = compile(source, "<string>", "exec", dont_inherit=True)
                self.codes[source] = code
                self.compiled += 1
            self.used.add(source)
            source = code
        builtins.exec(source, globals, locals)

    def install(self) -> None:
        """Make ``dataclasses`` compile through :meth:`exec`, and write new code at exit."""
        import dataclasses

        dataclasses.exec = self.exec  # type: ignore[attr-defined]
        atexit.register(self.save)

    def save(self) -> None:
        """Write the store if this run compiled anything new."""
        if self.path is None or self.compiled == 0:
            return
        codes = self.codes
        if len(codes) > MAX_ENTRIES:
            codes = {text: code for text, code in codes.items() if text in self.used}
        cache_folder.save(self.path, key(), codes)
        self.compiled = 0


def _read(path: str) -> dict[str, types.CodeType]:
    codes = cache_folder.load(path, key())
    return codes if isinstance(codes, dict) else {}
