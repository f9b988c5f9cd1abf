"""The module map: no import cycles, and imports point down the pipeline
scenario -> assemble -> engine -> results -> report (docs/architecture.md)."""

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "src" / "cosim"

#: layer of every top-level room; a module may import only rooms of a lower or equal layer
LAYERS = {
    "errors": 0, "atomic": 0, "cache": 0, "units": 0, "plotting": 0, "progress": 0, "version": 0, "spring_materials": 0,
    "safezip": 0,
    "mechanism": 1, "drives": 1, "gas": 1, "fmu_build": 1,
    "scenario": 2, "fmi": 2, "ssp": 2,
    "results": 3,
    "assemble": 4,
    "engine": 5,
    "analysis": 6, "api": 6,
    "report": 7,
    "cli": 8, "__init__": 8,
}


def module_name(path: Path) -> str:
    rel = path.relative_to(PACKAGE.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def imports(path: Path) -> set[str]:
    """Every cosim module `path` imports, at module level or inside functions."""
    tree = ast.parse(path.read_text())
    here = module_name(path).split(".")
    package = here if path.name == "__init__.py" else here[:-1]
    found = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found |= {a.name for a in node.names if a.name.startswith("cosim")}
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package[: len(package) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            if target.startswith("cosim"):
                found.add(target)
                found |= {f"{target}.{a.name}" for a in node.names}
    return found


MODULES = {module_name(p): p for p in PACKAGE.rglob("*.py")}
GRAPH = {m: {i for i in imports(p) if i in MODULES and i != m} for m, p in MODULES.items()}


def room(module: str) -> str:
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else "__init__"


def test_no_import_cycles():
    state: dict[str, int] = {}
    stack: list[str] = []

    def visit(m: str) -> None:
        state[m] = 1
        stack.append(m)
        for n in GRAPH[m]:
            if state.get(n) == 1 and not (MODULES[n].name == "__init__.py" and m.startswith(n + ".")):
                pytest.fail("import cycle: " + " -> ".join(stack[stack.index(n):] + [n]))
            if n not in state:
                visit(n)
        stack.pop()
        state[m] = 2

    for m in sorted(GRAPH):
        if m not in state:
            visit(m)


def test_imports_point_down_the_pipeline():
    wrong = [f"{m} imports {n}" for m, targets in GRAPH.items() for n in targets
             if LAYERS[room(n)] > LAYERS[room(m)]]
    assert not wrong, wrong
    assert set(LAYERS) >= {room(m) for m in MODULES}, "a new room needs its layer here and in docs/architecture.md"
