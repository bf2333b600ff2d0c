"""No function in ``ovsg/`` nests its statements deeper than four levels.

The rule: each compound statement (``for``, ``while``, ``if``, ``with``, ``try``, ``match`` and their
``async`` forms) is one level deeper than the compound statement it stands in; a function body
starts at level 0. An ``elif`` is the same level as its ``if``; ``except``, ``else``, ``finally``
and ``case`` blocks belong to their statement and add no level of their own. A nested ``def``,
``class`` or ``lambda`` starts its own count (it is checked as a function of its own).
Comprehensions are expressions and do not count. Deeper code is split into named helpers.
"""

from __future__ import annotations

import ast
from collections.abc import Iterator
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "ovsg"
MAX_DEPTH = 4
COMPOUND = (ast.For, ast.AsyncFor, ast.While, ast.If, ast.With, ast.AsyncWith, ast.Try, ast.TryStar, ast.Match)


def _blocks(node: ast.stmt) -> Iterator[list[ast.stmt]]:
    """The statement lists a compound statement holds (an ``elif`` chain is flattened by the caller)."""
    if isinstance(node, ast.Match):
        yield from (case.body for case in node.cases)
        return
    for name in ("body", "orelse", "finalbody"):
        yield getattr(node, name, [])
    for handler in getattr(node, "handlers", []):
        yield handler.body


def depth(body: list[ast.stmt]) -> int:
    """How deep compound statements nest in a statement list (0: none)."""
    deepest = 0
    for node in body:
        if not isinstance(node, COMPOUND):
            continue
        inner = 0
        for block in _blocks(node):
            if isinstance(node, ast.If) and block is node.orelse and len(block) == 1 and isinstance(block[0], ast.If):
                inner = max(inner, depth(block) - 1)  # elif: same level as the if
            else:
                inner = max(inner, depth(block))
        deepest = max(deepest, 1 + inner)
    return deepest


def functions() -> Iterator[tuple[str, ast.FunctionDef | ast.AsyncFunctionDef]]:
    for path in sorted(PACKAGE.rglob("*.py")):
        tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
        for node in ast.walk(tree):
            if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
                yield str(path.relative_to(PACKAGE.parent)), node


def violations() -> list[str]:
    return [f"{path}:{fn.name}:{d}" for path, fn in functions() if (d := depth(fn.body)) > MAX_DEPTH]


def test_depth_counts_compound_statements():
    code = """
def f(xs):
    for x in xs:
        if x:
            pass
        elif x > 1:
            while x:
                try:
                    pass
                except ValueError:
                    with open(x):
                        pass
        def g():
            if x:
                pass
"""
    (fn,) = [n for n in ast.parse(code).body if isinstance(n, ast.FunctionDef)]
    assert depth(fn.body) == 5


def test_no_function_nests_deeper_than_four_levels():
    assert violations() == []
