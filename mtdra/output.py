"""Writing the files a command was asked for: checked before the work, written whole or not at
all.

:func:`check_file` is called for every output path before any work starts, so that a path that
cannot be written fails at once with exit 2 rather than after a long solve. It refuses an empty
path, a folder, a missing parent folder, anything that exists and is not a regular file (a
device such as ``/dev/null``, a FIFO, a socket: renaming over it would replace it), a path that
names one of the command's inputs, and a folder that the user may not write in.

:func:`write_text` and :func:`write_chunks` write atomically: readers see the old file or the
whole new one. The data goes into a hidden temporary file beside the target, which is renamed
over the target once complete and removed on any exception: an error, SIGINT, and SIGTERM,
which ``mtdra.process`` turns into one. (SIGKILL cannot be caught and leaves the hidden file;
nothing is synced to disk, so the rename is atomic against the process dying, not against the
machine losing power.) Every failure is an :class:`InputError` naming the path:
``PATH: error: cannot write: REASON``.
"""

from __future__ import annotations

import contextlib
import os
import stat
from collections.abc import Callable, Iterable, Iterator
from typing import TYPE_CHECKING

from mtdra import resources
from mtdra.errors import InputError

if TYPE_CHECKING:
    from pathlib import Path


def _cannot(path: str | os.PathLike[str], reason: str) -> InputError:
    return InputError(f"cannot write: {reason}", filename=os.fspath(path))


def check_file(path: str | os.PathLike[str], inputs: Iterable[str | os.PathLike[str]] = ()
               ) -> str:
    """``path`` as text if a command may write its output there (see the module docstring);
    otherwise an :class:`InputError` that says why. ``inputs`` are the files the command
    reads. (Paths are handled as text here, so that writing a file does not load ``pathlib``,
    which would lengthen the programs' start.)"""
    text = os.fspath(path)
    if not text:
        raise InputError("cannot write: the output path is empty", filename="''")
    parent = os.path.dirname(text) or "."
    try:
        info = os.stat(text)
    except FileNotFoundError:
        info = None
    except NotADirectoryError:
        raise _cannot(text, f"{parent!r} is not a folder") from None
    except OSError as error:
        raise _cannot(text, error.strerror or str(error)) from None
    if info is not None:
        if stat.S_ISDIR(info.st_mode):
            raise _cannot(text, "it is a folder")
        if not stat.S_ISREG(info.st_mode):
            raise _cannot(text, "it exists and is not a regular file")
        for source in inputs:
            try:
                if os.path.samefile(source, text):
                    raise _cannot(text, "it is an input of this command")
            except OSError:
                continue
    if not os.path.isdir(parent):
        if os.path.exists(parent):
            raise _cannot(text, f"{parent!r} is not a folder")
        raise _cannot(text, f"the folder {parent!r} does not exist")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise _cannot(text, f"permission denied in the folder {parent!r}")
    return text


def check_folder(path: str | os.PathLike[str]) -> Path:
    """The output folder ``path``, created with its parents if missing; an
    :class:`InputError` if it cannot be."""
    from pathlib import Path  # here only: at the top it would lengthen every program's start

    text = os.fspath(path)
    if not text:
        raise InputError("cannot write: the output folder is empty", filename="''")
    folder = Path(text)
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except FileExistsError:
        raise _cannot(text, "it exists and is not a folder") from None
    except OSError as error:
        raise _cannot(text, error.strerror or str(error)) from None
    if not os.access(folder, os.W_OK | os.X_OK):
        raise _cannot(text, "permission denied")
    return folder


def write_text(path: str | os.PathLike[str], text: str) -> None:
    """Write ``text`` (UTF-8, ``\\n`` line ends) to ``path`` atomically."""
    write_chunks(path, [text])


def write_chunks(path: str | os.PathLike[str], chunks: Iterable[str],
                 progress: Callable[[int], None] | None = None) -> None:
    """Write the concatenated ``chunks`` to ``path`` as :func:`write_text` does; ``progress``
    is called with the bytes written so far after each chunk."""
    write_bytes(path, (chunk.encode("utf-8") for chunk in chunks), progress)


def write_bytes(path: str | os.PathLike[str], chunks: Iterable[bytes],
                progress: Callable[[int], None] | None = None) -> None:
    """Write the concatenated byte ``chunks`` to ``path`` atomically."""
    target = check_file(path)
    try:
        _write(target, chunks if progress is None else _counted(chunks, progress))
    except OSError as error:
        raise _cannot(path, error.strerror or str(error)) from None


def _counted(chunks: Iterable[bytes], progress: Callable[[int], None]) -> Iterator[bytes]:
    written = 0
    for chunk in chunks:
        yield chunk
        written += len(chunk)
        progress(written)


def _write(target: str, chunks: Iterable[bytes]) -> None:
    fd, hidden = _hidden_file(target)
    resources.writing(hidden)
    try:
        with os.fdopen(fd, "wb") as stream:
            for chunk in chunks:
                stream.write(chunk)
        os.replace(hidden, target)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(hidden)
        raise
    finally:
        resources.written(hidden)


def _hidden_file(target: str) -> tuple[int, str]:
    """A new file ``.NAME.XXXXXXXX`` beside ``target``, opened for writing (mode 0o644 less the
    umask, as the target would get). The name is random and the file made exclusively, as
    ``tempfile.mkstemp`` does; that module is not imported for it, to keep start-up short."""
    folder, name = os.path.split(target)
    for _ in range(100):
        hidden = os.path.join(folder, f".{name}.{os.urandom(6).hex()}")
        try:
            return os.open(hidden, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o644), hidden
        except FileExistsError:
            continue
    raise FileExistsError(f"no free temporary name beside {target}")
