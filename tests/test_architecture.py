"""The house plan holds: sub-packages in layers with imports only downwards, no import circle, no
module using another's underscore names, no import inside a function but of an optional dependency.

The layers and the other import contracts are pyproject.toml's ``[tool.importlinter]`` (run here
through import-linter's Python API; ``lint-imports`` from the repo root says the same). import-linter
has no contract for private *names*, nor for imports inside functions: the two AST checks below do
that. Each check is also run on a small package made to break it, so that none of them can pass by
seeing nothing.
"""

from __future__ import annotations

import ast
import re
import pkgutil
import sys
import textwrap
import tomllib
from pathlib import Path

import pytest

import rlgdemod

importlinter_cli = pytest.importorskip("importlinter.cli", reason="import-linter (the [test] extra)")

ROOT = Path(__file__).resolve().parents[1]
PYPROJECT = ROOT / "pyproject.toml"
PACKAGE_DIR = Path(rlgdemod.__path__[0])

#: Optional dependencies (the extras): the only imports allowed inside a function, so that the
#: package imports without them. A module of the package that imports one at its top (e.g.
#: rlgdemod.viz.figures, which needs matplotlib) may be imported inside a function too.
OPTIONAL_DEPENDENCIES = {"matplotlib", "h5py", "dask", "distributed",
                         "threadpoolctl"}  # threads: BLAS on one thread where installed


# --------------------------------------------------------------------------------------------------
# the checks, on any package folder


def _modules(package_dir: Path, package: str):
    """(dotted name, path, AST) of every module of the package in ``package_dir``."""
    for path in sorted(package_dir.rglob("*.py")):
        parts = list(path.relative_to(package_dir).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        yield ".".join([package, *parts]), path, ast.parse(path.read_text(encoding="utf-8"))


def _private(name: str) -> bool:
    return name.startswith("_") and not (name.startswith("__") and name.endswith("__"))


def _absolute(module: str, node: ast.ImportFrom, is_package: bool) -> str:
    """The absolute module an ``from ... import`` names (relative imports resolved)."""
    if not node.level:
        return node.module or ""
    base = module.split(".")
    base = base[:len(base) - node.level + (1 if is_package else 0)]
    return ".".join(base + ([node.module] if node.module else []))


def private_imports(package_dir: Path, package: str) -> list[str]:
    """Every use of another module's underscore name: ``from pkg.a import _x``, ``import pkg._a``,
    and ``m._x`` where ``m`` is a module of the package bound by an import."""
    modules = {name: path for name, path, _ in _modules(package_dir, package)}
    found = []
    for module, path, tree in _modules(package_dir, package):
        is_package = path.name == "__init__.py"
        aliases = {}  # local name -> the package's module it is bound to
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom):
                source = _absolute(module, node, is_package)
                if source.split(".")[0] != package:
                    continue
                for alias in node.names:
                    target = f"{source}.{alias.name}"
                    if any(_private(p) for p in target.split(".")):
                        found.append(f"{path.name}:{node.lineno}: {module} imports {target}")
                    if target in modules:
                        aliases[alias.asname or alias.name] = target
            elif isinstance(node, ast.Import):
                for alias in node.names:
                    if alias.name.split(".")[0] != package:
                        continue
                    if any(_private(p) for p in alias.name.split(".")):
                        found.append(f"{path.name}:{node.lineno}: {module} imports {alias.name}")
                    if alias.asname:
                        aliases[alias.asname] = alias.name
        for node in ast.walk(tree):
            if (isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name)
                    and node.value.id in aliases and _private(node.attr)
                    and aliases[node.value.id] != module):
                found.append(f"{path.name}:{node.lineno}: {module} uses "
                             f"{aliases[node.value.id]}.{node.attr}")
    return found


def _top_level_imports(tree: ast.Module) -> set[str]:
    """Modules a module imports outside its functions (in try blocks and ifs too)."""
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda)):
            continue
        if isinstance(node, ast.Import):
            names |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module:
            names.add(node.module)
    return names


def function_level_imports(package_dir: Path, package: str,
                           optional=frozenset(OPTIONAL_DEPENDENCIES)) -> list[str]:
    """Every import inside a function, but of an optional dependency or of a module of the package
    that imports one at its top."""
    trees = list(_modules(package_dir, package))
    wraps_optional = {name for name, _, tree in trees
                      if any(m.split(".")[0] in optional for m in _top_level_imports(tree))}
    found = []
    for module, path, tree in trees:
        is_package = path.name == "__init__.py"
        for func in ast.walk(tree):
            if not isinstance(func, (ast.FunctionDef, ast.AsyncFunctionDef)):
                continue
            for node in ast.walk(func):
                if isinstance(node, ast.Import):
                    targets = [a.name for a in node.names]
                elif isinstance(node, ast.ImportFrom):
                    source = _absolute(module, node, is_package)
                    targets = [f"{source}.{a.name}" if f"{source}.{a.name}" in wraps_optional
                               else source for a in node.names]
                else:
                    continue
                for target in targets:
                    if target.split(".")[0] in optional or target in wraps_optional:
                        continue
                    found.append(f"{path.name}:{node.lineno}: {module}.{func.name} imports "
                                 f"{target}")
    return found


def layered_packages(pyproject: Path) -> dict[str, bool]:
    """The modules named in the layers contract, top first: name -> whether it must exist (an
    optional layer, in parentheses, need not)."""
    config = tomllib.loads(pyproject.read_text(encoding="utf-8"))["tool"]["importlinter"]
    (layers,) = [c["layers"] for c in config["contracts"] if c["type"] == "layers"]
    names = [name.strip() for layer in layers for name in layer.replace(":", "|").split("|")]
    return {name.strip("()"): not name.startswith("(") for name in names}


# --------------------------------------------------------------------------------------------------
# rlgdemod


def test_import_contracts_are_kept(monkeypatch):
    monkeypatch.chdir(ROOT)
    status = importlinter_cli.lint_imports(config_filename=str(PYPROJECT), no_cache=True,
                                           no_logo=True)
    assert status == 0, "an import contract is broken: run `lint-imports` for the chains"


def test_every_subpackage_has_its_layer():
    placed = layered_packages(PYPROJECT)
    present = {f"rlgdemod.{m.name}" for m in pkgutil.iter_modules([str(PACKAGE_DIR)])
               if m.name != "__main__" and not m.name.startswith("lib")}
    assert present - set(placed) == set(), "place the new sub-package in pyproject's layers"
    required = {name for name, must in placed.items() if must}
    assert required - present == set(), "the layers contract names a module that does not exist"


def test_no_module_uses_another_modules_underscore_names():
    assert private_imports(PACKAGE_DIR, "rlgdemod") == []


def test_imports_inside_functions_only_of_optional_dependencies():
    assert function_level_imports(PACKAGE_DIR, "rlgdemod") == []


# --------------------------------------------------------------------------------------------------
# the checks see what they are meant to see


def _write_package(root: Path, files: dict[str, str]) -> Path:
    for name, text in files.items():
        path = root / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(textwrap.dedent(text))
    return root


BROKEN = {
    "archpkg/__init__.py": "",
    "archpkg/low/__init__.py": "",
    "archpkg/low/a.py": """
        import archpkg.high.b  # upward
        from archpkg.low import c
        from archpkg.low.c import _secret  # another module's private name

        def f():
            import json  # not optional
            import matplotlib  # optional: allowed
            from archpkg.low import plotting  # wraps an optional dependency: allowed
            return c._hidden  # private attribute through a module alias
        """,
    "archpkg/low/c.py": """
        from archpkg.low import a  # a circle with a
        _secret = 1
        _hidden = 2
        """,
    "archpkg/low/plotting.py": """
        try:
            import matplotlib
        except ImportError:
            matplotlib = None
        """,
    "archpkg/high/__init__.py": "",
    "archpkg/high/b.py": "from archpkg.low import a\n",
}


def test_the_ast_checks_find_what_they_forbid(tmp_path):
    pkg = _write_package(tmp_path, BROKEN) / "archpkg"
    private = private_imports(pkg, "archpkg")
    assert len(private) == 2
    assert any("archpkg.low.c._secret" in p for p in private)
    assert any("uses archpkg.low.c._hidden" in p for p in private)
    assert function_level_imports(pkg, "archpkg") == ["a.py:7: archpkg.low.a.f imports json"]


def test_import_linter_breaks_on_an_upward_import_and_a_circle(tmp_path, monkeypatch):
    _write_package(tmp_path, BROKEN)
    config = tmp_path / "contracts.toml"
    config.write_text(textwrap.dedent("""
        [tool.importlinter]
        root_package = "archpkg"

        [[tool.importlinter.contracts]]
        name = "layers"
        type = "layers"
        layers = ["archpkg.high", "archpkg.low"]

        [[tool.importlinter.contracts]]
        name = "acyclic"
        type = "acyclic_siblings"
        ancestors = ["archpkg", "archpkg.*"]
        """))
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.chdir(tmp_path)
    for contract in ("layers", "acyclic"):
        status = importlinter_cli.lint_imports(config_filename=str(config), no_cache=True,
                                               no_logo=True, limit_to_contracts=(contract,))
        assert status == 1, contract
    sys.modules.pop("archpkg", None)


def test_ci_runs_the_slow_tests_too():
    # `slow` only lets a developer skip them (-m "not slow"); CI must not
    config = tomllib.loads(PYPROJECT.read_text(encoding="utf-8"))["tool"]["pytest"]["ini_options"]
    assert "slow" not in config.get("addopts", "")
    ci = (ROOT / ".ci" / "run").read_text(encoding="utf-8")
    assert re.search(r"^[^#\n]*\bpytest\b", ci, re.M) and "not slow" not in ci


# --------------------------------------------------------------------------------------------------
# module size (issue 14): the splits of one session regrew in the next one's merges, unnoticed

#: A module may run past this only when its docstring says why, and by how much.
MODULE_LINES = 600
_WHY_LONG = re.compile(r"Why this module is long \(about (\d+) lines\)")


def long_modules(package_dir: Path, package: str, limit: int = MODULE_LINES) -> list[str]:
    """The modules over ``limit`` lines whose docstring does not say "Why this module is long
    (about N lines)", or that have grown more than 10 % past that N."""
    found = []
    for name, path, tree in _modules(package_dir, package):
        lines = len(path.read_text(encoding="utf-8").splitlines())
        if lines <= limit:
            continue
        why = _WHY_LONG.search(ast.get_docstring(tree) or "")
        if why is None:
            found.append(f"{name}: {lines} lines, and its docstring does not say why")
        elif lines > 1.1 * int(why.group(1)):
            found.append(f"{name}: {lines} lines, more than 10 % past the {why.group(1)} its "
                         f"docstring explains")
    return found


def test_no_module_is_long_without_saying_why():
    assert long_modules(PACKAGE_DIR, "rlgdemod") == []


def test_the_size_check_finds_a_long_module(tmp_path):
    pkg = tmp_path / "sizepkg"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("")
    body = "x = 1\n" * 20
    (pkg / "plain.py").write_text('"""A module."""\n' + body)
    (pkg / "said.py").write_text('"""Why this module is long (about 21 lines): one table."""\n' + body)
    (pkg / "grown.py").write_text('"""Why this module is long (about 12 lines): one table."""\n' + body)
    assert [f.split(":")[0] for f in long_modules(pkg, "sizepkg", limit=10)] == ["sizepkg.grown",
                                                                                 "sizepkg.plain"]
