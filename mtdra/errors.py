"""Errors raised on bad user input.

Every error a user can cause is an ``MtdraError``. It carries an optional source position and
formats itself the way compilers do::

    spec.gr1:3:12: error: undeclared name 'xx' (did you mean 'x'?)
        guarantee G xx
                    ^^
The command-line front end prints ``str(error)`` and exits with code 2; nothing else should
reach the user as a traceback.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True, slots=True)
class Span:
    """A region of source text: 1-based line and column, end exclusive."""

    line: int
    col: int
    end_line: int
    end_col: int


class MtdraError(Exception):
    """Base class of every error caused by user input."""

    def __init__(
        self,
        message: str,
        span: Span | None = None,
        *,
        filename: str | None = None,
        source: str | None = None,
        hint: str | None = None,
    ) -> None:
        super().__init__(message)
        self.message = message
        self.span = span
        self.filename = filename
        self.source = source
        self.hint = hint

    def located(self, filename: str | None, source: str | None) -> MtdraError:
        """Fill in the file name and text if they are not known yet; return self."""
        if self.filename is None:
            self.filename = filename
        if self.source is None:
            self.source = source
        return self

    def __str__(self) -> str:
        where = self.filename or "<input>"
        lines: list[str] = []
        if self.span is None:
            lines.append(f"{where}: error: {self.message}")
        else:
            lines.append(f"{where}:{self.span.line}:{self.span.col}: error: {self.message}")
            context = _caret_context(self.source, self.span)
            if context:
                lines.append(context)
        if self.hint:
            lines.append(f"hint: {self.hint}")
        return "\n".join(lines)


class SpecError(MtdraError, ValueError):
    """A specification that does not parse or does not check."""


class InputError(MtdraError, ValueError):
    """Bad input other than a specification: a JSON or YAML file, a command-line value."""


CONTEXT_WIDTH = 100
"""Characters of the offending line shown around the error; a longer line is cut to a window
of this width, marked with ``...``."""


def _caret_context(source: str | None, span: Span) -> str:
    if source is None:
        return ""
    text_lines = source.splitlines()
    if not 1 <= span.line <= len(text_lines):
        return ""
    text = text_lines[span.line - 1].replace("\t", " ")
    start = max(span.col - 1, 0)
    if len(text) > CONTEXT_WIDTH:
        left = max(0, min(start - CONTEXT_WIDTH // 2, len(text) - CONTEXT_WIDTH))
        window = text[left:left + CONTEXT_WIDTH]
        prefix = "..." if left > 0 else ""
        suffix = "..." if left + CONTEXT_WIDTH < len(text) else ""
        text = prefix + window + suffix
        start = start - left + len(prefix)
        span = Span(span.line, start + 1, span.end_line,
                    min(span.end_col - left + len(prefix), len(prefix) + len(window) + 1))
    if span.end_line == span.line and span.end_col > span.col:
        width = span.end_col - span.col
    else:
        width = max(len(text) - start, 1)
    width = max(1, min(width, max(len(text) - start, 1)))
    return f"    {text}\n    {' ' * start}{'^' * width}"
