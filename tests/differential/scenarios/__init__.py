"""Every scenario of the differential suite: each module here lists its own in ``SCENARIOS``."""

from __future__ import annotations

import importlib
import pkgutil

ALL: list[dict] = []
for _info in sorted(pkgutil.iter_modules(__path__), key=lambda m: m.name):
    if _info.name != "base":
        ALL += importlib.import_module(f"{__name__}.{_info.name}").SCENARIOS
BY_NAME = {s["name"]: s for s in ALL}
assert len(BY_NAME) == len(ALL), "scenario names are unique"
