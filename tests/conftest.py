"""Fixtures shared by the test modules."""

from __future__ import annotations

import pytest

from tests.refharness import Match
from tests.webmonitor_harness import chromium  # noqa: F401 - the browser tests' Chromium


@pytest.fixture
def match():
    """A factory of in-process matches (tests/refharness.py); every one made is closed after."""
    made: list[Match] = []

    def make(*args, **kw) -> Match:
        m = Match(*args, **kw)
        made.append(m)
        return m

    yield make
    for m in made:
        m.close()
