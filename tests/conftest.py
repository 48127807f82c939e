"""Fixtures shared by the test modules."""

from __future__ import annotations

import os

import pytest

# Every kernel built ahead of time checks its arguments against the types it was built for, in
# this process and in every server the tests start (server.physics.compiled): a call the build
# did not foresee fails a test instead of reading an array as the wrong type.
os.environ.setdefault("ROLESOCCER_KERNEL_CHECK", "1")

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
