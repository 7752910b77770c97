"""The programs' store of the code that ``dataclasses`` compiles (``mtdra.dataclass_code``):
classes made from stored code are the classes ``dataclasses`` makes without it, a run that
finds the code stored compiles nothing, and a damaged or foreign store only costs compiling."""

from __future__ import annotations

import json
import marshal
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from mtdra import dataclass_code
from mtdra.dataclass_code import CodeCache

# Dataclasses of every kind the generated code differs by: frozen or not, slots, defaults,
# factories, fields left out of the comparison or the repr, a ClassVar, inheritance, and
# annotations that are strings (``from __future__ import annotations``) or objects.
CLASSES = '''
from __future__ import annotations
import dataclasses
from dataclasses import dataclass, field
from typing import ClassVar

@dataclass(frozen=True, slots=True)
class Leaf:
    value: int
    span: tuple[int, int] | None = field(default=None, compare=False, repr=False)

@dataclass(frozen=True)
class Pair:
    left: Leaf
    right: Leaf
    tags: tuple[str, ...] = ()
    kind: ClassVar[str] = "pair"

@dataclass
class Box:
    items: list[int] = field(default_factory=list)
    name: str = "box"

@dataclass(order=True)
class Ordered(Box):
    rank: int = 0
'''

DESCRIBE = '''
import inspect, json
def describe(module):
    out = {}
    for name in ("Leaf", "Pair", "Box", "Ordered"):
        cls = getattr(module, name)
        out[name] = {
            "signature": str(inspect.signature(cls)),
            "init annotations": {k: str(v) for k, v in cls.__init__.__annotations__.items()},
            "methods": sorted(k for k, v in vars(cls).items() if callable(v)),
            "match args": list(getattr(cls, "__match_args__", ())),
        }
    leaf, other = module.Leaf(1, (0, 1)), module.Leaf(1, (5, 6))
    pair = module.Pair(leaf, module.Leaf(2))
    try:
        leaf.value = 3
        frozen = "assigned"
    except dataclasses.FrozenInstanceError as error:
        frozen = str(error)
    out["behaviour"] = {
        "repr": [repr(leaf), repr(pair), repr(module.Box()), repr(module.Ordered([1], "o", 2))],
        "equal ignoring span": leaf == other and hash(leaf) == hash(other),
        "frozen": frozen,
        "order": module.Ordered(rank=1) < module.Ordered(rank=2),
        "fresh factory": module.Box().items is not module.Box().items,
    }
    return out
'''


def _describe_classes(tmp_path: Path, store: Path | None) -> dict[str, object]:
    """Make the classes in a fresh interpreter, through the store at ``store`` (or without
    one), and describe them; also report how many texts were compiled."""
    (tmp_path / "dcmodule.py").write_text(CLASSES, encoding="utf-8")
    script = textwrap.dedent(f"""
        import dataclasses, json, sys
        sys.path.insert(0, {str(tmp_path)!r})
        from mtdra.dataclass_code import CodeCache
        codes = None
        if {store is not None!r}:
            codes = CodeCache({str(store)!r})
            codes.install()
        import dcmodule
    """) + DESCRIBE + textwrap.dedent("""
        result = describe(dcmodule)
        if codes is not None:
            result["compiled"] = codes.compiled
            result["used"] = len(codes.used)
        print(json.dumps(result))
    """)
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                          timeout=60, check=False)
    assert done.returncode == 0, done.stderr
    result: dict[str, object] = json.loads(done.stdout)
    return result


def test_stored_code_makes_the_classes_dataclasses_makes(tmp_path: Path) -> None:
    store = tmp_path / "store.marshal"
    plain = _describe_classes(tmp_path, None)
    first = _describe_classes(tmp_path, store)
    assert store.exists()  # written at exit
    second = _describe_classes(tmp_path, store)
    assert first.pop("compiled") == first["used"] and first["used"] > 10
    assert second.pop("compiled") == 0 and second.pop("used") == first.pop("used")
    assert first == plain and second == plain
    # The string annotations of the classes stay strings in __init__, as without the store:
    # the store compiles without this test's (or mtdra's) __future__ flags.
    behaviour = plain["Leaf"]
    assert isinstance(behaviour, dict)
    assert behaviour["init annotations"]["value"] == "int"


def test_a_damaged_or_foreign_store_is_compiled_again(tmp_path: Path) -> None:
    text = "def f():\n    return 41 + 1\n"
    store = tmp_path / "store.marshal"
    for content in (b"not marshal", marshal.dumps(("another key", {text: None})),
                    marshal.dumps((dataclass_code.key(), {text: "not code"}))):
        store.write_bytes(content)
        codes = CodeCache(str(store))
        namespace: dict[str, object] = {}
        codes.exec(text, {}, namespace)
        assert codes.compiled == 1
        function = namespace["f"]
        assert callable(function) and function() == 42
        codes.save()
        again = CodeCache(str(store))
        again.exec(text, {}, {})
        assert again.compiled == 0


def test_a_store_that_grows_too_large_keeps_the_latest_run(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    store = tmp_path / "store.marshal"
    old = CodeCache(str(store))
    for n in range(3):
        old.exec(f"x = {n}\n", {}, {})
    old.save()
    monkeypatch.setattr(dataclass_code, "MAX_ENTRIES", 3)
    latest = CodeCache(str(store))
    latest.exec("x = 1\n", {}, {})
    latest.exec("x = 'new'\n", {}, {})
    latest.save()
    assert sorted(CodeCache(str(store)).codes) == ["x = 'new'\n", "x = 1\n"]


def test_the_programs_store_the_code_once(tmp_path: Path) -> None:
    spec = Path(__file__).resolve().parents[1] / "examples" / "paper_example1.gr1"
    env = {**os.environ, "XDG_CACHE_HOME": str(tmp_path)}
    env.pop("MTDRA_NO_CACHE", None)
    runs = []
    for _ in range(2):
        done = subprocess.run([sys.executable, "-m", "mtdra.cli", "check", str(spec)],
                              capture_output=True, text=True, timeout=120, env=env, check=False)
        assert done.returncode == 0, done.stderr
        stores = sorted((tmp_path / "mtdra").glob("dataclass-code-*.marshal"))
        assert len(stores) == 1
        runs.append((done.stdout, stores[0].stat().st_mtime_ns, stores[0].read_bytes()))
    # The second run found everything stored and wrote nothing.
    assert runs[0] == runs[1]
    env["MTDRA_NO_CACHE"] = "1"
    empty = tmp_path / "none"
    env["XDG_CACHE_HOME"] = str(empty)
    done = subprocess.run([sys.executable, "-m", "mtdra.cli", "check", str(spec)],
                          capture_output=True, text=True, timeout=120, env=env, check=False)
    assert done.returncode == 0 and done.stdout == runs[0][0]
    assert not empty.exists()
