"""Reading the JSON and YAML files users give, with bounds checked before the data is built.

Both readers refuse, with a located :class:`InputError` rather than a ``RecursionError`` or a
hang:

* nesting deeper than :data:`MAX_NESTING` lists or mappings (the file formats mtdra reads nest
  at most six levels deep);
* integers longer than Python's limit for converting text to ``int`` (4300 digits).

YAML aliases are not expanded (the safe loader shares the aliased object), so an alias bomb is
read in linear time; messages show values through :func:`short`, which prints at most a few
elements of any list or mapping, so that reporting such a value stays cheap too.

This module imports nothing of the solver, the verifier or the exporters: any of them may use it.
"""

from __future__ import annotations

import json
import reprlib
import sys
from typing import Any

import yaml

from mtdra.errors import InputError, Span

MAX_NESTING = 100
"""Deepest nesting of lists and mappings accepted in a JSON or YAML file."""

_SHORT = reprlib.Repr()
_SHORT.maxlevel = 2
_SHORT.maxlist = _SHORT.maxtuple = _SHORT.maxdict = _SHORT.maxset = 4
_SHORT.maxstring = _SHORT.maxother = 60
_SHORT.maxlong = 40


def short(value: object) -> str:
    """``repr(value)`` cut short: a few elements of each container, two levels deep, long
    strings and integers elided (``...``)."""
    return _SHORT.repr(value)


def _span(line: int, col: int) -> Span:
    """The 1-based span of one character."""
    return Span(line, col, line, col + 1)


def _mark_span(mark: Any) -> Span | None:
    """The span of a YAML mark (0-based), if there is one."""
    return None if mark is None else _span(mark.line + 1, mark.column + 1)


def parse_json(text: str, filename: str) -> Any:
    """The data of a JSON text; an :class:`InputError` located in ``filename`` otherwise."""
    _check_json_nesting(text, filename)
    try:
        return json.loads(text)
    except json.JSONDecodeError as error:
        raise InputError(f"not valid JSON: {error.msg}", _span(error.lineno, error.colno),
                         filename=filename, source=text) from None
    except ValueError as error:  # an integer beyond Python's digit limit
        raise InputError(f"not valid JSON: {_digits_message(error)}",
                         filename=filename) from None


def _check_json_nesting(text: str, filename: str) -> None:
    depth = 0
    in_string = escaped = False
    line, line_start = 1, 0
    for index, char in enumerate(text):
        if in_string:
            if escaped:
                escaped = False
            elif char == "\\":
                escaped = True
            elif char == '"':
                in_string = False
        elif char == '"':
            in_string = True
        elif char in "[{":
            depth += 1
            if depth > MAX_NESTING:
                raise InputError(f"nested more than {MAX_NESTING} levels deep",
                                 _span(line, index - line_start + 1), filename=filename,
                                 source=text)
        elif char in "]}":
            depth -= 1
        if char == "\n":
            line, line_start = line + 1, index + 1


def parse_yaml(text: str, filename: str) -> Any:
    """The data of a YAML text (safe loader); an :class:`InputError` located in ``filename``
    otherwise, also for a mapping that gives a key twice (the loader would keep the last one
    without a word), named by its key path."""
    try:
        _check_yaml_events(text, filename)
        _no_duplicate_keys(yaml.compose(text, Loader=yaml.SafeLoader), text, filename)
        return yaml.safe_load(text)
    except yaml.YAMLError as error:
        span = _mark_span(getattr(error, "problem_mark", None))
        problem = getattr(error, "problem", None) or str(error)
        raise InputError(f"not valid YAML: {problem}", span, filename=filename,
                         source=text) from None


def _check_yaml_events(text: str, filename: str) -> None:
    """Walk the YAML event stream (an iterative parser) for the bounds of the module
    docstring, before the loader builds anything."""
    limit = sys.get_int_max_str_digits() or None
    depth = 0
    for event in yaml.parse(text, Loader=yaml.SafeLoader):
        if isinstance(event, (yaml.SequenceStartEvent, yaml.MappingStartEvent)):
            depth += 1
            if depth > MAX_NESTING:
                raise InputError(f"nested more than {MAX_NESTING} levels deep",
                                 _mark_span(event.start_mark), filename=filename, source=text)
        elif isinstance(event, (yaml.SequenceEndEvent, yaml.MappingEndEvent)):
            depth -= 1
        elif (isinstance(event, yaml.ScalarEvent) and limit is not None
              and event.style is None and len(event.value) > limit
              and event.value.lstrip("+-").replace("_", "").isdigit()):
            raise InputError(f"an integer of {len(event.value)} digits (at most {limit})",
                             _mark_span(event.start_mark), filename=filename, source=text)


def _no_duplicate_keys(root: Any, text: str, filename: str) -> None:
    """Refuse a mapping that gives one key twice; the error is at the second one and names its
    key path (``grid.rows``, ``defenders[1].start``), the first such key in the text if there
    are several. Keys are compared as written with their type (``1`` and ``'1'`` are
    different keys to the loader); the merge key ``<<`` counts too, as the loader keeps only
    the last of two (``<<: [*a, *b]`` merges both). Walked with an explicit stack; an alias is
    not walked again."""
    pending: list[tuple[Any, str]] = [] if root is None else [(root, "")]
    seen_nodes: set[int] = set()
    first: tuple[Any, str] | None = None  # the repeated key earliest in the text, its path
    while pending:
        node, where = pending.pop()
        if id(node) in seen_nodes:
            continue
        seen_nodes.add(id(node))
        if isinstance(node, yaml.MappingNode):
            keys: set[tuple[str, str]] = set()
            children = []
            for key, value in node.value:
                name = str(key.value)
                inner = f"{where}.{name}" if where else name
                if isinstance(key, yaml.ScalarNode):
                    if (key.tag, name) in keys and (
                            first is None or key.start_mark.index < first[0].start_mark.index):
                        first = (key, inner)
                    keys.add((key.tag, name))
                children.append((value, inner))
            pending.extend(reversed(children))
        elif isinstance(node, yaml.SequenceNode):
            pending.extend((item, f"{where}[{number}]")
                           for number, item in reversed(list(enumerate(node.value))))
    if first is not None:
        key, path = first
        raise InputError(f"{path}: given twice", _mark_span(key.start_mark), filename=filename,
                         source=text)


def _digits_message(error: ValueError) -> str:
    text = str(error)
    return text.split(";")[0] if "digits" in text else text
