"""Where references live and how a scenario is fingerprinted (a changed scenario needs a new
capture: conform says so rather than comparing against the wrong script)."""

from __future__ import annotations

import gzip
import hashlib
import json
from pathlib import Path
from typing import Any

REF_DIR = Path(__file__).resolve().parents[1] / "data" / "rcss19" / "differential"


def fingerprint(scenario: dict[str, Any]) -> str:
    return hashlib.sha256(json.dumps(scenario, sort_keys=True).encode()).hexdigest()[:16]


BIG = 1 << 20  # references larger than this are stored gzipped (a repository keeps no 2 MB files)


def path_of(name: str) -> Path:
    """The reference's file: ``NAME.json``, or ``NAME.json.gz`` for a large one."""
    plain = REF_DIR / f"{name}.json"
    packed = REF_DIR / f"{name}.json.gz"
    return packed if packed.exists() and not plain.exists() else plain


def load(name: str) -> dict[str, Any]:
    path = path_of(name)
    raw = path.read_bytes()
    return json.loads(gzip.decompress(raw) if path.suffix == ".gz" else raw)


def save(name: str, data: dict[str, Any]) -> None:
    REF_DIR.mkdir(parents=True, exist_ok=True)
    text = (json.dumps(data, indent=1, sort_keys=True) + "\n").encode()
    final = REF_DIR / (f"{name}.json.gz" if len(text) > BIG else f"{name}.json")
    tmp = final.with_name(final.name + ".tmp")
    tmp.write_bytes(gzip.compress(text, mtime=0) if final.suffix == ".gz" else text)
    for old in (REF_DIR / f"{name}.json", REF_DIR / f"{name}.json.gz"):
        if old != final:
            old.unlink(missing_ok=True)
    tmp.replace(final)
