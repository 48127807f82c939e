"""The CLang lexer: rcssserver's flex rules (rcss/clang/coach_lang_tok.lpp) as Python.

flex takes the longest match at each point and, on a tie, the earliest rule; keywords come
before the variable rule, whose first letter cannot be c, d, p or s (those are ball moves):
so ``del`` is ``d`` then ``el``, ``pass`` is a keyword, ``passx`` is ``pass`` then ``x``.
``tokens`` gives ``(class, value)`` pairs: a keyword is its own class; ``INT`` (C's atoi),
``REAL``, ``STR`` (with its quotes), ``VAR``, ``SIDE``, ``BMOVE`` (1-4), ``DODONT``, ``TEAM``,
``ONOFF``, ``PM``, ``COMP``, ``ARITH``, and ``ERROR`` for a character no rule takes (which no
grammar rule accepts).
"""

from __future__ import annotations

import re

__all__ = ["SWAP", "tokens", "c_atoi", "g"]

_KEYWORDS = {
    "say", "hear", "meta", "freeform", "unsupported_clang", "info", "advice", "define",
    "definec", "defined", "definer", "definea", "ver", "null", "quad", "arc", "pt", "reg", "tri",
    "rec", "ball", "pos", "home", "bto", "mark", "markl", "oline", "htype", "clear", "true",
    "false", "ppos", "bpos", "bowner", "and", "or", "not", "playm", "time", "opp_goals",
    "our_goals", "goal_diff", "unum", "pass", "dribble", "shoot", "hold", "intercept", "tackle",
    "rule", "all", "delete", "definerule", "model", "direc",
}
# keyword -> (token class, value) for the lexer rules that carry a value
_VALUED = {
    "online_coach_left": ("SIDE", 1), "online_coach_right": ("SIDE", -1),
    "p": ("BMOVE", 1), "d": ("BMOVE", 2), "c": ("BMOVE", 3), "s": ("BMOVE", 4),
    "do": ("DODONT", "do"), "dont": ("DODONT", "dont"), "our": ("TEAM", "our"),
    "opp": ("TEAM", "opp"), "on": ("ONOFF", "on"), "off": ("ONOFF", "off"),
}
_PLAY_MODES = {"bko", "time_over", "play_on", "ko_our", "ko_opp", "ki_our", "ki_opp", "fk_our",
               "fk_opp", "ck_our", "ck_opp", "gk_our", "gk_opp", "gc_our", "gc_opp", "ag_our",
               "ag_opp"}
_ALL_WORDS = _KEYWORDS | set(_VALUED) | _PLAY_MODES
_WORD = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
_INT = re.compile(r"[+-]?[0-9]+")
_REAL = re.compile(r"[+-]?[0-9]*\.[0-9]+")
_EXP = re.compile(r"(?:[+-]?[0-9]*\.[0-9]+|[+-]?[0-9]+)[eE][+-]?[0-9]+")
_STRING = re.compile(r'"[0-9A-Za-z().+\-*/?<>_ ]+"')
_SPACE = re.compile(r"[ \t\n]+")
_OPS = ("<=", ">=", "==", "!=", "<", ">", "+", "-", "*", "/")
_VAR_FIRST = set("abefghijklmnoqrtuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ_")
# CompOp::swap: a comparison read the other way round, (3 <= time) as (time >= 3)
SWAP = {"<": ">", "<=": ">=", "==": "==", "!=": "!=", ">=": "<=", ">": "<"}


def c_atoi(text: str) -> int:
    """C's atoi on glibc: strtol saturates at the long range, then the cast keeps 32 bits."""
    neg = text.startswith("-")
    digits = text.lstrip("+-").lstrip("0")
    if len(digits) > 19:  # saturated anyway; Python's int() raises past 4,300 digits
        v = -(2**63) if neg else 2**63 - 1
    else:
        v = int(text) if digits else 0
        v = max(min(v, 2**63 - 1), -(2**63))
    return (v + 2**31) % 2**32 - 2**31


def g(x: float) -> str:
    """A double as ``std::ostream <<`` prints it (precision 6, ``%g``)."""
    return f"{x:g}"


def tokens(text: str) -> list[tuple[str, object]]:
    """The flex rules: the longest match wins, an earlier rule on a tie (keywords before VAR)."""
    out: list[tuple[str, object]] = []
    i, n = 0, len(text)
    while i < n:
        m = _SPACE.match(text, i)
        if m:
            i = m.end()
            continue
        ch = text[i]
        if ch in "(){}":
            out.append((ch, ch))
            i += 1
            continue
        word = _WORD.match(text, i)
        if word:
            w = word.group()
            if w in _ALL_WORDS or w[0] in _VAR_FIRST:
                tok, length = w, len(w)
            else:  # starts with c, d, p or s: the longest keyword it begins with
                length = max(k for k in range(1, len(w) + 1) if w[:k] in _ALL_WORDS)
                tok = w[:length]
            if tok in _VALUED:
                out.append(_VALUED[tok])
            elif tok in _PLAY_MODES:
                out.append(("PM", tok))
            elif tok in _KEYWORDS:
                out.append((tok, tok))
            else:
                out.append(("VAR", tok))
            i += length
            continue
        num = max((m for m in (_EXP.match(text, i), _REAL.match(text, i), _INT.match(text, i))
                   if m), key=lambda m: m.end(), default=None)
        op = next((o for o in _OPS if text.startswith(o, i)), None)
        if num and num.end() - i > (len(op) if op else 0):
            if num.re is _INT:
                out.append(("INT", c_atoi(num.group())))
            else:
                out.append(("REAL", float(num.group())))
            i = num.end()
            continue
        if op:
            out.append(("COMP" if op in SWAP else "ARITH", op))
            i += len(op)
            continue
        s = _STRING.match(text, i)
        if s:
            out.append(("STR", s.group()))
            i = s.end()
            continue
        out.append(("ERROR", ch))
        i += 1
    return out


