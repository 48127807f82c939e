"""Fuzzed datagrams: what a broken, hostile or merely buggy client may send.

A pool of payloads is drawn once from a seeded generator and sent round-robin (drawing a fresh
one per datagram would make the fuzzer, not the server, the bottleneck). Kinds: random bytes,
empty, 64 KB, 10,000-deep nesting, unbalanced parentheses, real commands of every client kind
with their numbers replaced by nan/inf/huge/negative values and their bytes mutated, datagrams
without the trailing NUL, zlib garbage (random bytes behind a zlib header, truncated streams,
valid streams of garbage).

Left out on purpose: ``(bye)``, ``(dispbye)`` and ``(compression N)`` for the plain clients
(they would end or change the fuzzing client itself, not test the server), and ``time_over``
(with auto_mode it ends the match by design). Team names are drawn from ``TEAMS``, never the
well-behaved player's team, so a fuzzed ``(reconnect ...)`` cannot take its place: that would be
the protocol working, not a fault.
"""

from __future__ import annotations

import zlib

import numpy as np

MAX_UDP = 65507  # the largest UDP payload over IPv4
TEAMS = ["Fz", "F" * 300, "x(y", "", "9" * 40]
NUMBERS = ["nan", "-nan", "inf", "-inf", "1e308", "-1e308", "1e999", "9" * 5000, "-" + "9" * 400,
           "0x1p9", "1e-320", "0", "-0", "3.5", "-180", "360", "1,2", "", "+", "--5", "NaN(1)"]
MODES = ["play_on", "before_kick_off", "kick_off_l", "free_kick_r", "goal_l", "penalty_kick_l",
         "half_time", "drop_ball", "bogus", "corner_kick_r", "back_pass_l"]

PLAYER = ["(dash {n})", "(dash {n} {n})", "(turn {n})", "(kick {n} {n})", "(move {n} {n})",
          "(turn_neck {n})", "(catch {n})", "(tackle {n})", "(tackle {n} on)", "(say {w})",
          "(say \"{w}\")", "(change_view {v} high)", "(change_view {v})", "(pointto {n} {n})",
          "(pointto off)", "(attentionto {t} {n})", "(attentionto off)", "(ear (on {t}))",
          "(sense_body)", "(score)", "(synch_see)", "(clang (ver {n} {n}))",
          "(change_focus {n} {n})", "(dash_legs {n} {n} {n} {n})", "(long_kick {n} {n})",
          "(gaussian_see)", "(done)", "(turn {n})(dash {n})(kick {n} {n})"]
TRAINER = ["(move (ball) {n} {n})", "(move (ball) {n} {n} {n} {n} {n})",
           "(move (player {t} {n}) {n} {n} {n} {n} {n})", "(change_mode {m})", "(check_ball)",
           "(look)", "(team_names)", "(eye {o})", "(ear {o})", "(say {w})", "(recover)",
           "(start)", "(change_player_type {t} {n} {n})", "(done)", "(init (version {n}))"]
OLCOACH = ["(eye {o})", "(look)", "(team_names)", "(check_ball)", "(change_player_type {n} {n})",
           "(change_player_types ({n} {n}) ({n} {n}))", "(say (freeform \"{w}\"))",
           "(say (info (6000 (true) (do our {{{n}}} (pos (rec (pt {n} {n}) (pt {n} {n})))))))",
           "(say (advice ({n} (true) (do our {{1}} (home (pt {n} {n}))))))",
           "(say (define (definer \"{w}\" (true))))", "(say (meta (ver {n})))",
           "(team_graphic ({n} {n} \"8 8 1 1\" \". c #{w}\"))", "(done)"]
MONITOR = ["(dispstart)", "(dispfoul {n} {n} {n})", "(dispplayer {n} {n} {n} {n})",
           "(dispdiscard {n} {n})", "(dispcard {n} {n} {n})", "(change_mode {m})",
           "(move (ball) {n} {n})", "(dispinit version {n})"]
INIT = ["(init {t} (version {n}))", "(init {t} (version {n}) (goalie))", "(reconnect {t} {n})",
        "(dispinit version {n})", "(dispinit)", "(init (version {n}))", "(init {t})",
        "(init {t} (version {n}) (goalie) (goalie) (version {n}))"]
VOCAB = {"player": PLAYER, "trainer": TRAINER, "olcoach": OLCOACH, "monitor": MONITOR,
         "init": INIT}


def _fill(tmpl: str, rng: np.random.Generator) -> str:
    out = tmpl
    for key, choices in (("{n}", NUMBERS), ("{t}", TEAMS), ("{m}", MODES),
                         ("{o}", ["on", "off", "", "maybe"]),
                         ("{v}", ["narrow", "normal", "wide", "huge", ""]),
                         ("{w}", ["hello", "", "x" * 600, "\"", "()", "\x01\xff"])):
        while key in out:
            out = out.replace(key, str(choices[int(rng.integers(len(choices)))]), 1)
    return out


def _mutate(data: bytes, rng: np.random.Generator) -> bytes:
    b = bytearray(data)
    for _ in range(int(rng.integers(1, 4))):
        if not b:
            break
        i = int(rng.integers(len(b)))
        op = int(rng.integers(4))
        if op == 0:
            b[i] = int(rng.integers(256))
        elif op == 1:
            del b[i]
        elif op == 2:
            b.insert(i, int(rng.choice(list(b"()\" \0-.e9"))))
        else:
            b[i:i] = b[i:i + int(rng.integers(1, 20))]
    return bytes(b)


def payload(kind: str, rng: np.random.Generator) -> bytes:
    """One fuzzed datagram for a client of ``kind`` (a key of ``VOCAB``)."""
    r = float(rng.random())
    if r < 0.10:
        return rng.bytes(int(rng.integers(1, 400)))
    if r < 0.11:
        return b""
    if r < 0.115:
        return rng.bytes(MAX_UDP) if rng.random() < 0.5 else b"(" * (MAX_UDP - 1) + b"\0"
    if r < 0.125:
        # 10,000 deep is past rcssserver's 8,192-byte buffer (dropped unread, as there);
        # 4,000 deep fits and reaches the parsers
        depth = 10_000 if rng.random() < 0.5 else 4_000
        return b"(" * depth + b"dash 1" + b")" * depth + b"\0"
    if r < 0.17:
        n = int(rng.integers(1, 200))
        return (b"(" * n + b"turn 30" + b")" * int(rng.integers(0, n))) + b"\0"
    if r < 0.22:
        raw = rng.bytes(int(rng.integers(0, 300)))
        if rng.random() < 0.5:
            return b"\x78\x9c" + raw
        good = zlib.compress(_fill(str(rng.choice(VOCAB[kind])), rng).encode() + b"\0")
        return good[: int(rng.integers(1, len(good) + 1))]
    vocab = VOCAB[kind]
    text = "".join(_fill(vocab[int(rng.integers(len(vocab)))], rng)
                   for _ in range(int(rng.integers(1, 4))))
    data = text.encode("latin-1", "replace")
    if rng.random() < 0.4:
        data = _mutate(data, rng)
    if rng.random() < 0.8:
        data += b"\0"
    return data


def pool(kind: str, n: int, seed: int) -> list[bytes]:
    rng = np.random.default_rng([seed, sum(kind.encode())])
    return [payload(kind, rng) for _ in range(n)]


def zlib_pool(n: int, seed: int) -> list[bytes]:
    """For a client with ``(compression N)`` on: deflated fuzz, and garbage that is not."""
    rng = np.random.default_rng([seed, 7])
    out = []
    for _ in range(n):
        p = payload("player", rng)
        z = zlib.compress(p)
        out.append(z if rng.random() < 0.6 and len(z) <= MAX_UDP else p)
    return out
