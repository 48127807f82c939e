"""S-expression codec for rcssserver client commands and server messages.

Why hand-written and not ``sexpdata.loads``: the server parses every datagram of every client
each cycle, so the parser is on the hot path. This one tokenises with a single ``re.findall``,
memoises token values (bounded), and builds lists with an explicit stack (no recursion, so
nesting depth is checked, never a ``RecursionError``). Measured 2026-12-13 on the project's
2-core VM, CPython 3.11 (``tests/test_protocol_sexp.py::test_speed_vs_sexpdata`` re-measures
and asserts we are at least 2x faster):

==========================================  ===========  ==========================
message                                     this parser  ``sexpdata.loads``
==========================================  ===========  ==========================
``(dash 50)(done)`` (``parse_many``)        ~1.6-2.4 us  ~14 us
``(dash 80.5 45)``                          ~1.3 us      ~13 us
v15 ``see``, 24 objects, 515 bytes          ~35-38 us    ~265 us
==========================================  ===========  ==========================

Grammar (a superset of what rcssserver's flex lexer in ``player_command_tok.lpp`` accepts):

* whitespace: ASCII space, tab, newline, CR, VT, FF (what ``sexpdata`` treats as whitespace);
* ``(`` and ``)`` delimit lists; depth above :data:`MAX_DEPTH` is an error;
* ``"..."`` is a quoted string, returned as :class:`Quoted` (a ``str`` subclass) without its
  quotes. rcssserver never escapes inside quotes, so neither do we: a string ends at the next
  ``"``;
* every other run of characters is an atom. It becomes an ``int`` if it matches rcssserver's
  ``INT`` rule (``[+-]?[0-9]+``), a ``float`` if it matches ``REAL`` or ``EXP``
  (``[+-]?[0-9]*\\.[0-9]+`` optionally followed by ``[eE][+-]?[0-9]+``, or an ``INT`` with an
  exponent), and otherwise stays a symbol (plain ``str``). So ``nan``, ``inf``, ``1.``,
  ``1_0`` and ``0x10`` are symbols, as they are words (or errors) for rcssserver, never numbers.

On the subset without backslashes, ``[ ] ' ;`` and the words ``t``/``nil`` this parser returns
the same tree as ``sexpdata.loads`` (property-tested with hypothesis).
"""

from __future__ import annotations

import re

from protocol.numfmt import fmt

__all__ = ["MAX_DEPTH", "Quoted", "SexpError", "atom", "parse", "parse_many", "dumps"]

#: Deepest list nesting accepted. rcssserver messages nest at most ~5 deep (clang a bit more);
#: the limit bounds the work a hostile datagram can cause.
MAX_DEPTH = 64


class SexpError(ValueError):
    """Malformed S-expression text (the only exception the parser raises)."""


class Quoted(str):
    """A string that was written between double quotes (e.g. a team name in ``see``)."""

    __slots__ = ()

    def __repr__(self) -> str:
        return f"Quoted({str.__repr__(self)})"


_WS = " \t\n\r\x0b\x0c"
# Every non-whitespace character is covered by one alternative, so findall loses nothing but
# whitespace; a lone '"' (unterminated string) is caught as its own token.
_TOKEN_RE = re.compile(r'\(|\)|"[^"]*"|"|[^' + re.escape(_WS) + r'()"]+')
_INT_RE = re.compile(r"[+-]?[0-9]+")
_FLOAT_RE = re.compile(r"[+-]?(?:[0-9]*\.[0-9]+(?:[eE][+-]?[0-9]+)?|[0-9]+[eE][+-]?[0-9]+)")
_NUM_START = frozenset("0123456789+-.")
_int_match = _INT_RE.fullmatch
_float_match = _FLOAT_RE.fullmatch


def _atom(tok: str) -> str | int | float:
    """Classify one non-paren token (uncached)."""
    c = tok[0]
    if c == '"':
        if len(tok) == 1:
            raise SexpError("unterminated quoted string")
        return Quoted(tok[1:-1])
    if c in _NUM_START:
        if _int_match(tok):
            try:
                return int(tok)
            except ValueError:  # more digits than int() accepts from a string
                return float(tok)
        if _float_match(tok):
            return float(tok)
    return tok


# Tokens repeat a lot (flag names, small numbers, team names), and their values are immutable,
# so a bounded memo of token -> value halves the parse time. Cleared when full, so hostile
# input cannot grow it without bound.
_CACHE: dict[str, str | int | float] = {}
_CACHE_MAX = 8192
_MAX_CACHED_LEN = 40


def atom(tok: str) -> str | int | float:
    """The value ``_build`` gives the non-paren token ``tok`` (memoised in the same cache).

    For readers that split a message of a known shape themselves (``agents.sensors``): the
    same token always becomes the same value as in :func:`parse_many`'s tree.
    """
    v = _CACHE.get(tok)
    if v is None:
        v = _atom(tok)
        if len(tok) <= _MAX_CACHED_LEN:
            if len(_CACHE) >= _CACHE_MAX:
                _CACHE.clear()
            _CACHE[tok] = v
    return v


def _build(text: str) -> list:
    """Parse ``text`` into the list of its top-level items (atoms or lists)."""
    if not isinstance(text, str):
        raise SexpError(f"expected str, got {type(text).__name__}")
    root: list = []
    cur = root
    stack: list[list] = []
    push = stack.append
    pop = stack.pop
    cache = _CACHE
    get = cache.get
    for tok in _TOKEN_RE.findall(text):
        if tok == "(":
            new: list = []
            cur.append(new)
            push(cur)
            if len(stack) > MAX_DEPTH:
                raise SexpError(f"nesting deeper than {MAX_DEPTH}")
            cur = new
        elif tok == ")":
            if not stack:
                raise SexpError("unbalanced ')'")
            cur = pop()
        else:
            v = get(tok)
            if v is None:
                v = _atom(tok)
                if len(tok) <= _MAX_CACHED_LEN:
                    if len(cache) >= _CACHE_MAX:
                        cache.clear()
                    cache[tok] = v
            cur.append(v)
    if stack:
        raise SexpError("unbalanced '(': missing ')'")
    return root


def parse(text: str) -> list:
    """Parse exactly one parenthesised expression, e.g. ``"(dash 50)"`` -> ``['dash', 50]``.

    Surrounding whitespace is allowed; anything else around the expression is a
    :class:`SexpError`.
    """
    items = _build(text)
    if len(items) != 1:
        raise SexpError(f"expected one expression, found {len(items)}")
    item = items[0]
    if not isinstance(item, list):
        raise SexpError("expected a parenthesised expression")
    return item


def parse_many(text: str) -> list[list]:
    """Parse a datagram carrying zero or more expressions, e.g. ``"(dash 50)(done)"``.

    Every top-level item must be a list; a bare top-level atom is a :class:`SexpError`.
    """
    items = _build(text)
    for item in items:
        if not isinstance(item, list):
            raise SexpError("expected parenthesised expressions only")
    return items


def dumps(expr: object) -> str:
    """Write a parsed tree back as text (numbers in C++ ostream form, see ``protocol.numfmt``).

    ``dumps(parse(s))`` reproduces ``s`` up to whitespace and number spelling; used by tests
    and by the server when it echoes a client's expression.
    """
    if isinstance(expr, list):
        return "(" + " ".join(dumps(e) for e in expr) + ")"
    if isinstance(expr, Quoted):
        return '"' + expr + '"'
    if isinstance(expr, str):
        return expr
    return fmt(expr)  # type: ignore[arg-type]
