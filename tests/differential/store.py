"""Where references live and how a scenario is fingerprinted (a changed scenario needs a new
capture: conform says so rather than comparing against the wrong script)."""

from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import Any

REF_DIR = Path(__file__).resolve().parents[1] / "data" / "rcss19" / "differential"


def fingerprint(scenario: dict[str, Any]) -> str:
    return hashlib.sha256(json.dumps(scenario, sort_keys=True).encode()).hexdigest()[:16]


def path_of(name: str) -> Path:
    return REF_DIR / f"{name}.json"


def load(name: str) -> dict[str, Any]:
    return json.loads(path_of(name).read_text())


def save(name: str, data: dict[str, Any]) -> None:
    REF_DIR.mkdir(parents=True, exist_ok=True)
    tmp = path_of(name).with_suffix(".tmp")
    tmp.write_text(json.dumps(data, indent=1, sort_keys=True) + "\n")
    tmp.replace(path_of(name))
