"""The verifier must not trust the solver it checks, and the solving library must not pull in
the verifier (``mtdra.verify``) or the exporters (``mtdra.exporters``). The verifier and the
exporters do not import each other: what both read is in ``mtdra.formats``, which imports
nothing but ``mtdra.errors``, ``mtdra.readers``, ``mtdra.spec`` and the standard library.

Checked two ways: by importing in a fresh interpreter and looking at ``sys.modules``, and by
reading every ``import`` statement in ``verify/``, ``exporters/`` and ``mtdra/formats/`` (which
also catches imports inside functions).
"""

from __future__ import annotations

import ast
import json
import subprocess
import sys
from pathlib import Path

import mtdra.exporters
import mtdra.formats
import mtdra.verify

FORBIDDEN_IN_VERIFY = ("mtdra.gr1", "mtdra.symbolic", "mtdra.strategy", "mtdra.exporters", "dd")
# The symbolic mode has its own BDD code on dd; it still may not touch the solver's.
SYMBOLIC_MODULE = "mtdra.verify.symbolic_check"
FORBIDDEN_IN_SYMBOLIC = ("mtdra.gr1", "mtdra.symbolic", "mtdra.strategy", "mtdra.exporters")
FORBIDDEN_IN_EXPORTERS = ("mtdra.verify",)
ALLOWED_IN_FORMATS = ("mtdra.errors", "mtdra.readers", "mtdra.spec", "mtdra.formats")
VERIFY_DIR = Path(mtdra.verify.__file__).parent
EXPORTERS_DIR = Path(mtdra.exporters.__file__).parent
FORMATS_DIR = Path(mtdra.formats.__file__).parent
DYNAMIC = ("__import__", "importlib")


def _modules_after(code: str) -> set[str]:
    """The module names loaded after running ``code`` in a fresh interpreter."""
    script = code + "\nimport json, sys\nprint(json.dumps(sorted(sys.modules)))\n"
    done = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, check=True
    )
    return set(json.loads(done.stdout.splitlines()[-1]))


def _is_forbidden(module: str, forbidden: tuple[str, ...]) -> bool:
    return any(module == f or module.startswith(f + ".") for f in forbidden)


def _verify_modules() -> list[str]:
    return sorted(f"mtdra.verify.{p.stem}" for p in VERIFY_DIR.glob("*.py")
                  if p.stem != "__init__" and f"mtdra.verify.{p.stem}" != SYMBOLIC_MODULE)


def _modules_of(package: str, folder: Path) -> list[str]:
    return sorted(f"{package}.{p.stem}" for p in folder.glob("*.py") if p.stem != "__init__")


def _imports(path: Path) -> list[tuple[int, str]]:
    """(line, name) for every module and imported name of every import in ``path``, anywhere
    in the file; ``__import__`` and ``importlib.import_module`` calls as those names."""
    found: list[tuple[int, str]] = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"), str(path))):
        names: list[str] = []
        if isinstance(node, ast.Import):
            names = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom) and node.module is not None:
            names = [node.module] + [f"{node.module}.{a.name}" for a in node.names]
        elif isinstance(node, ast.Call) and getattr(node.func, "id", None) == "__import__":
            names = ["__import__"]
        elif isinstance(node, ast.Attribute) and node.attr == "import_module":
            names = ["importlib.import_module"]
        found += [(getattr(node, "lineno", 0), n) for n in names]
    return found


def test_importing_every_verify_module_loads_no_solver_code() -> None:
    modules = _verify_modules()
    assert "mtdra.verify.strategy_check" in modules and "mtdra.verify.explicit_solver" in modules
    # The CLI also loads the spec parser when it runs; load it here too.
    code = "\n".join(f"import {m}" for m in [*modules, "mtdra.spec"])
    loaded = _modules_after(code)
    assert "mtdra.verify.strategy_check" in loaded  # the imports did happen
    bad = sorted(m for m in loaded if _is_forbidden(m, FORBIDDEN_IN_VERIFY))
    assert bad == []


def test_the_symbolic_mode_loads_dd_but_no_solver_code() -> None:
    loaded = _modules_after(f"import {SYMBOLIC_MODULE}")
    assert SYMBOLIC_MODULE in loaded and "dd" in loaded
    assert sorted(m for m in loaded if _is_forbidden(m, FORBIDDEN_IN_SYMBOLIC)) == []


def test_running_the_verifier_cli_loads_no_solver_code(tmp_path: Path) -> None:
    strategy = tmp_path / "s.json"
    strategy.write_text("{}", encoding="utf-8")
    code = (
        "import mtdra.verify.cli\n"
        f"assert mtdra.verify.cli.main([{str(strategy)!r}]) == 2\n"
    )
    loaded = _modules_after(code)
    assert sorted(m for m in loaded if _is_forbidden(m, FORBIDDEN_IN_VERIFY)) == []


def test_no_import_statement_in_verify_names_the_solver() -> None:
    offenders: list[str] = []
    files = sorted(VERIFY_DIR.glob("*.py"))
    assert len(files) >= 5
    for path in files:
        forbidden = (FORBIDDEN_IN_SYMBOLIC if f"mtdra.verify.{path.stem}" == SYMBOLIC_MODULE
                     else FORBIDDEN_IN_VERIFY)
        offenders += [f"{path.name}:{line}: {n}" for line, n in _imports(path)
                      if _is_forbidden(n, forbidden) or n.startswith(DYNAMIC)]
    assert offenders == []


def test_no_import_statement_in_exporters_names_the_verifier() -> None:
    files = sorted(EXPORTERS_DIR.glob("*.py"))
    assert len(files) >= 5
    offenders = [f"{path.name}:{line}: {n}" for path in files for line, n in _imports(path)
                 if _is_forbidden(n, FORBIDDEN_IN_EXPORTERS) or n.startswith(DYNAMIC)]
    assert offenders == []


def test_importing_every_exporter_loads_no_verifier_code() -> None:
    modules = _modules_of("mtdra.exporters", EXPORTERS_DIR)
    assert "mtdra.exporters.promela" in modules and "mtdra.exporters.registry" in modules
    loaded = _modules_after("\n".join(f"import {m}" for m in modules))
    assert "mtdra.exporters.promela" in loaded and "mtdra.formats.strategy_file" in loaded
    assert sorted(m for m in loaded if _is_forbidden(m, FORBIDDEN_IN_EXPORTERS)) == []


def test_formats_import_only_errors_readers_spec_and_the_standard_library() -> None:
    files = sorted(FORMATS_DIR.glob("*.py"))
    assert {"strategy_file.py", "slugs_names.py"} <= {path.name for path in files}
    offenders = [
        f"{path.name}:{line}: {n}" for path in files for line, n in _imports(path)
        if n.startswith(DYNAMIC) or not (
            _is_forbidden(n, ALLOWED_IN_FORMATS) if n.split(".")[0] == "mtdra"
            else n.split(".")[0] in sys.stdlib_module_names)
    ]
    assert offenders == []


def test_importing_the_formats_loads_neither_verifier_nor_exporters_nor_solver() -> None:
    modules = _modules_of("mtdra.formats", FORMATS_DIR)
    loaded = _modules_after("\n".join(f"import {m}" for m in modules))
    assert "mtdra.formats.strategy_file" in loaded and "mtdra.formats.slugs_names" in loaded
    forbidden = (*FORBIDDEN_IN_VERIFY, *FORBIDDEN_IN_EXPORTERS)
    assert sorted(m for m in loaded if _is_forbidden(m, forbidden)) == []


def test_the_forbidden_list_would_catch_a_solver_import() -> None:
    # Guard against a check that cannot fail: importing the solver does load these modules.
    loaded = _modules_after(
        "from mtdra.gr1 import solve\nfrom mtdra.spec import parse_spec\n"
        "solve(parse_spec('spec s\\nsys y : bool\\nguarantee G F y\\n'))"
    )
    assert {"mtdra.gr1", "mtdra.symbolic", "dd"} <= loaded


def test_importing_mtdra_loads_neither_verify_nor_exporters() -> None:
    # The library proper; the command line may load ``mtdra.verify.command`` lazily for a
    # subcommand.
    loaded = _modules_after("import mtdra, mtdra.spec, mtdra.gr1, mtdra.strategy")
    assert "mtdra.gr1" in loaded
    assert sorted(m for m in loaded if _is_forbidden(m, ("mtdra.verify", "mtdra.exporters"))) == []
