"""The coach language (CLang, versions 7-8) as rcssserver 19 reads and prints it.

rcssserver parses an online coach's ``(say MSG)`` with a flex lexer and a bison grammar
(rcss/clang/coach_lang_tok.lpp, coach_lang_parser.ypp) into message objects, and players hear
the objects printed back, not the coach's text: so whoever forwards a message must print it as
those objects print themselves. This module is that grammar as a recursive-descent parser whose
rules return the printed form directly, with rcssserver's quirks kept because players see them:

* unum sets print reversed (the builder pops them off a stack), ball-move sets as ``{pdcs}``;
* a directive's actions and a rule message's activations print with no space between them;
* ``quad`` prints three of its four points; ``(3 <= time)`` prints as ``(time >= 3)``;
* a named condition keeps its quotes and gets a second pair (``""c1""``), as does the string
  of ``(unum "S" ...)`` and ``(pt our "S")`` (one pair), where other names lose theirs;
* numbers print as a C++ ostream prints a double (``%g``), integers through C's ``atoi``;
* names are at most 8 characters (the builder's STR_SIZE, quotes counted where kept).

:func:`parse` gives a :class:`Message` (type, printed text and the version range the builder's
``setVer`` calls give it) or ``None`` where rcssserver answers ``(error could_not_parse_say)``;
it never raises. :func:`supported` is ``Msg::isSupported`` for a player's ``(clang (ver A B))``.
"""

from __future__ import annotations

from dataclasses import dataclass

from protocol.clang_lex import SWAP, g, tokens

__all__ = ["Message", "parse", "supported"]

_UNSET = 0xFFFFFFFF  # (unsigned int)-1, the builder's and a message's first min version
STR_SIZE = 8

_BMOVE_CHARS = " pdcs"


class _Fail(Exception):
    """A syntax error, a YYERROR of a too long name, or a builder exception: all three make
    rcssserver answer could_not_parse_say."""


@dataclass(frozen=True)
class Message:
    """One parsed message: ``kind`` (meta, freeform, info, advice, define, rule, del,
    unsupported), ``text`` as players hear it, and rcssserver's version range."""

    kind: str
    text: str
    min_ver: int
    max_ver: int


class _Ver:
    """The builder's and the message's (min, max) and their ``setVer`` (one algorithm)."""

    def __init__(self) -> None:
        self.lo, self.hi = _UNSET, 0

    def set(self, lo: int, hi: int) -> None:
        if lo == hi:
            if lo < self.hi:
                self.lo = lo
            elif lo > self.lo:
                self.hi = lo
            elif self.hi < self.lo:
                self.lo = self.hi = lo
            return
        self.lo = min(self.lo, lo)
        self.hi = max(self.hi, hi)
        if lo > hi and self.hi < self.lo and lo > self.hi and hi < self.lo:
            self.lo, self.hi = lo, hi


# bison's C++ parser cannot grow its stack (YYSTYPE is no trivial type): past YYINITDEPTH = 200
# states, initial one included, it fails with "memory exhausted". Measured on rcssserver 19: 94
# nested (not ...) in an info message parse, 95 do not (tests/differential: clang_deep).
STACK_LIMIT = 199


def _nt(rule):  # noqa: ANN001, ANN202 - a method decorator
    """A nonterminal: whatever it shifted, once reduced it is one symbol on the stack."""

    def reduced(self, *args):  # noqa: ANN001, ANN002, ANN202
        base = self.sp
        out = rule(self, *args)
        self.sp = base + 1
        return out

    reduced.__name__ = rule.__name__
    reduced.__doc__ = rule.__doc__
    return reduced


class _Parser:
    def __init__(self, toks: list[tuple[str, object]], freeform_size: int) -> None:
        self.toks = toks
        self.i = 0
        self.freeform_size = freeform_size
        self.builder = _Ver()
        self.msg: _Ver | None = None
        self.sp = 0  # symbols on bison's stack, beside its initial state

    # ---------------------------------------------------------------- tokens
    def peek(self, k: int = 0) -> str:
        j = self.i + k
        return self.toks[j][0] if j < len(self.toks) else "EOF"

    def take(self, kind: str) -> object:
        if self.peek() != kind:
            raise _Fail(kind)
        self.skip()
        return self.toks[self.i - 1][1]

    def skip(self) -> None:
        """Shift the next token: one more symbol on the LALR stack of rcssserver's parser."""
        self.i += 1
        self.sp += 1
        if self.sp >= STACK_LIMIT:
            raise _Fail("memory exhausted")

    def ver(self, lo: int, hi: int | None = None) -> None:
        hi = lo if hi is None else hi
        self.builder.set(lo, hi)
        if self.msg is not None:
            self.msg.set(lo, hi)

    def name(self, stripped: bool = True) -> str:
        """A STR token, without its quotes where the grammar strips them; at most STR_SIZE."""
        s = str(self.take("STR"))
        s = s[1:-1] if stripped else s
        if len(s) > STR_SIZE:
            raise _Fail("name")
        return s

    def var(self) -> str:
        v = str(self.take("VAR"))
        if len(v) > STR_SIZE:
            raise _Fail("var")
        return v

    @_nt
    def num(self) -> str:
        if self.peek() == "INT":
            return g(float(self.take("INT")))  # type: ignore[arg-type]
        return g(self.take("REAL"))  # type: ignore[arg-type]

    def items(self, rule: object, more: object) -> list[str]:
        """One or more of ``rule`` while ``more()`` holds: a left-recursive list, one symbol on
        the stack plus the item being read."""
        base = self.sp
        out = [rule()]  # type: ignore[operator]
        while more():  # type: ignore[operator]
            out.append(rule())  # type: ignore[operator]
            self.sp = base + 1
        return out

    def many(self, first: str, rule: object) -> list[str]:
        """One or more of ``rule`` while the next token is ``first``."""
        return self.items(rule, lambda: self.peek() == first)

    def until_rp(self, rule: object, close: str = ")") -> list[str]:
        return self.items(rule, lambda: self.peek() != close)

    # ---------------------------------------------------------------- messages
    def command(self) -> Message:
        self.take("(")
        self.take("say")
        msg = self.message()
        self.take(")")
        return msg

    def built(self, kind: str, text: str, *ver: int) -> Message:
        """MsgBuilder::setMsg (the message takes the builder's range), then the rule's setVer."""
        self.msg = _Ver()
        self.msg.set(self.builder.lo, self.builder.hi)
        self.ver(*ver)
        return Message(kind, text, self.msg.lo, self.msg.hi)

    @_nt
    def message(self) -> Message:
        self.take("(")
        head = self.peek()
        self.skip()
        if head == "meta":
            toks = self.until_rp(self.meta_token)
            self.take(")")
            return self.built("meta", "(meta " + " ".join(toks) + ")", 7)
        if head == "freeform":
            s = str(self.take("STR"))[1:-1]
            if len(s) > self.freeform_size:
                raise _Fail("freeform")
            self.take(")")
            return self.built("freeform", f'(freeform "{s}")', 8, 7)
        if head == "unsupported_clang":
            self.take(")")
            return self.built("unsupported", "(unsupported_clang)", 8, 7)
        if head in ("info", "advice"):
            toks = self.until_rp(self.token)
            self.take(")")
            return self.built(head, f"({head} " + " ".join(toks) + ")", 7)
        if head == "define":
            defs = self.until_rp(self.define_token)
            self.take(")")
            return self.built("define", "(define " + " ".join(defs) + ")", 8, 7)
        if head == "rule":
            acts = self.until_rp(self.activation)
            self.take(")")
            return self.built("rule", "(rule " + "".join(acts) + ")", 8)
        if head == "delete":
            ids = self.id_list()
            self.take(")")
            return self.built("del", f"(delete {ids})", 8)
        raise _Fail("message")

    @_nt
    def meta_token(self) -> str:
        self.take("(")
        self.take("ver")
        v = self.num()
        self.take(")")
        return f"(ver {v})"

    @_nt
    def token(self) -> str:
        self.take("(")
        if self.peek() == "clear":
            self.skip()
            self.take(")")
            return "(clear)"
        ttl = self.take("INT")
        cond = self.condition()
        dirs = self.until_rp(self.directive)
        self.take(")")
        return f"({ttl} {cond} " + " ".join(dirs) + ")"

    @_nt
    def define_token(self) -> str:
        self.take("(")
        head = self.peek()
        self.skip()
        if head == "definerule":
            rid = self.var()
            mode = self.take("model") if self.peek() == "model" else self.take("direc")
            rule = self.rule()
            self.take(")")
            self.ver(8)
            return f"(definerule {rid} {mode} {rule})"
        parts = {"definec": self.condition, "defined": self.directive,
                 "definer": self.region, "definea": self.action}
        if head not in parts:
            raise _Fail("define")
        name = self.name()
        body = parts[head]()
        self.take(")")
        return f'({head} "{name}" {body})'

    @_nt
    def activation(self) -> str:
        self.take("(")
        on = self.take("ONOFF")
        ids = self.id_list()
        self.take(")")
        return f"({on} {ids})"

    @_nt
    def id_list(self) -> str:
        """RuleIDList::print: ``all``, one id bare, more in parentheses."""
        if self.peek() == "all":
            self.skip()
            return "all"
        if self.peek() == "VAR":
            return self.var()
        self.take("(")
        ids = self.many("VAR", self.var)
        self.take(")")
        return ids[0] if len(ids) == 1 else "(" + " ".join(ids) + ")"

    @_nt
    def rule(self) -> str:
        if self.peek() != "(" or self.peek(1) == "VAR":
            return self.id_list()
        self.take("(")
        cond = self.condition()
        if self.peek() == "STR" or (self.peek() == "(" and self.peek(1) == "DODONT"):
            items = self.until_rp(self.directive)
        else:
            items = self.until_rp(self.rule)
        self.take(")")
        return f"({cond} " + " ".join(items) + ")"

    # ---------------------------------------------------------------- directives, actions
    @_nt
    def directive(self) -> str:
        if self.peek() == "STR":
            return f'"{self.name()}"'
        self.take("(")
        do = self.take("DODONT")
        team = self.take("TEAM")
        players = self.unum_set()
        acts = self.until_rp(self.action)
        self.take(")")
        return f"({do} {team} {players} " + "".join(acts) + ")"

    @_nt
    def action(self) -> str:
        if self.peek() == "STR":
            return f'"{self.name()}"'
        self.take("(")
        head = self.peek()
        self.skip()
        if head in ("pos", "home", "oline", "dribble", "clear"):
            body = self.region()
        elif head in ("mark", "tackle"):
            body = self.unum_set()
        elif head in ("markl", "pass", "bto"):
            if self.peek() == "{":
                body = self.unum_set()
            elif head == "bto":
                body = self.region() + " " + self.bmove_set()
            else:
                body = self.region()
        elif head == "htype":
            body = str(self.take("INT"))
        elif head in ("shoot", "hold", "intercept"):
            body = ""
        else:
            raise _Fail("action")
        self.take(")")
        if head in ("pass", "dribble", "clear", "shoot", "hold", "intercept", "tackle"):
            self.ver(8)
        return f"({head} {body})" if body else f"({head})"

    @_nt
    def bmove_set(self) -> str:
        self.take("{")
        moves = set(self.many("BMOVE", lambda: self.take("BMOVE")))
        self.take("}")
        return "{" + "".join(_BMOVE_CHARS[m] for m in sorted(moves)) + "}"  # type: ignore[index]

    @_nt
    def unum(self) -> str:
        kind = self.peek()
        if kind == "INT":
            return _unum_int(self.take("INT"))  # type: ignore[arg-type]
        v = self.var() if kind == "VAR" else self.name()
        self.ver(8)
        return v

    @_nt
    def unum_set(self) -> str:
        self.take("{")
        items = self.until_rp(self.unum, "}")
        self.take("}")
        return "{" + " ".join(reversed(items)) + "}"

    # ---------------------------------------------------------------- conditions
    @_nt
    def condition(self) -> str:
        if self.peek() == "STR":
            return f'"{self.name(stripped=False)}"'
        self.take("(")
        head = self.peek()
        self.skip()
        if head in ("true", "false"):
            out = f"({head})"
        elif head == "ppos":
            team = self.take("TEAM")
            players = self.unum_set()
            lo, hi = self.take("INT"), self.take("INT")
            out = f"(ppos {team} {players} {lo} {hi} {self.region()})"
        elif head == "bpos":
            out = f"(bpos {self.region()})"
        elif head == "bowner":
            team = self.take("TEAM")
            out = f"(bowner {team} {self.unum_set()})"
        elif head == "playm":
            out = f"(playm {self.take('PM')})"
        elif head in ("and", "or"):
            out = f"({head} " + " ".join(self.until_rp(self.condition)) + ")"
        elif head == "not":
            out = f"(not {self.condition()})"
        elif head == "unum":
            v = self.var() if self.peek() == "VAR" else self.name(stripped=False)
            out = f"(unum {v} {self.unum_set()})"
        elif head in ("time", "opp_goals", "our_goals", "goal_diff"):
            op = self.take("COMP")
            out = f"({head} {op} {self.take('INT')})"
        elif head == "INT":
            value = self.toks[self.i - 1][1]
            op = SWAP[str(self.take("COMP"))]
            what = self.peek()
            if what not in ("time", "opp_goals", "our_goals", "goal_diff"):
                raise _Fail("comparison")
            self.skip()
            out = f"({what} {op} {value})"
        else:
            raise _Fail("condition")
        self.take(")")
        if head in ("unum", "time", "opp_goals", "our_goals", "goal_diff", "INT"):
            self.ver(8)
        return out

    # ---------------------------------------------------------------- regions, points
    @_nt
    def region(self) -> str:
        if self.peek() == "STR":
            return f'"{self.name()}"'
        if self.peek(1) in ("pt", "("):
            return self.point()
        self.take("(")
        head = self.peek()
        self.skip()
        if head == "null":
            out = "(null)"
        elif head in ("quad", "tri", "rec"):
            pts = [self.point() for _ in range({"quad": 4, "tri": 3, "rec": 2}[head])]
            out = f"({head} " + " ".join(pts[:3]) + ")"  # RegQuad::print's loop stops at 3
        elif head == "arc":
            center = self.point()
            nums = [self.num() for _ in range(4)]
            out = f"(arc {center} " + " ".join(nums) + ")"
        elif head == "reg":
            out = "(reg " + " ".join(self.until_rp(self.region)) + ")"
        else:
            raise _Fail("region")
        self.take(")")
        if head in ("quad", "tri", "rec"):
            self.ver(7 if head == "quad" else 8)
        return out

    @_nt
    def point(self) -> str:
        self.take("(")
        if self.peek() != "pt":
            out = self.point_expr(0)
            self.take(")")
            return out
        self.skip()
        kind = self.peek()
        if kind == "ball":
            self.skip()
            out = "(pt ball)"
        elif kind == "TEAM":
            team = self.take("TEAM")
            who = self.peek()
            if who == "INT":
                out = f"(pt {team} {_unum_int(self.take('INT'))})"  # type: ignore[arg-type]
            else:
                v = self.var() if who == "VAR" else self.name(stripped=False)
                out = f"(pt {team} {v})"
        else:
            x, y = self.num(), self.num()
            out = f"(pt {x} {y} {self.point()})" if self.peek() == "(" else f"(pt {x} {y})"
        self.take(")")
        if kind == "TEAM" and who != "INT":
            self.ver(8)
        return out

    def point_expr(self, min_prec: int) -> str:
        """point_list: + - below * /, all left-associative (the grammar's %left lines)."""
        left = self.point()
        while self.peek() == "ARITH":
            op = str(self.toks[self.i][1])
            prec = 1 if op in "*/" else 0
            if prec < min_prec:
                break
            base = self.sp - 1  # the left operand, reduced to one point_list
            self.skip()
            right = self.point_expr(prec + 1)
            self.sp = base + 1
            self.ver(8)
            left = f"({left} {op} {right})"
        return left


def _unum_int(n: int) -> str:
    """UNum from an int: 12 (uMax) is no player, ``(null)``; others print as unsigned."""
    return "(null)" if n == 12 else str(n % 2**32)


def parse(command: str, freeform_size: int = 128) -> Message | None:
    """rcss::clang::Parser over a whole ``(say MSG)`` command; None where it fails."""
    try:
        p = _Parser(tokens(command), freeform_size)
        msg = p.command()
        if p.peek() != "EOF":
            return None
        return msg
    except (_Fail, RecursionError):
        return None


def supported(min_ver: int, max_ver: int, cmin: int, cmax: int) -> bool:
    """Msg::isSupported: a range min >= max is heard by a player that covers either end; a
    range min < max only by one that covers all of it."""
    if min_ver >= max_ver:
        return cmin <= max_ver <= cmax or cmin <= min_ver <= cmax
    return cmin <= min_ver and cmax >= max_ver
