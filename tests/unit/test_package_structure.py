"""The package's layering: no import circle, physics formulae that depend on nothing above them,
a public API that loads numba only when the engine is asked for, and kernels whose numba cache is
hit by a second process."""

from __future__ import annotations

import ast
import os
import subprocess
import sys
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[2] / "src" / "saltation"


def module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def modules() -> dict[str, Path]:
    return {module_name(p): p for p in PACKAGE.rglob("*.py")}


def public_api() -> dict[str, str]:
    """The lazy names of ``saltation/__init__.py`` (``_PUBLIC``: name -> module)."""
    tree = ast.parse((PACKAGE / "__init__.py").read_text())
    for node in tree.body:
        if isinstance(node, ast.Assign) and getattr(node.targets[0], "id", "") == "_PUBLIC":
            return {k: f"saltation.{v}" for k, v in ast.literal_eval(node.value).items()}
    raise AssertionError("saltation/__init__.py has no _PUBLIC table")


def imports_of(name: str, path: Path, known: set[str]) -> set[str]:
    """The package modules ``name`` imports, at module level or inside functions (a lazy import
    closes a circle just as well); a name of the lazy public API counts as its module."""
    api = public_api()
    is_package = path.name == "__init__.py"
    base = name if is_package else name.rpartition(".")[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            found |= {alias.name for alias in node.names}
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                anchor = base.rsplit(".", node.level - 1)[0] if node.level > 1 else base
                target = f"{anchor}.{node.module}" if node.module else anchor
            else:
                target = node.module or ""
            for alias in node.names:
                sub = f"{target}.{alias.name}"
                if target == "saltation" and alias.name in api:
                    found.add(api[alias.name])
                else:
                    found.add(sub if sub in known else target)
    return {m for m in found if m in known and m != name}


def import_graph() -> dict[str, set[str]]:
    mods = modules()
    return {name: imports_of(name, path, set(mods)) for name, path in mods.items()}


def find_cycle(graph: dict[str, set[str]]) -> list[str] | None:
    colour = dict.fromkeys(graph, 0)  # 0 unseen, 1 on the stack, 2 done
    stack: list[str] = []

    def visit(node):
        colour[node] = 1
        stack.append(node)
        for nxt in sorted(graph[node]):
            if colour[nxt] == 1:
                return stack[stack.index(nxt) :] + [nxt]
            if colour[nxt] == 0 and (cycle := visit(nxt)):
                return cycle
        stack.pop()
        colour[node] = 2
        return None

    for node in sorted(graph):
        if colour[node] == 0 and (cycle := visit(node)):
            return cycle
    return None


def test_the_graph_walker_finds_a_planted_circle():
    graph = {"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": set()}
    assert find_cycle(graph) == ["a", "b", "c", "a"]
    assert find_cycle({"a": {"b"}, "b": set()}) is None


def test_the_walker_sees_relative_and_lazy_imports():
    graph = import_graph()
    assert "saltation.simulation" in graph["saltation.coupling"]  # from .simulation import ...
    assert "saltation.run" in graph["saltation.cli"]  # from . import run_simulation (the lazy public API)
    assert "saltation.impl.layout" in graph["saltation.tracker"]  # from .impl import layout


def test_the_package_has_no_import_circle():
    assert find_cycle(import_graph()) is None


def test_physics_formulae_import_nothing_of_the_package_but_the_jit_flags():
    graph = import_graph()
    for name, deps in graph.items():
        if name.startswith("saltation.physics"):
            assert deps <= {"saltation.jit", "saltation.physics"}, (name, deps)


def test_the_jit_flags_and_the_beds_sit_below_the_kernels():
    graph = import_graph()
    assert graph["saltation.jit"] == set()
    for name, deps in graph.items():
        if name.startswith(("saltation.beds", "saltation.physics", "saltation.analysis")):
            assert not any(d.startswith("saltation.impl") for d in deps), (name, deps)


def test_the_procedure_imports_neither_its_exporters_nor_the_coupling():
    deps = import_graph()["saltation.simulation"]
    assert not any(d.startswith(("saltation.output", "saltation.coupling", "saltation.run")) for d in deps), deps


def run_python(code: str) -> str:
    env = dict(os.environ, NUMBA_NUM_THREADS="1")
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, env=env).stdout


def test_the_parameters_of_the_public_api_load_without_numba():
    out = run_python(
        "import sys\nfrom saltation import RunParameters, ParameterError\n"
        "RunParameters.from_dict({'shields': 0.3})\nprint('numba' in sys.modules, 'xarray' in sys.modules)"
    )
    assert out.split() == ["False", "False"]


def test_the_public_api_names_the_engine_entry_points():
    import saltation
    from saltation.run import run_simulation
    from saltation.simulation import simulate

    assert saltation.run_simulation is run_simulation
    assert saltation.simulate is simulate
    assert {"RunParameters", "ParameterError", "run_simulation", "simulate"} <= set(saltation.__all__)


CACHE_PROBE = """
import sys
import numba
from saltation.warmup import compile_kernels
compile_kernels()
hits = misses = 0
missed = []
for name, module in list(sys.modules.items()):
    if not name.startswith("saltation"):
        continue
    for value in vars(module).values():
        if isinstance(value, numba.core.registry.CPUDispatcher) and value.__module__ == name:
            hits += sum(value.stats.cache_hits.values())
            misses += sum(value.stats.cache_misses.values())
            missed += [value.__qualname__] * sum(value.stats.cache_misses.values())
print(hits, misses, *sorted(set(missed)))
"""


@pytest.mark.slow  # compiles the whole engine into an empty numba cache
def test_a_second_process_loads_every_kernel_from_the_cache(tmp_path):
    """After ``saltation compile`` a new process runs both stages without compiling anything:
    numba's cache is hit for every kernel, including those that take the namedtuple bundles of
    impl/layout.py."""
    env = dict(os.environ, NUMBA_NUM_THREADS="1", NUMBA_CACHE_DIR=str(tmp_path / "cache"))
    subprocess.run([sys.executable, "-m", "saltation.cli", "compile"], check=True, env=env, capture_output=True)
    out = subprocess.run([sys.executable, "-c", CACHE_PROBE], check=True, env=env, capture_output=True, text=True)
    hits, misses, *missed = out.stdout.split()
    assert int(hits) > 0
    assert int(misses) == 0, f"compiled again in a second process: {missed}"
