"""mtdra's cache folder: compiled code that a run can reuse instead of making it again.

Two things are kept there, each in files whose names carry a checksum of what they were made
from: lark's standalone parser of the grammar (``mtdra.spec.parser``) and the methods that
``dataclasses`` compiles for the programs (``mtdra.dataclass_code``). A file that is missing,
damaged or made for something else only costs making its content again.
"""

from __future__ import annotations

import contextlib
import marshal
import os
from typing import Any


def path() -> str | None:
    """``$XDG_CACHE_HOME/mtdra`` (by default ``~/.cache/mtdra``), made if needed; None, for no
    cache, when it cannot be made or ``MTDRA_NO_CACHE`` is set."""
    if os.environ.get("MTDRA_NO_CACHE"):
        return None
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    folder = os.path.join(base, "mtdra")
    try:
        os.makedirs(folder, exist_ok=True)
    except OSError:
        return None
    return folder


def load(file: str, key: object) -> object:
    """What :func:`save` stored in ``file`` with ``key``; None when the file is missing,
    damaged, or holds another key."""
    try:
        with open(file, "rb") as stored:
            # Read whole: ``marshal.load`` on a file reads it object by object.
            content = marshal.loads(stored.read())
    except (OSError, ValueError, EOFError, TypeError):
        return None
    if isinstance(content, tuple) and len(content) == 2 and content[0] == key:
        return content[1]
    return None


def save(file: str, key: Any, value: Any) -> None:
    """Store ``value`` (anything ``marshal`` writes) with ``key`` in ``file``
    (:func:`store`)."""
    store(file, marshal.dumps((key, value)))


def store(file: str, data: bytes) -> None:
    """Write ``data`` to ``file``, aside and then renamed, so that a reader never sees half a
    file; a file that cannot be written is left out silently (it is only a cache)."""
    part = f"{file}.{os.getpid()}.part"
    try:
        with open(part, "wb") as out:
            out.write(data)
        os.replace(part, file)
    except OSError:
        with contextlib.suppress(OSError):
            os.unlink(part)
