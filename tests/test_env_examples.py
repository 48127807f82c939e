"""The README's and docs/rl.md's random agent runs as written (it starts its own server)."""

from __future__ import annotations

import re
from pathlib import Path

from tests.agents_harness import needs_server

ROOT = Path(__file__).resolve().parent.parent


def _block(text: str, after: str) -> str:
    tail = text[text.index(after):]
    return re.search(r"```python\n(.*?)```", tail, re.S).group(1)  # type: ignore[union-attr]


@needs_server
def test_random_agent_of_the_docs_runs_as_written(capsys) -> None:
    docs = _block((ROOT / "docs" / "rl.md").read_text(), "## A random agent")
    readme = _block((ROOT / "README.md").read_text(), "## The server as an RL environment")
    assert docs == readme and len(docs.strip().splitlines()) <= 10
    exec(compile(docs, "docs/rl.md", "exec"), {})  # noqa: S102 - our own documentation
    outcome = capsys.readouterr().out.split()[0]
    assert outcome in {"goal", "catch", "out", "time"}
