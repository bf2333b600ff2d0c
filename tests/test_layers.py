"""Imports inside ``ovsg`` flow one way (docs/architecture.md), and no two modules import each other.

Every import counts, at module top or inside a function, except those under
``if TYPE_CHECKING:`` (annotations only, never executed).
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "ovsg"

#: Lowest first: a module may import its own layer and the layers before it, never a later one.
LAYERS: list[tuple[str, ...]] = [
    ("registry", "resources", "word_tables", "quoting"),
    ("graph",),
    ("encoders",),
    ("scenes",),
    ("query",),
    ("spatial",),
    ("parsing",),
    ("scorers",),
    ("grounding",),
    ("benchmarks",),
    ("evaluation",),
    ("session",),
    ("batch", "view"),
    ("bench", "cli", "serve", "__init__"),
]
#: torch-only leaf: any layer may import it; it imports only the first layer.
LEAF = "models"


def layer_of(part: str) -> int:
    if part == LEAF:
        return -1
    for rank, names in enumerate(LAYERS):
        if part in names:
            return rank
    raise AssertionError(f"ovsg/{part} is in no layer of tests/test_layers.py: add it to LAYERS and the docs")


def module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def is_type_checking(node: ast.If) -> bool:
    return isinstance(node.test, ast.Name) and node.test.id == "TYPE_CHECKING"


def imported_modules(tree: ast.AST, modules: set[str]) -> set[str]:
    """``ovsg`` modules a file imports (``from ovsg.x import y`` is ``ovsg.x.y`` when y is a module)."""
    found: set[str] = set()
    stack: list[ast.AST] = [tree]
    while stack:
        node = stack.pop()
        if isinstance(node, ast.If) and is_type_checking(node):
            stack.extend(node.orelse)
            continue
        if isinstance(node, ast.Import):
            found.update(a.name for a in node.names if a.name.split(".")[0] == "ovsg")
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and (node.module or "").split(".")[0] == "ovsg":
            for alias in node.names:
                sub = f"{node.module}.{alias.name}"
                found.add(sub if sub in modules else node.module)
        stack.extend(ast.iter_child_nodes(node))
    return found


def import_graph() -> dict[str, set[str]]:
    paths = sorted(PACKAGE.rglob("*.py"))
    modules = {module_name(p) for p in paths}
    return {module_name(p): imported_modules(ast.parse(p.read_text(encoding="utf-8")), modules) for p in paths}


def part_of(module: str) -> str:
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else "__init__"


def test_imports_flow_one_way() -> None:
    upward = []
    for module, imports in import_graph().items():
        here = part_of(module)
        for target in imports:
            there = part_of(target)
            if here == there:
                continue
            allowed = layer_of(there) <= 0 if here == LEAF else layer_of(there) <= layer_of(here)
            if not allowed:
                upward.append(f"{module} imports {target}")
    assert not upward, "imports against the layer order:\n" + "\n".join(sorted(upward))


def test_no_two_modules_import_each_other() -> None:
    graph = import_graph()
    pairs = sorted(
        f"{a} <-> {b}"
        for a, imports in graph.items()
        for b in imports
        if a < b and a in graph.get(b, set()) and not (a == part_of_package(b) or b == part_of_package(a))
    )
    assert not pairs, "modules that import each other:\n" + "\n".join(pairs)


def part_of_package(module: str) -> str:
    """The package a module sits in (a package's ``__init__`` may import its own modules)."""
    return module.rsplit(".", 1)[0]


@pytest.mark.parametrize(
    "part", sorted({p.relative_to(PACKAGE).parts[0].removesuffix(".py") for p in PACKAGE.glob("*")})
)
def test_every_part_has_a_layer(part: str) -> None:
    if part in ("data", "model_configs", "checkpoints", "py.typed", "__pycache__"):
        return
    layer_of(part)
