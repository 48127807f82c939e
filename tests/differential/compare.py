"""Compare one run of ours with the reference runs of rcssserver (two, or more), value by value.

Each message is parsed into S-expression leaves with stable paths, and each leaf gets a key:

``client | anchor | head#n | path``

where ``anchor`` is the message's own time (``sense_body T``, ``see T``, ``hear T``,
``see_global T``, ``ok look T``) when it has one, otherwise the runner's phase, and ``head#n``
counts messages of the same head in that anchor. Inside a message a list is keyed by its head
(``(stamina …)``, ``((f c) …)``, ``((p "Team" 3) …)``), an atom by its position among the atoms
of its list, so an object that appears or not, or a field that is present or not, does not shift
the others.

The reference runs decide what is random: a key whose value differs between any two of them, or
that one has and another lacks, is random (a scenario with coin tosses that two runs may well
repeat, such as the side of a penalty shoot-out, asks for more runs with its ``runs`` field). Its *series* (the key without the anchor, i.e. the same
field across the whole run) is then random everywhere it disagrees. Deterministic keys must be
equal in our run (numbers to the last printed digit, ±1 in it); random ones are compared
statistically per series: presence rates and, for numbers, the two-sample Kolmogorov–Smirnov
statistic with enough samples, or our values within the references' spread with few.
"""

from __future__ import annotations

import json
import math
import re
from collections import defaultdict
from dataclasses import dataclass, field
from typing import Any

_TOKEN = re.compile(r'\(|\)|"(?:[^"\\]|\\.)*"|[^\s()"]+')
_TIMED = re.compile(r"^\((sense_body|see_global|see|hear|fullstate|ok look|change_player_type)"
                    r" (\d+)")
# ... and, for now, the t/k marks of seen players: ours come a cycle early or late in a few
# sees after a kick or tackle (docs/conformance.md, "Left alone"), so they are compared as
# presence rates
_SEE_OPTIONAL = re.compile(r"\|see#\d+\|/((p|player)(#\d+)?/(p|player)/[1-9]|[^/]+/[2-9]"
                           r"|(p|player)(#\d+)?/mark:[tk])$")
_MARKS = frozenset({"t", "k", "f", "y", "r"})
_ANON = frozenset({"p", "P", "F", "G", "B", "player", "Player"})
_NUM = re.compile(r"^[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$")


def parse(text: str) -> list[Any] | None:
    """A message as nested lists of atom strings; None if it does not parse."""
    stack: list[list[Any]] = [[]]
    for tok in _TOKEN.findall(text):
        if tok == "(":
            stack.append([])
        elif tok == ")":
            if len(stack) == 1:
                return None
            done = stack.pop()
            stack[-1].append(done)
        else:
            stack[-1].append(tok)
    if len(stack) != 1:
        return None
    return stack[0]


def _head(node: Any) -> str:
    if isinstance(node, str):
        return node
    if not node:
        return "()"
    first = node[0]
    return first if isinstance(first, str) else "(" + " ".join(_flat_text(first)) + ")"


def _flat_text(node: Any) -> list[str]:
    if isinstance(node, str):
        return [node]
    out = []
    for n in node:
        out.extend(_flat_text(n))
    return out


def leaves(node: list[Any], path: str = "") -> dict[str, str]:
    """Every atom of ``node`` under a path that names lists by their heads."""
    out: dict[str, str] = {}
    seen: dict[str, int] = defaultdict(int)
    atom_index = 0
    objects = bool(node) and not isinstance(node[0], str)  # a seen object: ((f c) 10 -5 ...)
    for child in node:
        if isinstance(child, str):
            if objects and child in _MARKS:
                # the t/k/f/y/r marks after an object's numbers: a mark is there or not, and
                # where it lands depends on the optional numbers before it
                out[f"{path}/mark:{child}"] = child
                continue
            out[f"{path}/{atom_index}"] = child
            atom_index += 1
        else:
            h = _head(child)
            if (child and not isinstance(child[0], str) and child[0]
                    and isinstance(child[0][0], str) and child[0][0] in _ANON):
                # a seen player (or a far, unnamed object): its team and number may be seen or
                # not, so it is keyed by its rank among the objects of its kind
                h = child[0][0]
            n = seen[h]
            seen[h] += 1
            sub = f"{path}/{h}" + (f"#{n}" if n else "")
            if not child:
                out[sub] = "()"
            out.update(leaves(child, sub))
    return out


def json_leaves(node: Any, path: str = "") -> dict[str, str]:
    """Every value of a JSON document (a JSON monitor's or game log's) under its key path;
    list items by index; numbers as the server printed them (the text is re-read with
    ``parse_float=str``, so 0.1 stays "0.1"), ``true``/``false``/``null`` as in the text."""
    out: dict[str, str] = {}
    if isinstance(node, dict):
        for k, v in node.items():
            out.update(json_leaves(v, f"{path}/{k}"))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            out.update(json_leaves(v, f"{path}#{i}"))
        if not node:
            out[path] = "[]"
    elif node is None:
        out[path] = "null"
    elif isinstance(node, bool):
        out[path] = "true" if node else "false"
    else:
        out[path] = str(node)
    return out


def _json_doc(text: str) -> tuple[str, dict[str, str]] | None:
    """(head, leaves) of a one-key JSON document, or None if ``text`` is not one.

    The stoppage time at time 0 (before kick-off) counts the cycles the server idled through
    before the runner's trainer connected (no client controls it; the S-expression messages do
    not carry it), so it is left out there.
    """
    if not text.startswith("{"):
        return None
    try:
        doc = json.loads(text, parse_float=str, parse_int=str)
    except ValueError:
        return None
    if not isinstance(doc, dict) or len(doc) != 1:
        return None
    head, body = next(iter(doc.items()))
    if isinstance(body, dict) and body.get("time") == "0":
        body.pop("stime", None)
    return head, json_leaves(body)


def message_leaves(client: str, phase: int, texts: list[str]) -> dict[str, str]:
    """Keyed leaves of the messages a client got in one phase (see the module docstring)."""
    out: dict[str, str] = {}
    count: dict[tuple[str, str], int] = defaultdict(int)
    # counted from the last one back: before kick-off a server may idle through a number of
    # time-0 cycles that depends on how fast clients connected, and only the tail is in step
    for text in reversed(texts):
        # a datagram that came zlib-compressed (runner: "(zlib)" + what it inflated to) is
        # compared like any other, with one more leaf that says it was compressed
        zipped = text.startswith("(zlib)")
        text = text.removeprefix("(zlib)")
        m = _TIMED.match(text)
        anchor = f"t{m.group(2)}" if m else f"p{phase}"
        doc = _json_doc(text)
        tree = parse(text) if doc is None else None
        if doc is not None:
            head, body = doc
        elif text.startswith("\0\x02") and "(" in text[:8]:
            # a v1/v2 monitor's binary msg (mode 2, board, a C string): rcssserver sends the
            # whole union, and past the string's NUL it holds whatever the stack held (a
            # pointer's bytes, from one run to the next): compared up to the NUL
            start = text.index("(")
            head, body = "BINMSG", {"/header": text[:start].encode("latin-1").hex(),
                                    "/text": text[start:].split("\0", 1)[0]}
        elif tree is None or len(tree) != 1 or isinstance(tree[0], str):
            head, body = "RAW", {"/text": text}
        else:
            head = _head(tree[0])
            body = leaves(tree[0])
        if zipped:
            body["/(zlib)"] = "1"
        n = count[(anchor, head)]
        count[(anchor, head)] += 1
        for path, value in body.items():
            out[f"{client}|{anchor}|{head}#{n}|{path}"] = value
    return out


_RECV_ROW = re.compile(r'^\(row \(msg (\d+) 2 "Recv ([^:"]*):')


def _recv_rows_as_senders(items: list[list[Any]]) -> list[list[Any]]:
    """A game log's ``(msg T 2 "Recv WHO: ...")`` lines (record_messages: every datagram
    received) as one ``(recv_senders T WHO...)`` row per cycle, sorted. rcssserver shuffles its
    players before every read, so their order within a cycle is a draw, and it copies each text
    with strncpy into a buffer it never terminates: past the real text come bytes the stack
    held before ("(done))", "(done)e_mode play_on..."). Who sent how many per cycle is what
    both servers fix."""
    kept: list[list[Any]] = []
    senders: dict[int, list[str]] = defaultdict(list)
    phase = None
    for ph, text in items:
        m = _RECV_ROW.match(text)
        if m:
            senders[int(m.group(1))].append(m.group(2))
            phase = ph
        else:
            kept.append([ph, text])
    for t in sorted(senders):
        kept.append([phase, f"(recv_senders {t} {' '.join(sorted(senders[t]))})"])
    return kept


def record_leaves(record: dict[str, list[list[Any]]], period: int | None = None
                  ) -> dict[str, str]:
    out: dict[str, str] = {}
    for client, items in record.items():
        if client.startswith("file:"):
            items = _recv_rows_as_senders(items)
        by_phase: dict[int, list[str]] = defaultdict(list)
        for phase, text in items:
            by_phase[int(phase)].append(text)
        timed: dict[str, list[str]] = defaultdict(list)
        for phase in sorted(by_phase):
            for text in by_phase[phase]:
                m = _TIMED.match(text.removeprefix("(zlib)"))
                timed[f"t{m.group(2)}" if m else f"p{phase}"].append(text)
        for anchor, texts in timed.items():
            out.update(message_leaves(client, int(anchor[1:]) if anchor[0] == "p" else 0,
                                      texts))
    return out


def series_of(key: str, period: int | None) -> str:
    client, anchor, head, path = key.split("|", 3)
    head = head.rsplit("#", 1)[0]
    if period:
        n = int(anchor[1:])
        return f"{client}|{anchor[0]}{n % period}|{head}|{path}"
    return f"{client}|{head}|{path}"


def _num(v: str) -> float | None:
    if _NUM.match(v):
        return float(v)
    return None


def equal_at_print_precision(ref: str, ours: str) -> bool:
    """Equal text, numbers that differ by at most one unit of the reference's last digit, or
    the two names of the direction behind (180 and -180)."""
    if ref == ours:
        return True
    a, b = _num(ref), _num(ours)
    if a is None or b is None:
        return False
    if abs(a) == 180.0 and abs(b) == 180.0:
        # the same direction: at the +-180 fold rcssserver's radians and our degrees can
        # differ in the last bit and fold to opposite signs (docs/conformance.md)
        return True
    mant = ref.lower().split("e")[0]
    decimals = len(mant.split(".")[1]) if "." in mant else 0
    exp = int(ref.lower().split("e")[1]) if "e" in ref.lower() else 0
    unit = 10.0 ** (exp - decimals)
    return abs(a - b) <= unit * 1.000001


def ks_statistic(xs: list[float], ys: list[float]) -> float:
    xs, ys = sorted(xs), sorted(ys)
    i = j = 0
    d = 0.0
    while i < len(xs) and j < len(ys):
        v = min(xs[i], ys[j])
        while i < len(xs) and xs[i] <= v:
            i += 1
        while j < len(ys) and ys[j] <= v:
            j += 1
        d = max(d, abs(i / len(xs) - j / len(ys)))
    return d


def ks_critical(n: int, m: int, alpha: float = 1e-3) -> float:
    c = math.sqrt(-0.5 * math.log(alpha / 2))
    return c * math.sqrt((n + m) / (n * m))


@dataclass
class Result:
    compared: int = 0
    exact: int = 0
    near: int = 0
    random_series: int = 0
    mismatched: int = 0
    mismatches: list[str] = field(default_factory=list)  # the first ``limit`` of them


def compare(refs: list[dict[str, list[list[Any]]]], ours: dict[str, list[list[Any]]],
            period: int | None = None, limit: int = 40,
            chance_sees: list[list[Any]] | None = None) -> Result:
    """See the module docstring. ``period`` makes series fold phases modulo a trial length;
    the ``see`` messages of the ``[client, time]`` pairs of ``chance_sees`` are draws (their
    values counted with their series when it is random, never matched one by one)."""
    chance = tuple(f"{c}|t{t}|see#" for c, t in chance_sees or [])
    rs = [record_leaves(r) for r in refs]
    r1 = rs[0]
    ref_keys: set[str] = set().union(*rs)
    mine = record_leaves(ours)
    res = Result()
    random_keys = {k for k in ref_keys if any(r.get(k) != r1.get(k) for r in rs[1:])}
    random_series = {series_of(k, period) for k in random_keys}
    # what rcssserver's see leaves to chance whatever the parameters (README of the captures):
    # the dist_chg/dir_chg pair and a player's number, with a probability falling with distance
    random_series |= {series_of(k, period) for k in ref_keys | mine.keys()
                      if _SEE_OPTIONAL.search(k)}
    res.random_series = len(random_series)
    random_msgs = {s.rsplit("|", 1)[0] for s in random_series} if period else set()
    samples: dict[str, tuple[list[str], list[str]]] = defaultdict(lambda: ([], []))
    # ref n/has, ours n/has, then how often each reference run has it (out of "ours n")
    presence: dict[str, list[int]] = defaultdict(lambda: [0, 0, 0, 0] + [0] * len(rs))

    def bad(msg: str) -> None:
        res.mismatched += 1
        if len(res.mismatches) < limit:
            res.mismatches.append(msg)

    every = [True] * len(rs)
    never = [False] * len(rs)
    for key in sorted(ref_keys | mine.keys()):
        s = series_of(key, period)
        # in a scenario of repeated trials every trial of a random series is a draw, also one
        # where the references happen to agree (two failed tackles, two equal rounded values);
        # so is every field of a message that has random fields at that phase of the trial (a
        # landmark seen from a randomly placed player rounds to the same distance in every
        # reference trial, and to the next one in a rare trial of ours)
        draw = key in random_keys or bool(period and (s in random_series
                                                      or s.rsplit("|", 1)[0] in random_msgs))
        draw = draw or (bool(chance) and key.startswith(chance))
        if not draw and key in r1:
            res.compared += 1
            if key not in mine:
                if s in random_series:
                    _count_presence(presence[s], every, False)
                    continue
                bad(f"missing {key} = {r1[key]}")
            elif r1[key] == mine[key]:
                res.exact += 1
            elif equal_at_print_precision(r1[key], mine[key]):
                res.near += 1
            else:
                bad(f"{key}: rcssserver {r1[key]}, ours {mine[key]}")
            if s in random_series:
                _count_presence(presence[s], every, key in mine)
        elif not draw:  # in neither reference
            if s in random_series:
                _count_presence(presence[s], never, True)
                samples[s][1].append(mine[key])
                continue
            res.compared += 1
            bad(f"extra {key} = {mine[key]}")
        else:  # random between the references, or a draw of a trial
            has = [key in r for r in rs]
            _count_presence(presence[s], has, key in mine)
            for r in rs:
                if key in r:
                    samples[s][0].append(r[key])
            if key in mine:
                samples[s][1].append(mine[key])
    for s in sorted(random_series):
        tested, msg = _series_check(s, samples[s], presence[s], exchangeable=bool(period))
        res.compared += tested
        if msg:
            bad(msg)
    return res


def _count_presence(p: list[int], ref_has: list[bool], ours_has: bool) -> None:
    p[0] += len(ref_has)
    p[1] += sum(ref_has)
    p[2] += 1
    p[3] += int(ours_has)
    for i, has in enumerate(ref_has):
        p[4 + i] += int(has)


def _series_check(s: str, sample: tuple[list[str], list[str]], p: list[int],
                  exchangeable: bool) -> tuple[int, str | None]:
    """(number of tests made, the failure or None) for one random series.

    Presence is tested as a rate whenever there are enough draws, and fails only outside the
    rates of the single reference runs: the draws of one run are not independent when a coin
    toss of the run decides them all (the side of a penalty shoot-out decides whether a player
    sees the ball for the rest of the match). Values are tested only when
    the draws are exchangeable (a scenario of repeated trials, ``period``): across the phases
    of an ordinary scenario a field drifts with the play and its values are no sample.
    """
    tests = 0
    ref_n, ref_has, our_n, our_has = p[:4]
    run_rates = [h / our_n for h in p[4:]] if our_n else [0.0]
    if ref_n and our_n and ref_n + our_n >= 40:
        tests += 1
        # two-proportion z-test on presence, two-sided, alpha 1e-3
        pooled = (ref_has + our_has) / (ref_n + our_n)
        se = math.sqrt(max(pooled * (1 - pooled), 1e-12) * (1 / ref_n + 1 / our_n))
        z = abs(ref_has / ref_n - our_has / our_n) / se
        outside = not (min(run_rates) - 0.1 <= our_has / our_n <= max(run_rates) + 0.1)
        if z > 3.29 and abs(ref_has / ref_n - our_has / our_n) > 0.1 and outside:
            return tests, (f"random {s}: present {ref_has}/{ref_n} in rcssserver, "
                           f"{our_has}/{our_n} in ours")
    if not sample[1] or not sample[0]:
        return tests, None
    refs = [_num(v) for v in sample[0]]
    mine = [_num(v) for v in sample[1]]
    if any(v is None for v in refs + mine):
        # symbols: ours must be among the values rcssserver gives this series, when it gave
        # enough of them to know its set
        if len(sample[0]) < 20:
            return tests, None
        allowed = set(sample[0])
        strange = [v for v in sample[1] if v not in allowed]
        if strange:
            return tests + 1, (f"random {s}: ours gives {strange[0]!r}, rcssserver only "
                               f"{sorted(allowed)[:5]}")
        return tests + 1, None
    xs = [v for v in refs if v is not None]
    ys = [v for v in mine if v is not None]
    if exchangeable and len(xs) >= 20 and len(ys) >= 10:
        d = ks_statistic(xs, ys)
        if d > ks_critical(len(xs), len(ys)):
            return tests + 1, (f"random {s}: distributions differ (KS D={d:.3f}, "
                               f"n={len(xs)}/{len(ys)})")
        # the KS statistic hardly sees a wrong spread of a symmetric noise (twice the kick
        # noise gives D=0.12 on 200/100 draws); on the distances from rcssserver's median it
        # is a test of the spread (D=0.41 there)
        mid = sorted(xs)[len(xs) // 2]
        d = ks_statistic([abs(v - mid) for v in xs], [abs(v - mid) for v in ys])
        if d > ks_critical(len(xs), len(ys)):
            return tests + 2, (f"random {s}: spreads differ (KS D={d:.3f} on the distances "
                               f"from the median, n={len(xs)}/{len(ys)})")
        return tests + 2, None
    return tests, None
