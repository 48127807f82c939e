"""The package layout of DESIGN.md, checked on the source: who may import whom.

``protocol`` imports nothing of ours; ``agents`` and ``coach`` reach the server only over sockets;
inside ``server/`` a folder imports only the folders below it in the cycle (net and physics at
the bottom, stadium/timer/cli at the top), and no module imports another that imports it back.
Imports under ``if TYPE_CHECKING:`` are annotations, not dependencies, and are not counted.
"""

from __future__ import annotations

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
# rank of each server folder in one cycle: a folder may import only lower ranks (or itself)
RANK = {"net": 0, "physics": 0, "sensors": 1, "referee": 2, "coaches": 3, "logs": 4, "": 5}


def _runtime_imports(path: Path) -> set[str]:
    tree = ast.parse(path.read_text())
    typing_only: set[int] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            typing_only.update(id(n) for n in ast.walk(node))
    found: set[str] = set()
    for node in ast.walk(tree):
        if id(node) in typing_only:
            continue
        if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            for alias in node.names:
                sub = f"{node.module}.{alias.name}"
                is_module = (ROOT / Path(*sub.split("."))).with_suffix(".py").exists()
                found.add(sub if is_module else node.module)
        elif isinstance(node, ast.Import):
            found.update(a.name for a in node.names)
    return found


def _modules(package: str) -> dict[str, set[str]]:
    out = {}
    for path in sorted((ROOT / package).rglob("*.py")):
        name = ".".join(path.relative_to(ROOT).with_suffix("").parts)
        out[name] = _runtime_imports(path)
    return out


def _ours(imports: set[str], top: str) -> set[str]:
    return {i for i in imports if i == top or i.startswith(top + ".")}


def test_protocol_imports_nothing_of_ours() -> None:
    for mod, imports in _modules("protocol").items():
        for other in ("server", "agents", "coach"):
            assert not _ours(imports, other), f"{mod} imports {other}"


def test_clients_never_import_the_server() -> None:
    for package in ("agents", "coach"):
        for mod, imports in _modules(package).items():
            assert not _ours(imports, "server"), f"{mod} imports the server: use a socket"


def test_server_imports_only_protocol() -> None:
    for mod, imports in _modules("server").items():
        for other in ("agents", "coach"):
            assert not _ours(imports, other), f"{mod} imports {other}"


def _folder(mod: str) -> str:
    parts = mod.split(".")
    return parts[1] if len(parts) > 2 else ""


def test_server_folders_import_only_folders_below() -> None:
    for mod, imports in _modules("server").items():
        here = _folder(mod)
        assert here in RANK, f"{mod}: a server folder DESIGN.md does not know"
        for target in _ours(imports, "server"):
            there = _folder(target) if target.count(".") >= 1 else ""
            if there == here:
                continue
            assert RANK[there] < RANK[here], f"{mod} imports {target}, a folder above or beside it"


def test_no_import_cycles_in_server() -> None:
    graph = {m: {t for t in _ours(i, "server") if t != m} for m, i in _modules("server").items()}
    state: dict[str, int] = {}

    def visit(node: str, path: list[str]) -> None:
        state[node] = 1
        for nxt in graph.get(node, ()):
            if state.get(nxt) == 1:
                raise AssertionError("import cycle: " + " -> ".join([*path, node, nxt]))
            if nxt not in state:
                visit(nxt, [*path, node])
        state[node] = 2

    for mod in graph:
        if mod not in state:
            visit(mod, [])
