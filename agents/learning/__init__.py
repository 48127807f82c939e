"""The learning core shared by the carry-track world and the soccer learners.

Public API: ``QLambda`` (Watkins Q(lambda) over role tables: ``update``, ``select``, ``best``,
``row``, ``tables``), its numba kernel ``watkins_step``, and the action selections
``boltzmann``, ``greedy``, ``is_greedy`` and ``uniform`` (the compiled ones of
:mod:`agents.learning.kernels`; their plain-Python sources are :mod:`agents.learning.selection`
and :mod:`agents.learning.q_lambda`). Loaded on first use, so that importing
``agents.learning.q_lambda`` or ``selection`` alone does not load numba.
"""

from __future__ import annotations

from typing import Any

__all__ = ["QLambda", "boltzmann", "greedy", "is_greedy", "uniform", "watkins_step"]

_KERNELS = ("boltzmann", "greedy", "is_greedy", "uniform", "watkins_step")


def __getattr__(name: str) -> Any:
    if name in _KERNELS:
        from agents.learning import kernels

        for kernel in _KERNELS:  # bound once: later lookups do not come here
            globals()[kernel] = getattr(kernels, kernel)
        return getattr(kernels, name)
    if name == "QLambda":
        from agents.learning.q_lambda import QLambda

        globals()["QLambda"] = QLambda
        return QLambda
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
