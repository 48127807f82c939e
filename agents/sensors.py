"""Turn the server's sensor messages into small typed records.

Why a separate layer: the world model should reason about "the ball is 5 m away at 11 degrees",
not about nested lists, and every protocol version (15, 18, 19) writes the same facts with small
differences (extra fields in ``sense_body``, the ``(l r)`` lines, the ``goalie`` tag). The
parsing itself is ``protocol.sexp.parse_many``; this module only reads the trees it returns and
tolerates what it does not know (unknown heads, missing or extra fields), because a client must
survive whatever a real server sends.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from protocol.sexp import Quoted, SexpError, atom, parse, parse_many

__all__ = [
    "SeenObject",
    "See",
    "SenseBody",
    "Hear",
    "SeeGlobal",
    "GlobalObject",
    "parse_datagram",
    "param_dict",
]


@dataclass(slots=True)
class SeenObject:
    """One object of a ``see``: its name tuple and relative polar reading (dist may be None)."""

    name: tuple
    dist: float | None
    direction: float
    dist_chg: float | None = None
    dir_chg: float | None = None
    body: float | None = None
    head: float | None = None

    @property
    def kind(self) -> str:
        """``f``lag, ``g``oal, ``b``all, ``p``layer, ``l``ine (upper-case near names folded)."""
        return str(self.name[0]).lower()

    @property
    def team(self) -> str | None:
        return str(self.name[1]) if self.kind == "p" and len(self.name) > 1 else None

    @property
    def unum(self) -> int | None:
        if self.kind == "p" and len(self.name) > 2 and isinstance(self.name[2], int):
            return self.name[2]
        return None

    @property
    def goalie(self) -> bool:
        return self.kind == "p" and "goalie" in self.name


@dataclass(slots=True)
class See:
    time: int
    objects: list[SeenObject]


class _Lazy:
    """A SenseBody field built from the kept message text when first read or written."""

    def __init__(self, slot: str) -> None:
        self.slot = slot

    def __get__(self, obj: SenseBody | None, owner: type | None = None) -> object:
        if obj is None:
            return self
        if obj._text is not None:
            obj._fill()
        return getattr(obj, self.slot)

    def __set__(self, obj: SenseBody, value: object) -> None:
        if obj._text is not None:
            obj._fill()
        setattr(obj, self.slot, value)


class SenseBody:
    """The fields of ``sense_body`` by name; ``raw`` keeps every sub-expression for the rest.

    ``counts`` and ``raw`` are built when first asked for: the fast reader keeps the message
    text for them and reads it again then, by the path that would have built them at once.
    Why: no agent here reads them, and copying twenty argument lists into them every cycle
    was a third of the reader's time. Equality and ``repr`` are a dataclass's over the eleven
    fields, in this order.
    """

    __slots__ = ("time", "view_quality", "view_width", "stamina", "effort", "speed",
                 "speed_dir", "head_angle", "_counts", "collision", "_raw", "_text")
    FIELDS = ("time", "view_quality", "view_width", "stamina", "effort", "speed", "speed_dir",
              "head_angle", "counts", "collision", "raw")

    def __init__(self, time: int, view_quality: str = "high", view_width: str = "normal",
                 stamina: float = 0.0, effort: float = 1.0, speed: float = 0.0,
                 speed_dir: float = 0.0, head_angle: float = 0.0,
                 counts: dict[str, int] | None = None, collision: list[str] | None = None,
                 raw: dict[str, list] | None = None) -> None:
        self.time = time
        self.view_quality = view_quality
        self.view_width = view_width
        self.stamina = stamina
        self.effort = effort
        self.speed = speed
        self.speed_dir = speed_dir
        self.head_angle = head_angle
        self._counts = {} if counts is None else counts
        self.collision = [] if collision is None else collision
        self._raw = {} if raw is None else raw
        self._text: str | None = None

    def _fill(self) -> None:
        text, self._text = self._text, None
        rec = _regex_sense_body(text)  # type: ignore[arg-type]
        self._counts, self._raw = rec[1].counts, rec[1].raw  # type: ignore[index,union-attr]

    counts = _Lazy("_counts")
    raw = _Lazy("_raw")

    def __eq__(self, other: object) -> bool:
        if other.__class__ is not self.__class__:
            return NotImplemented
        return all(getattr(self, f) == getattr(other, f) for f in self.FIELDS)

    __hash__ = None  # type: ignore[assignment]  # mutable, as the dataclass was

    def __repr__(self) -> str:
        return "SenseBody(" + ", ".join(f"{f}={getattr(self, f)!r}" for f in self.FIELDS) + ")"


@dataclass(slots=True)
class Hear:
    """A heard message. ``sender`` is ``referee``, ``self``, a coach name, or a direction."""

    time: int
    sender: str | float
    message: str


@dataclass(slots=True)
class GlobalObject:
    """An object of the trainer's ``see_global``: absolute position, velocity, body and neck."""

    name: tuple
    x: float
    y: float
    vx: float = 0.0
    vy: float = 0.0
    body: float = 0.0
    neck: float = 0.0


@dataclass(slots=True)
class SeeGlobal:
    time: int
    ball: GlobalObject | None
    players: list[GlobalObject]


def _num(v: object) -> float | None:
    return float(v) if isinstance(v, int | float) and not isinstance(v, bool) else None


def _seen(item: list) -> SeenObject | None:
    if not item or not isinstance(item[0], list) or not item[0]:
        return None
    name = tuple(str(t) if isinstance(t, Quoted) else t for t in item[0])
    vals = [_num(v) for v in item[1:]]
    if not vals or any(v is None for v in vals):
        return None
    if len(vals) == 1:  # direction only (objects too far for a distance)
        return SeenObject(name, None, vals[0])
    obj = SeenObject(name, vals[0], vals[1])
    if len(vals) >= 4:
        obj.dist_chg, obj.dir_chg = vals[2], vals[3]
    if len(vals) >= 6:
        obj.body, obj.head = vals[4], vals[5]
    return obj


def _see(expr: list) -> See:
    objs = [o for o in (_seen(i) for i in expr[2:] if isinstance(i, list)) if o is not None]
    return See(int(expr[1]), objs)


def _sense_body(expr: list) -> SenseBody:
    subs = [(sub[0], sub[1:]) for sub in expr[2:]
            if isinstance(sub, list) and sub and isinstance(sub[0], str)]
    return _sense_body_fields(int(expr[1]), subs)


def _sense_body_fields(time: int, subs: list[tuple[str, list]]) -> SenseBody:
    """A ``SenseBody`` from its ``(head args...)`` sub-expressions, in message order."""
    sb = SenseBody(time)
    for head, args in subs:
        sb.raw[head] = args
        action, value = _field_action(head, args)
        if action is not None:
            _apply(sb, head, action, value)
    return sb


_COUNT, _STAMINA, _SPEED, _HEAD, _VIEW, _COLLISION = range(6)


def _field_action(head: str, args: list) -> tuple[int | None, object]:
    """What one sub-expression sets in a SenseBody: (action, value), or (None, None) when it
    sets nothing (an unknown field, or arguments that are not numbers where numbers go)."""
    try:
        if head == "view_mode" and len(args) >= 2:
            return _VIEW, (str(args[0]), str(args[1]))
        if head == "stamina" and len(args) >= 2:
            return _STAMINA, (float(args[0]), float(args[1]))
        if head == "speed" and len(args) >= 2:
            return _SPEED, (float(args[0]), float(args[1]))
        if head == "head_angle" and args:
            return _HEAD, float(args[0])
        if head == "collision":
            return _COLLISION, tuple(str(a[0]) if isinstance(a, list) and a else str(a)
                                     for a in args)
        if len(args) == 1 and isinstance(args[0], int):
            return _COUNT, args[0]
    except (TypeError, ValueError):
        pass
    return None, None


def _apply(sb: SenseBody, head: str, action: int, value: object) -> None:
    if action == _COUNT:
        sb.counts[head] = value  # type: ignore[assignment]
    elif action == _STAMINA:
        sb.stamina, sb.effort = value  # type: ignore[misc]
    elif action == _SPEED:
        sb.speed, sb.speed_dir = value  # type: ignore[misc]
    elif action == _HEAD:
        sb.head_angle = value  # type: ignore[assignment]
    elif action == _VIEW:
        sb.view_quality, sb.view_width = value  # type: ignore[misc]
    else:
        sb.collision = list(value)  # type: ignore[call-overload]


def _hear(expr: list) -> Hear:
    # player form: (hear T sender msg...); coach form: (hear sender T msg...)
    a, b = expr[1], expr[2]
    if isinstance(a, int):
        t, sender = a, b
    else:
        t, sender = int(b), a
    msg = " ".join(str(x) if not isinstance(x, list) else "" for x in expr[3:]).strip()
    sender = float(sender) if isinstance(sender, int | float) else str(sender)
    return Hear(int(t), sender, msg)


def _see_global(expr: list) -> SeeGlobal:
    ball = None
    players: list[GlobalObject] = []
    for item in expr[2:]:
        if not isinstance(item, list) or not item or not isinstance(item[0], list):
            continue
        name = tuple(str(t) if isinstance(t, Quoted) else t for t in item[0])
        vals = [float(v) for v in item[1:] if _num(v) is not None]
        if len(vals) < 2:
            continue
        obj = GlobalObject(name, *vals[:6])
        if name[0] == "b":
            ball = obj
        elif name[0] == "p":
            players.append(obj)
    return SeeGlobal(int(expr[1]), ball, players)


def param_dict(expr: list) -> dict[str, object]:
    """``(server_param (name value)...)`` -> {name: value} (positional v7 lists are skipped)."""
    out: dict[str, object] = {}
    for sub in expr[1:]:
        if isinstance(sub, list) and len(sub) == 2 and isinstance(sub[0], str):
            out[sub[0]] = sub[1]
    return out


_READERS = {"see": _see, "sense_body": _sense_body, "hear": _hear, "see_global": _see_global}


def parse_datagram(text: str) -> list[tuple[str, object]]:
    """Parse one datagram into ``(head, record)`` pairs.

    ``see``/``sense_body``/``hear``/``see_global`` become records; every other expression is
    returned as its raw list (``think``, ``error``, ``ok``, ``server_param``...). Malformed text
    yields ``[("malformed", text)]`` instead of raising: a bad datagram must not kill a client.
    """
    stripped = text.rstrip("\x00")
    if stripped == "(think)":  # every synch cycle's last datagram
        return [("think", ["think"])]
    fast = _FAST.get(stripped[:5])
    if fast is not None:
        rec = fast(stripped)
        if rec is not None:
            return [rec]
    try:
        exprs = parse_many(stripped)
    except SexpError:
        return [("malformed", text)]
    out: list[tuple[str, object]] = []
    for expr in exprs:
        if not expr or not isinstance(expr[0], str):
            out.append(("malformed", expr))
            continue
        head = expr[0]
        reader = _READERS.get(head)
        if reader is None:
            out.append((head, expr))
            continue
        try:
            out.append((head, reader(expr)))
        except (IndexError, TypeError, ValueError):
            out.append(("malformed", expr))
    return out


# ---------------------------------------------------------------- fast readers
# A synch-mode client reads a see, a sense_body or a see_global every cycle, and building the
# generic tree of a 45-object see cost more than everything the player then does with it. But
# the objects and fields of these messages repeat from cycle to cycle (a flag at the same
# reading, ``(kick 0)``, the arm block). So a message in the shape rcssserver writes (the head,
# the time, then groups nested at most two deep, each after one space) is cut into its groups
# by a regular expression, and each group is read once by the generic parser and the generic
# reader above, then remembered by its text. A group's tree does not depend on what is around
# it (the tokeniser only cuts at parens, quotes and whitespace), so every record equals the one
# the generic path builds; every record and list handed out is a fresh object. Any other shape
# (other spacing, stray atoms, several messages in one datagram) falls back to the generic path.
# Repetitions are possessive (``*+``): a message that does not fit fails in linear time.

_GROUP = r'\((?:[^()"]++|"[^"]*+"|\((?:[^()"]++|"[^"]*+")*+\))*+\)'
_GROUP_RE = re.compile(_GROUP)
_GROUPS = r'(\d++)((?: ' + _GROUP + r')*+)\)'
_SENSE_BODY_RE = re.compile(r'\(sense_body ' + _GROUPS)
_CACHE_MAX = 16384
_SUBS: dict[str, tuple | None] = {}


def _remember(cache: dict, key: str, value: object) -> None:
    if len(cache) >= _CACHE_MAX:  # bounded: hostile or endless variety cannot grow it
        cache.clear()
    cache[key] = value


_NOT_ATOM = r' \t\n\r\x0b\x0c()"'
_ATOM = r'[^' + _NOT_ATOM + r']++'
_NAME = r'(?:[^()"]++|"[^"]*+")*+'
_VALUES = r'(?: ' + _ATOM + r')*+'
#: a see object ``((name...) value...)``: name tokens may be quoted (team names), values atoms
_OBJ_RE = re.compile(r'\(\((' + _NAME + r')\)(' + _VALUES + r')\)')
#: the time, then objects of that shape, each after one space (a see's, a see_global's)
_OBJECTS = r'(\d++)((?: \(\(' + _NAME + r'\)' + _VALUES + r'\))*+)\)'
_SEE_RE = re.compile(r'\(see ' + _OBJECTS)
_SEE_GLOBAL_OBJ_RE = re.compile(r'\(see_global ' + _OBJECTS)
_NAME_TOKEN_RE = re.compile(r'"[^"]*"|' + _ATOM)
_NAMES: dict[str, tuple] = {}
#: value token -> ``_num(atom(token))``: its float, or ``_NOT_NUM`` (not a number)
_NUMS: dict[str, object] = {}
_NOT_NUM = object()
#: one value token that ``atom`` makes a number (rcssserver's INT, REAL or EXP), for which
#: ``float(token)`` is ``_num(atom(token))``. The one exception is kept out: an INT that is a
#: negative zero (``-0``) is the int 0, so ``0.0``, where ``float`` would give ``-0.0``.
_NUM_TOKEN = (r'(?:-(?!0++(?: |\Z))|\+)?'
              r'(?:[0-9]*+\.[0-9]++(?:[eE][+-]?[0-9]++)?|[0-9]++(?:[eE][+-]?[0-9]++)?)')
_ALL_NUMS_RE = re.compile(r'(?: ' + _NUM_TOKEN + r')++')


def _values(vals_text: str) -> list[float | None]:
    """The values of one see_global object (``" 12.2 -4 0.244"``): each ``_num(atom(token))``.

    The ball's and the moving players' values change every cycle, with four or more decimals,
    so neither they nor their tokens are worth remembering (a see's flags are: ``_fast_see``
    keeps its tokens): when every token is a number of the server's forms (the case every
    cycle), one C-level ``float`` over the split text reads them all."""
    if _ALL_NUMS_RE.fullmatch(vals_text):
        return [*map(float, vals_text.split())]
    if not vals_text:
        return []
    # cut at the spaces only: other whitespace (a no-break space) belongs to its atom
    return [_num(atom(t)) for t in vals_text[1:].split(" ")]


def _fast_see(text: str) -> tuple[str, object] | None:
    """A see object misses the group cache most of the time (a moving player reads new
    distances every cycle), so objects are cut further: the name (a flag, mostly) and each
    value token are remembered by their text, and the values are then what ``_seen`` does.
    The message is cut into its objects by :func:`_see_objects`."""
    cut = _see_objects(text, "(see ", _SEE_RE)
    if cut is None:
        return None
    names, get = _NAMES, _NUMS.get
    objs: list[SeenObject] = []
    append = objs.append
    for name_text, vals_text in cut[1]:
        name = names.get(name_text)
        if name is None:
            name = _new_name(name_text)
        if not name or not vals_text:
            continue
        vals = [*map(get, vals_text[1:].split(" "))]
        if None in vals:
            vals = [_token_value(t) for t in vals_text[1:].split(" ")]
        if _NOT_NUM in vals:
            continue
        n = len(vals)
        if n == 1:
            append(SeenObject(name, None, vals[0]))  # type: ignore[arg-type]
        elif n < 4:
            append(SeenObject(name, vals[0], vals[1]))  # type: ignore[arg-type]
        elif n < 6:
            append(SeenObject(name, vals[0], vals[1], vals[2], vals[3]))  # type: ignore[arg-type]
        else:
            append(SeenObject(name, *vals[:6]))  # type: ignore[arg-type]
    return "see", See(int(atom(cut[0])), objs)


_CONTROL_WS = ("\t", "\n", "\r", "\x0b", "\x0c")


def _see_objects(text: str, head: str, pattern: re.Pattern) -> tuple[str, list] | None:
    """A see's or see_global's time and (name text, values text) pairs: cut by
    :func:`_split_objects` where that is certain, else by ``pattern`` and ``_OBJ_RE``; None
    when the message is not of that shape (the generic path reads it)."""
    cut = _split_objects(text, head)
    if cut is None:
        m = pattern.fullmatch(text)
        if m is None:
            return None
        cut = m.group(1), _OBJ_RE.findall(m.group(2))
    return cut


def _split_objects(text: str, head: str) -> tuple[str, list[tuple[str, str]]] | None:
    """A see's (``head`` ``"(see "``) or see_global's time and objects as (name text,
    values text) pairs, cut at ``") (("`` by ``str.split``; None where the regular expressions
    must decide (no object, a quoted paren, other whitespace than single spaces among the
    values, a cut that does not give objects).

    Why: the two patterns, with their nested possessive repetitions, took a third of a see's
    reading. A piece is taken only as ``name) values``: no paren in the name (quotes are
    allowed, with no paren inside them), and values that are atoms each after one space.
    Joined back, such objects are exactly the message ``_SEE_RE`` matches, and exactly the
    pairs ``_OBJ_RE`` finds in it.
    """
    start = len(head)
    i = text.find(" ((", start)
    t = text[start:i]
    if (i < 0 or not text.startswith(head) or not text.endswith("))")
            or not (t.isdigit() and t.isascii())):
        return None
    for c in _CONTROL_WS:
        if c in text:
            return None
    if '"' in text:
        quoted = text.split('"')
        if len(quoted) % 2 == 0:  # an odd number of quotes
            return None
        for q in quoted[1::2]:
            if "(" in q or ")" in q:
                return None
    out: list[tuple[str, str]] = []
    for p in text[i + 3:-2].split(") (("):
        j = p.find(")")
        name_text, vals_text = p[:j], p[j + 1:]
        if (j < 0 or "(" in name_text or "(" in vals_text or ")" in vals_text
                or '"' in vals_text or "  " in vals_text or vals_text.endswith(" ")
                or (vals_text and vals_text[0] != " ")):
            return None
        out.append((name_text, vals_text))
    return t, out


def _new_name(name_text: str) -> tuple:
    """A see object's name tuple from its text (``f p r t``, ``p "Team" 2 goalie``),
    remembered for the next time the same name is seen."""
    name = tuple(str(v) if isinstance(v, Quoted) else v
                 for v in map(atom, _NAME_TOKEN_RE.findall(name_text)))
    _remember(_NAMES, name_text, name)
    return name


def _token_value(t: str) -> object:
    """``_num(atom(t))``, remembered in ``_NUMS`` (``_NOT_NUM`` for a token that is no number,
    so that a miss of the cache is the one None)."""
    v = _NUMS.get(t)
    if v is None:
        num = _num(atom(t))
        v = _NOT_NUM if num is None else num
        _remember(_NUMS, t, v)
    return v


def _fast_see_global(text: str) -> tuple[str, object] | None:
    """The ball and the moving players read new values every cycle, so a message of the see's
    shape (every object a name and atoms) is read like a see (:func:`_values`, the non-numbers
    left out as ``_see_global`` does)."""
    cut = _see_objects(text, "(see_global ", _SEE_GLOBAL_OBJ_RE)
    if cut is None:
        return None
    names = _NAMES
    ball = None
    players: list[GlobalObject] = []
    # one match for every object's values at once: the concatenation is all numbers of the
    # server's forms exactly when each object's values are (each starts with its space)
    numbers = _ALL_NUMS_RE.fullmatch("".join([v for _, v in cut[1]])) is not None
    for name_text, vals_text in cut[1]:
        name = names.get(name_text)
        if name is None:
            name = _new_name(name_text)
        if not name:
            return None  # the generic path's IndexError: an empty name is malformed
        vals = [*map(float, vals_text.split(" ")[1:])] if numbers else _values(vals_text)
        if None in vals:
            vals = [v for v in vals if v is not None]
        if len(vals) < 2:
            continue
        kind = name[0]
        if kind == "b":
            ball = GlobalObject(name, *vals[:6])  # type: ignore[arg-type]
        elif kind == "p":
            players.append(GlobalObject(name, *vals[:6]))  # type: ignore[arg-type]
    return "see_global", SeeGlobal(int(atom(cut[0])), ball, players)


def _fast_sense_body(text: str) -> tuple[str, object] | None:
    """The message cut at its ``") ("`` by ``str.split`` and each group looked up by its text
    with what it sets already worked out (:func:`_field_action`): one pass that sets the
    fields; ``counts`` and ``raw`` wait until asked for (see :class:`SenseBody`). Anything the
    cut cannot take as groups for certain goes to :func:`_regex_sense_body`.

    Why the cut is safe: a piece is taken as a group only when it is one for certain (a text
    already in the group cache, where only groups get; a piece with no paren; a nested group
    that ``_GROUP_RE`` matches alone), and with no quote in the message, such groups joined by
    single spaces after the time are exactly the message ``_SENSE_BODY_RE`` matches, and
    exactly the groups ``_GROUP_RE`` finds in it: so the record is the one that path builds.
    Matching and cutting with the two patterns was half of the reader's time.
    """
    i = text.find(" (", 12)
    t = text[12:i]
    if (i < 0 or not text.startswith("(sense_body ") or not text.endswith("))") or '"' in text
            or not (t.isdigit() and t.isascii())):
        return _regex_sense_body(text)
    cache = _SUBS
    get = cache.get
    sb = SenseBody(int(atom(t)))
    nest: list[str] | None = None  # the pieces of a nested group, until the one that closes it
    for p in text[i + 2:-2].split(") ("):
        if nest is not None:
            nest.append(p)
            if not p.endswith(")"):
                continue
            g = "(" + ") (".join(nest) + ")"
            nest = None
            entry = get(g, cache)
            if entry is cache:
                if _GROUP_RE.fullmatch(g) is None:
                    return _regex_sense_body(text)
                entry = _new_group(g)
        else:
            g = "(" + p + ")"
            entry = get(g, cache)
            if entry is cache:
                if "(" in p or ")" in p:
                    if not p.endswith(")"):
                        nest = [p]
                        continue
                    if _GROUP_RE.fullmatch(g) is None:
                        return _regex_sense_body(text)
                entry = _new_group(g)
        if entry is None:
            continue
        action = entry[3]  # type: ignore[index]
        if action is None or action == _COUNT:
            continue
        if action == _STAMINA:
            sb.stamina, sb.effort = entry[4]  # type: ignore[index,misc]
        elif action == _SPEED:
            sb.speed, sb.speed_dir = entry[4]  # type: ignore[index,misc]
        else:
            _apply(sb, entry[0], action, entry[4])  # type: ignore[index]
    if nest is not None:
        return _regex_sense_body(text)
    sb._text = text
    return "sense_body", sb


def _regex_sense_body(text: str) -> tuple[str, object] | None:
    """The message matched by ``_SENSE_BODY_RE``, its groups found by ``_GROUP_RE``, each
    looked up by its text (:func:`_field_action`), every field set at once; None when it is
    not of that shape (the generic path reads it)."""
    m = _SENSE_BODY_RE.fullmatch(text)
    if m is None:
        return None
    cache = _SUBS
    sb = SenseBody(int(atom(m.group(1))))
    raw, counts = sb._raw, sb._counts
    for g in _GROUP_RE.findall(m.group(2)):
        entry = cache.get(g, cache)
        if entry is cache:
            entry = _new_group(g)
        if entry is None:
            continue
        head, args, nested, action, value = entry  # type: ignore[misc]
        # fresh lists (SenseBody.raw keeps them): the inner ones hold atoms only (depth 2)
        raw[head] = [a[:] if isinstance(a, list) else a for a in args] if nested else list(args)
        if action == _COUNT:
            counts[head] = value
        elif action == _STAMINA:
            sb.stamina, sb.effort = value  # type: ignore[misc]
        elif action == _SPEED:
            sb.speed, sb.speed_dir = value  # type: ignore[misc]
        elif action is not None:
            _apply(sb, head, action, value)
    return "sense_body", sb


def _new_group(g: str) -> tuple | None:
    """A sense_body group's cache entry (:func:`_sense_group`), made and remembered."""
    entry = _sense_group(g)
    _remember(_SUBS, g, entry)
    return entry


#: a group of atoms only, one space apart: ``(stamina 7475 1 129925)``
_FLAT_RE = re.compile(r'\(([^\s()"]++)((?: [^\s()"]++)*+)\)')


def _sense_group(g: str) -> tuple | None:
    """A sense_body group's cache entry: (head, args, nested, action, value), or None.

    The stamina and speed groups read new values every cycle, so they miss the cache; a flat
    group is cut at its spaces (its tree is its atoms), any other read by the generic parser."""
    m = _FLAT_RE.fullmatch(g)
    if m is not None:
        head = atom(m.group(1))
        args: list = [*map(atom, m.group(2).split(" ")[1:])]
        nested = False
    else:
        sub = parse(g)
        if not sub:
            return None
        head, args = sub[0], sub[1:]
        nested = any(isinstance(a, list) for a in args)
    if not isinstance(head, str):
        return None
    return (head, tuple(args), nested, *_field_action(head, args))


_FAST = {"(see ": _fast_see, "(see_": _fast_see_global, "(sens": _fast_sense_body}
