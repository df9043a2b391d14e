"""The import graph of ``src/armswing`` (every import statement, lazy ones inside functions included): prints its
cycles (strongly connected components of more than one module) and the modules over 600 lines (issue 40).

    .venv/bin/python bench/diag/import_cycles.py [src/armswing]
"""

from __future__ import annotations

import ast
import sys
from pathlib import Path

MAX_LINES = 600


def import_graph(root: Path) -> dict[str, set[str]]:
    """module → the package modules it imports (``from a import b`` counts ``a`` and ``a.b`` when that is a module)."""
    mods = {}
    for path in root.rglob("*.py"):
        name = ".".join(path.relative_to(root.parent).with_suffix("").parts).removesuffix(".__init__")
        mods[name] = path
    graph: dict[str, set[str]] = {m: set() for m in mods}
    for name, path in mods.items():
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                targets = [node.module] + [f"{node.module}.{a.name}" for a in node.names]
            elif isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            else:
                continue
            graph[name] |= {t for t in targets if t in mods and t != name}
    return graph


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Tarjan's strongly connected components with more than one module."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    out: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    sys.setrecursionlimit(10000)
    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def main() -> int:
    root = Path(sys.argv[1] if len(sys.argv) > 1 else "src/armswing")
    found = cycles(import_graph(root))
    print("import cycles:", found or "none")
    long = [(str(p), n) for p in sorted(root.rglob("*.py")) if (n := len(p.read_text().splitlines())) > MAX_LINES]
    print(f"modules over {MAX_LINES} lines:", long or "none")
    return 1 if found or long else 0


if __name__ == "__main__":
    raise SystemExit(main())
