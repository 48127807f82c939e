"""The browser monitor on a live game: our server, two scripted teams of 11 in synch mode,
``rolesoccer monitor`` and a headless Chromium.

The page must show the team names and the score, its cycle must advance, and every player it
draws must be where the server says: the page's frame is compared with what a raw v5 monitor
of the test's own recorded for that cycle, its canvas position with the field transform, and
the pixel there with the team's colour.
"""

from __future__ import annotations

import os
import re
import time
from pathlib import Path

from tests.serverproc import running_server
from tests.webmonitor_harness import (
    ShowRecorder,
    browser_page,
    hex_rgb,
    start_team,
    stop_all,
    web_process,
)

MATCH_ARGS = ["server::synch_mode=true", "server::auto_mode=true", "server::connect_wait=20",
              "server::kick_off_wait=10", "server::game_over_wait=10", "server::half_time=300",
              "server::nr_extra_halfs=0", "server::penalty_shoot_outs=false",
              "server::game_logging=false", "server::text_logging=false"]

# What the page exposes of its last drawing, and the pixel under a point of each player's disc
# (the side away from its body line and number), read in the same task so they agree.
SNAPSHOT = """() => {
  const m = window.monitor, d = m.lastDrawn;
  if (!d) return null;
  const c = document.getElementById('field'), ctx = c.getContext('2d');
  const out = {t: d.t, radius: d.radius, dpr: d.dpr, w: c.clientWidth, h: c.clientHeight,
               ball: d.ball, players: []};
  for (const p of d.players) {
    const a = (p.body + 180) * Math.PI / 180, r = d.radius * 0.55;
    const sx = p.cx + r * Math.cos(a), sy = p.cy + r * Math.sin(a);
    const px = ctx.getImageData(Math.round(sx * d.dpr), Math.round(sy * d.dpr), 1, 1).data;
    out.players.push({...p, sx, sy, rgb: [px[0], px[1], px[2]]});
  }
  return out;
}"""


def _wait_text(page, selector: str, pred, timeout: float = 60.0) -> str:
    deadline = time.monotonic() + timeout
    text = ""
    while time.monotonic() < deadline:
        text = page.inner_text(selector)
        if pred(text):
            return text
        time.sleep(0.1)
    raise AssertionError(f"{selector}: {text!r}")


def _cycle(page) -> int:
    m = re.search(r"cycle (\d+)", page.inner_text("#cycle"))
    return int(m.group(1)) if m else -1


def test_live_page_shows_the_game_where_the_server_says(tmp_path: Path, chromium) -> None:
    with running_server(MATCH_ARGS, seed=5, reference=False) as srv:
        recorder = ShowRecorder(srv.port)
        teams = []
        try:
            with web_process(["monitor", "--port", str(srv.port), "--http", "127.0.0.1:0"]) as mon:
                url = mon.wait_url()
                teams = [start_team(srv.port, name, 11, tmp_path / f"{name}.json")
                         for name in ("Lions", "Tigers")]
                with browser_page(chromium) as page:
                    page.goto(url)
                    names = {_wait_text(page, "#team-l", lambda t: t in ("Lions", "Tigers")),
                             _wait_text(page, "#team-r", lambda t: t in ("Lions", "Tigers"))}
                    assert names == {"Lions", "Tigers"}
                    assert page.inner_text("#score-l").isdigit()
                    assert page.inner_text("#score-r").isdigit()
                    first = _cycle(page)
                    deadline = time.monotonic() + 60
                    while _cycle(page) <= max(first, 20) and time.monotonic() < deadline:
                        time.sleep(0.1)
                    assert _cycle(page) > max(first, 20), page.inner_text("#board")
                    assert "connected to" in page.inner_text("#status")
                    checked = _check_drawn_positions(page, recorder)
                    _select_a_player(page)
                    page.screenshot(path=str(tmp_path / "live.png"))
                    shots = os.environ.get("ROLESOCCER_SCREENSHOTS")
                    if shots:
                        page.screenshot(path=str(Path(shots) / "monitor-live.png"))
                    assert page.errors == []  # type: ignore[attr-defined]
            assert mon.proc.returncode == 0, mon.stderr
            assert "Traceback" not in mon.stderr
        finally:
            stop_all(teams)
            recorder.close()
    assert checked >= 8  # of 22, over a few frames: the others stood crowded


def _check_drawn_positions(page, recorder: ShowRecorder, want: int = 8) -> int:
    """Snapshots of 22-player frames of cycles the recorder has, until ``want`` distinct players
    were checked (position, canvas point and colour) or 30 s pass; returns how many were.

    A player standing near another or the ball cannot have its colour sampled; on a loaded
    machine the game is still near its kick-off formation (crowded), so one frame is not enough.
    """
    colors = page.evaluate("() => window.monitor.colors")
    deadline = time.monotonic() + 30
    checked: set[tuple[str, int]] = set()
    frames = 0
    while len(checked) < want and time.monotonic() < deadline:
        snap = page.evaluate(SNAPSHOT)
        if not (snap and len(snap["players"]) == 22 and snap["t"] in recorder.shows
                and snap["t"] > 0):
            time.sleep(0.1)
            continue
        frames += 1
        checked |= _check_frame(snap, recorder.shows[snap["t"]], colors)
        time.sleep(0.3)
    assert frames, "no 22-player frame recorded"
    return len(checked)


def _check_frame(snap: dict, truth: list, colors: dict) -> set[tuple[str, int]]:
    """Every drawn player where the server put it; the uncrowded ones in their team's colour
    (returned)."""
    w, h = snap["w"], snap["h"]
    scale = min(w / 115.0, h / 78.0)
    r = snap["radius"]
    drawn = snap["players"]
    checked = set()
    for p in drawn:
        key = ("lr"[p["side"]], p["unum"])
        # one of the recorded shows of that cycle (a stopped clock repeats a cycle) has it there
        assert any(abs(s[key][0] - p["x"]) <= 0.006 and abs(s[key][1] - p["y"]) <= 0.006
                   for s in truth if key in s), (key, p, [s.get(key) for s in truth])
        assert abs(p["cx"] - (w / 2 + p["x"] * scale)) < 0.01
        assert abs(p["cy"] - (h / 2 + p["y"] * scale)) < 0.01
        # the sampled pixel is the team's colour unless another disc or the ball is near it
        crowded = any(q is not p and (q["cx"] - p["sx"]) ** 2 + (q["cy"] - p["sy"]) ** 2
                      < (2.5 * r) ** 2 for q in drawn)
        crowded |= (snap["ball"]["cx"] - p["sx"]) ** 2 + (snap["ball"]["cy"] - p["sy"]) ** 2 < 144
        if crowded:
            continue
        want = hex_rgb(p["color"])
        assert want in {hex_rgb(colors[k]) for k in ("left", "leftGoalie", "right",
                                                     "rightGoalie")}
        assert all(abs(a - b) <= 2 for a, b in zip(p["rgb"], want, strict=True)), (key, p, want)
        checked.add(key)
    return checked


def _select_a_player(page) -> None:
    """Click a player (a goalie: it stands still while the ball is far): its details appear
    and its view cone is drawn (on demand)."""
    colors = page.evaluate("() => window.monitor.colors")
    box = page.locator("#field").bounding_box()
    for _ in range(20):
        d = page.evaluate("() => window.monitor.lastDrawn")
        keepers = [q for q in d["players"]
                   if q["color"] in (colors["leftGoalie"], colors["rightGoalie"])]
        p = keepers[len(keepers) // 2] if keepers else d["players"][0]
        page.mouse.click(box["x"] + p["cx"], box["y"] + p["cy"])
        if page.evaluate("() => window.monitor.selected") is not None:
            break
    sel = page.evaluate("() => window.monitor.selected")
    assert sel is not None and sel[0] in (0, 1)
    text = _wait_text(page, "#selected", lambda t: t.startswith("player"))
    assert re.search(r"player\s+(Lions|Tigers) \d+", text) and "stamina" in text
    page.check("#cones")
    page.uncheck("#cones")


def test_monitor_protocol_versions_reach_the_page(chromium) -> None:
    """``--protocol 4`` and ``5`` (what our server speaks; auto falls back to 5), one after
    the other on one server."""
    with running_server(["server::synch_mode=false", "server::game_logging=false",
                         "server::text_logging=false"], seed=2, reference=False) as srv:
        for protocol in ("4", "5"):
            with web_process(["monitor", "--port", str(srv.port), "--http", "127.0.0.1:0",
                              "--protocol", protocol]) as mon:
                url = mon.wait_url()
                mon.wait_stderr(rf"monitor protocol v{protocol}\)")
                with browser_page(chromium) as page:
                    page.goto(url)
                    _wait_text(page, "#playmode", lambda t: t == "before_kick_off")
                    _wait_text(page, "#status", lambda t, v=protocol: f"protocol v{v}" in t)
                    assert page.evaluate("() => window.monitor.stats.framesReceived") >= 1
                assert mon.stop() == 0


def test_the_monitor_follows_a_server_that_restarts() -> None:
    """A server that stops and comes back on the same port is watched again."""
    rt = ["server::synch_mode=false", "server::game_logging=false", "server::text_logging=false"]
    with (running_server(rt, seed=1, reference=False) as first,
          web_process(["monitor", "--port", str(first.port), "--http", "127.0.0.1:0"]) as mon):
        mon.wait_url()
        mon.wait_stderr("connected to")
        first.stop()
        mon.wait_stderr("fell silent", timeout=30)
        with running_server([*rt, f"server::port={first.port}"], seed=1, reference=False):
            deadline = time.monotonic() + 60
            while sum("connected to" in line for line in mon.err) < 2:
                assert time.monotonic() < deadline, mon.stderr
                time.sleep(0.1)
        assert mon.stop() == 0 and "Traceback" not in mon.stderr
