"""``rolesoccer replay``: game logs of rcssserver 19 (RCG v6 gzip, JSON) and of our server
(RCG v5 and v6) read whole, and played in a headless Chromium (seek to the end shows the final
score, next goal, step, --start); damaged logs show what could be read and say where reading
stopped.

The rcssserver logs in tests/data/webmonitor/ were written by a locally built rcssserver 19.0.0
during a 400-cycle match of two scripted teams (README there)."""

from __future__ import annotations

import gzip
import json
import os
import re
import subprocess
import sys
import time
from pathlib import Path

import pytest

from coach.monitor.frames import GameState
from coach.monitor.logfile import LogError, read_log
from tests.rcglog import read_rcg
from tests.serverproc import ROOT, running_server
from tests.webmonitor_harness import DATA, browser_page, start_team, web_process

RCSS_V6 = DATA / "rcss19_v6_goal.rcg.gz"
RCSS_JSON = DATA / "rcss19_json.rcg.gz"


def test_rcssserver_logs_are_read_whole() -> None:
    v6 = read_log(RCSS_V6)
    assert v6.format == "RCG v6" and v6.stopped is None
    assert (v6.times[0], v6.times[-1]) == (1, 400)
    assert v6.score == (1, 0) and len(v6.goals) == 1
    goal = json.loads(v6.frame(v6.goals[0]))
    assert goal["tm"][0][:2] == ["Beta", 1] and goal["tm"][1][:2] == ["Alpha", 0]
    assert json.loads(v6.frame(v6.goals[0] - 1))["tm"][0][1] == 0
    assert len(json.loads(v6.frame(200))["p"]) == 22
    js = read_log(RCSS_JSON)
    assert js.format == "JSON" and js.stopped is None
    assert (js.times[0], js.times[-1]) == (1, 400)
    last = json.loads(js.frame(10**9))
    assert last["i"] == len(js.frames) - 1
    assert [t[:2] for t in last["tm"]] == [["Alpha", 0], ["Beta", 0]]
    assert any("(referee time_up)" in m[2] for m in last["m"])


def test_json_and_text_monitor_protocols_give_the_same_frames() -> None:
    """rcssserver 19's v4, v5 and JSON monitors, captured in the same match, same cycles."""
    caps = json.loads((DATA / "rcss19_monitor_captures.json").read_text())
    frames: dict[str, dict[int, dict]] = {}
    for version, datagrams in caps.items():
        g = GameState()
        frames[version] = {}
        for d in datagrams:
            kind, value = g.feed(d)
            if kind == "frame":
                frames[version][value["t"]] = value
        assert g.server_param["stamina_max"] == 8000
        assert g.player_types[0]["player_size"] == 0.3
    assert sorted(frames["-1"]) == sorted(frames["5"]) == sorted(frames["4"]) != []
    for t, js in frames["-1"].items():
        for v in ("5", "4"):
            text = frames[v][t]
            assert (text["pm"], text["tm"], text["b"]) == (js["pm"], js["tm"], js["b"])
            assert len(text["p"]) == len(js["p"]) == 22
            for a, b in zip(text["p"], js["p"], strict=True):
                assert a[:16] == b[:16]  # side .. capacity; v4 has no focus point


def _our_match(tmp_path: Path, version: int, compression: int) -> Path:
    logs = tmp_path / "logs"
    args = ["server::synch_mode=true", "server::auto_mode=true", "server::connect_wait=20",
            "server::kick_off_wait=10", "server::game_over_wait=5", "server::half_time=10",
            "server::nr_extra_halfs=0", "server::penalty_shoot_outs=false",
            f"server::game_log_dir={logs}", f"server::game_log_version={version}",
            f"server::game_log_compression={compression}", "server::text_logging=false",
            "server::keepaway_logging=false"]
    with running_server(args, seed=3, reference=False) as srv:
        teams = [start_team(srv.port, n, 2, tmp_path / f"{n}.json") for n in ("Reds", "Blues")]
        try:
            srv.proc.wait(timeout=120)
        finally:
            for t in teams:
                t.wait(30)
    found = list(logs.glob("*.rcg*"))
    assert len(found) == 1, found
    return found[0]


@pytest.mark.parametrize("version,compression", [(5, 0), (6, 1)])
def test_our_server_logs_are_read_whole(tmp_path: Path, version: int, compression: int) -> None:
    path = _our_match(tmp_path, version, compression)
    log = read_log(path)
    assert log.format == f"RCG v{version}" and log.stopped is None
    plain = tmp_path / "plain.rcg"
    plain.write_bytes(gzip.decompress(path.read_bytes()) if compression else path.read_bytes())
    ref = read_rcg(plain)
    assert log.times == [s.time for s in ref.shows]
    left, right, sl, sr = ref.teams[-1][1:]
    last = json.loads(log.frame(len(log.frames) - 1))
    assert [t[:2] for t in last["tm"]] == [[left, sl], [right, sr]]
    some = ref.shows[len(ref.shows) // 2]
    mid = json.loads(log.frame(len(ref.shows) // 2))
    assert {(("l", "r")[p[0]], p[1]): (p[4], p[5]) for p in mid["p"]} == {
        k: (round(v["pos"][0], 2), round(v["pos"][1], 2))
        for k, v in some.players.items() if v["state"]}
    modes = [m for m in last["m"] if m[1] == 0]  # no record_messages: modes stand in
    assert modes and modes[-1][2] == "play mode time_over"


def _seek_end(page) -> None:
    page.eval_on_selector("#seek", "el => { el.value = el.max; el.dispatchEvent("
                                   "new Event('input')); }")


def _wait(page, js: str, timeout: float = 30.0):
    deadline = time.monotonic() + timeout
    while True:
        value = page.evaluate(js)
        if value:
            return value
        assert time.monotonic() < deadline, js
        time.sleep(0.05)


def test_replay_page_seek_end_next_goal_and_step(tmp_path: Path, chromium) -> None:
    log = read_log(RCSS_V6)
    with web_process(["replay", str(RCSS_V6), "--http", "127.0.0.1:0"]) as rep:
        url = rep.wait_url()
        assert re.search(r"RCG v6, 449 frames, cycles 1-400, 1 goal\(s\), final score 1-0",
                         "".join(rep.out))
        with browser_page(chromium) as page:
            page.goto(url)
            _wait(page, "() => window.monitor.frame && window.monitor.frame.i === 0")
            assert page.inner_text("#score-l") == "0"
            _seek_end(page)
            _wait(page, f"() => window.monitor.index === {len(log.frames) - 1}")
            assert (page.inner_text("#team-l"), page.inner_text("#team-r")) == ("Beta", "Alpha")
            assert (page.inner_text("#score-l"), page.inner_text("#score-r")) == ("1", "0")
            assert page.inner_text("#playmode") == "time_over"
            assert "cycle 400 of 400" in page.inner_text("#seek-label")
            page.keyboard.press("Home")
            _wait(page, "() => window.monitor.index === 0")
            page.click("#next-goal")
            goal = log.goals[0]
            _wait(page, f"() => window.monitor.index >= {goal - 50}")
            assert page.evaluate("() => window.monitor.playing")
            page.select_option("#speed", "4")
            _wait(page, f"() => window.monitor.index >= {goal}", timeout=60)
            assert page.inner_text("#score-l") == "1"
            page.click("#play")  # pause
            assert not page.evaluate("() => window.monitor.playing")
            # a frame asked for just before the pause may still be on its way: count from it
            _wait(page, "() => !window.monitor.inFlight && window.monitor.wanted === null")
            at = page.evaluate("() => window.monitor.index")
            page.click("#step")
            _wait(page, f"() => window.monitor.index === {at + 1}")
            page.click("#back")
            page.click("#back")
            _wait(page, f"() => window.monitor.index === {at - 1}")
            shots = os.environ.get("ROLESOCCER_SCREENSHOTS")
            if shots:
                page.check("#cones")
                page.screenshot(path=str(Path(shots) / "monitor-replay-rcssserver.png"))
            assert page.errors == []  # type: ignore[attr-defined]


def test_replay_json_log_and_start_cycle(tmp_path: Path, chromium) -> None:
    with web_process(["replay", str(RCSS_JSON), "--http", "127.0.0.1:0", "--start", "250"]) as rep:
        url = rep.wait_url()
        with browser_page(chromium) as page:
            page.goto(url)
            _wait(page, "() => window.monitor.frame !== null")
            assert page.inner_text("#cycle") == "cycle 250"
            _seek_end(page)
            _wait(page, "() => window.monitor.frame.t === 400 && window.monitor.index "
                        "=== window.monitor.log.n - 1")
            assert (page.inner_text("#team-l"), page.inner_text("#score-l"),
                    page.inner_text("#team-r"), page.inner_text("#score-r")) == (
                "Alpha", "0", "Beta", "0")
            assert "(referee time_up)" in page.inner_text("#messages")
            assert page.is_hidden("#notice")


def _cut_text_log(tmp_path: Path) -> tuple[Path, int]:
    text = gzip.decompress(RCSS_V6.read_bytes()).decode("latin-1")
    lines = text.split("\n")
    shows = [i for i, line in enumerate(lines) if line.startswith("(show ")]
    cut_at = shows[300]
    path = tmp_path / "cut.rcg"
    path.write_text("\n".join(lines[:cut_at]) + "\n" + lines[cut_at][:700], encoding="latin-1")
    return path, 300


def test_truncated_logs_show_what_was_read(tmp_path: Path) -> None:
    cut, n = _cut_text_log(tmp_path)
    log = read_log(cut)
    assert len(log.frames) == n
    assert log.stopped and "the last line (the file ends inside it)" in log.stopped
    gz = tmp_path / "cut.rcg.gz"
    data = RCSS_V6.read_bytes()
    gz.write_bytes(data[: len(data) * 2 // 3])
    glog = read_log(gz)
    assert 100 < len(glog.frames) < 449
    assert glog.stopped and "the gzip stream ends early" in glog.stopped
    bad = tmp_path / "bad.rcg"
    lines = gzip.decompress(data).decode("latin-1").split("\n")
    lines[2000] = "(show 999 garbage"
    bad.write_text("\n".join(lines), encoding="latin-1")
    blog = read_log(bad)
    assert blog.stopped and blog.stopped.startswith("stopped at line 2,001: bad show")
    jcut = tmp_path / "cut.json"
    jtext = gzip.decompress(RCSS_JSON.read_bytes())
    jcut.write_bytes(jtext[: len(jtext) // 2])
    jlog = read_log(jcut)
    assert 50 < len(jlog.frames) < len(read_log(RCSS_JSON).frames)
    assert jlog.stopped and "ends inside a record" in jlog.stopped


def test_truncated_log_in_the_page_says_where_it_stopped(tmp_path: Path, chromium) -> None:
    cut, n = _cut_text_log(tmp_path)
    with web_process(["replay", str(cut), "--http", "127.0.0.1:0"]) as rep:
        url = rep.wait_url()
        assert "stopped at the last line" in rep.wait_stderr("warning")
        with browser_page(chromium) as page:
            page.goto(url)
            _wait(page, "() => window.monitor.frame !== null")
            notice = page.inner_text("#notice")
            assert "This log is damaged: stopped at the last line" in notice
            assert f"Showing the {n} frames" in notice
            _seek_end(page)
            _wait(page, f"() => window.monitor.index === {n - 1}")


@pytest.mark.parametrize("content,message", [
    (b"", "not a game log"),
    (b"hello world\n", "not a game log"),
    (b"ULG3\0\0\0", "RCG version '3' is not supported"),
    (b"ULG5\n(server_param (a 1))\n", "no show could be read"),
    (b"\x1f\x8b\x08\x00garbage", "nothing could be read: the gzip stream"),
    (b"[\n{\"version\":\"19.0.0\"},\n", "no show could be read"),
])
def test_replay_refuses_files_with_nothing_to_show(tmp_path: Path, content: bytes,
                                                    message: str) -> None:
    path = tmp_path / "x.rcg"
    path.write_bytes(content)
    with pytest.raises(LogError, match=re.escape(message)):
        read_log(path)
    r = subprocess.run([sys.executable, "-m", "coach.cli", "replay", str(path), "--http",
                        "127.0.0.1:0"], cwd=ROOT, capture_output=True, text=True, timeout=60)
    assert r.returncode == 2
    assert r.stderr.count("\n") == 1 and message in r.stderr and "Traceback" not in r.stderr


def test_replay_of_a_missing_file_and_bad_http() -> None:
    r = subprocess.run([sys.executable, "-m", "coach.cli", "replay", "no/such.rcg"], cwd=ROOT,
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and "No such file" in r.stderr and r.stderr.count("\n") == 1
    r = subprocess.run([sys.executable, "-m", "coach.cli", "replay", str(RCSS_V6), "--http",
                        "127.0.0.1:99999"], cwd=ROOT, capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and "bad --http" in r.stderr and r.stderr.count("\n") == 1
