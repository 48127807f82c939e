"""The show text's per-player record cache (server/logs/monitor.py) prints exactly what
printing every record afresh prints, in random states with -0.0s, arms, focus targets and
players going active and idle."""

from __future__ import annotations

import numpy as np

from server.logs import monitor
from tests.differential.runner import free_udp_ports


def test_cached_records_print_as_fresh_ones() -> None:
    from server.cli import build_stadium

    p, c, o = free_udp_ports(3)
    st = build_stadium([f"server::port={p}", f"server::coach_port={c}",
                        f"server::olcoach_port={o}", "server::game_logging=false",
                        "server::text_logging=false"], use_conf=False)  # no log in the cwd
    try:
        w = st.world
        rng = np.random.default_rng(11)
        for _ in range(200):
            k = rng.integers(0, 22, size=5)
            w.pos[k] = rng.normal(0, 20, size=(5, 2)) * (rng.random() < 0.5)
            w.vel[k] = rng.choice([0.0, -0.0, -0.00001, 0.00004, 1.23456789], size=(5, 2))
            w.body[k] = rng.choice([0.0, -0.0, -179.9999, 180.0], size=5)
            w.active[k] = rng.random(5) < 0.5
            w.arm_timer[k] = rng.integers(0, 30, size=5)
            w.focus_target[k] = rng.integers(-1, 22, size=5)
            w.dash_count[k] += rng.integers(0, 2)
            for version in (3, 4, 5):
                cached = monitor.show_body(st, version)
                monitor._RECORDS.clear()
                assert cached == monitor.show_body(st, version)
    finally:
        st.close()
