"""The online coach's CLang (issue 10): what rcssserver's grammar accepts and prints back to the
players, by their ``(clang (ver MIN MAX))``; what it refuses; the per-type windows in play_on.
"""

from __future__ import annotations

from tests.differential.scenarios.base import Script, olcoach, player, scenario, trainer

# Valid messages of every type and every grammar rule, with numbers printed back in
# rcssserver's own format (ints, reals, exponents, signs).
VALID = [
    '(say (info (10 (true) (do our {1} (pos (pt 0 0))))))',
    '(say (advice (20 (and (bpos (rec (pt -10 -10) (pt 10 10))) (playm play_on)) '
    '(dont opp {2 3} (mark {4}) (home (arc (pt 0 0) 1 2.5 -30 60))))))',
    '(say (define (definec "c1" (not (false))) (definer "r1" (quad (pt 1 1) (pt 2 2) '
    '(pt 3 3) (pt 4 4))) (defined "d1" (do our {0} (bto (tri (pt ball) (pt our 3) '
    '(pt opp 5)) {p d c s}))) (definea "a1" (htype 3))))',
    '(say (meta (ver 7) (ver 8.5)))',
    '(say (freeform "hello world"))',
    '(say (rule (on r1) (off (r2 r3)) (on all)))',
    '(say (delete (r1 r2)))',
    '(say (delete all))',
    '(say (delete r1))',
    '(say (define (definerule r1 model ((time > 100) (do our {X} (pass {1 2}))))))',
    '(say (define (definerule r2 direc ((ppos our {1 2} 1 11 (reg (pt 0 0) (null))) '
    '((true) (do our {3} (shoot) (hold) (intercept) (dribble (pt 10 0)) (clear (pt 0 30)) '
    '(tackle {5})))))))',
    '(say (info (5 (or (bowner our {0}) (unum X {1 2}) (unum "S" {3}) (3 <= our_goals) '
    '(goal_diff != 0) (opp_goals == 1) (10 < time) (time >= 5)) (do our {1} (markl {1}) '
    '(markl (pt 0 0)) (oline (pt 0 0)) (bto {1 2}) "a1") "d1")))',
    '(say (advice (clear) (6 "c1" (do our {X "S"} (pos "r1")))))',
    '(say (info (7 (bpos ((pt 1 2) + (pt 3 4) * (pt 1 1))) (do opp {1} '
    '(pos (pt 1.5 -2 (pt ball)))))))',
    '(say (info (8 (bpos (pt 1e2 -0.5)) (do our {1} (pos (pt +3 .5))))))',
    '(say (info (9 (bpos (pt 123456789 0.000001)) (do our {1} (pos (pt our X))))))',
    '(say (info (11 (true) (do our {1} (pos (pt opp "S")) (pos (pt -0 1.25e-3)))))) ',
    '(say (define (definec "my cond" (true)))) ',
    '(say(meta(ver 8)))',
    '  (  say   (  meta   (  ver   8  )  )  )  ',
    '(say (unsupported_clang))',
    '(say (info (12 (true) (do our {12} (pos (pt 0 0))))))',
    '(say (advice (-3 (true) (do our {1} (htype -1)))))',
    '(say (info (13 (true) (do our {13 -1 0 11} (pos (pt our -1)) (pos (pt opp 12))))))',
    '(say (rule (on (r1)) (off (r1 r2 r3))))',
    '(say (define (definerule r3 model ((true) r1 (r2 r3) all ("c1" "d1"))) (definec "c2" '
    '(and "c1" (ppos opp {X} 0 2 "r1"))) (definer "r2" (arc (pt 1 1) 0 1e9 -180 360))))',
    '(say (info (14 (true) (do our {1} (bto (pt 0 0) {sspd}) (pos ((pt 1 1) - (pt 2 2) - '
    '(pt 3 3) / (pt 4 4))) (pos ((pt 1 1)))))))',
    '(say (freeform "' + "y" * 128 + '"))',
    '(say (define (definea "abcdefgh" (htype 1)) (definec "abcdef" (true))))',
]

MALFORMED = [
    '(say (info (10 (true) (do our {1} (pos (pt 0 0)))))',   # unbalanced
    '(say (inform (10 (true) (do our {1} (pos (pt 0 0))))))',  # no such message type
    '(say (advice (10 (maybe) (do our {1} (pos (pt 0 0))))))',  # no such condition
    '(say (info (x (true) (do our {1} (pos (pt 0 0))))))',  # a rule's time is no number
    '(say (info (1.5 (true) (do our {1} (pos (pt 0 0))))))',  # a real where an int goes
    '(say (freeform "' + "x" * 200 + '"))',  # longer than say_coach_msg_size
    '(say (freeform "bad,char"))',  # outside the grammar's string characters
    '(say (freeform ""))',
    '(say)', '(say )', '(say (meta))', '(say (info))', '(say (define))', '(say (delete))',
    '(say (del r1))',  # the lexer reads d (a ball move) and el
    '(say (rule (on)))', '(say (meta (ver 8))) junk', '(say (meta (ver 8)) (meta (ver 7)))',
    '(say (define (definec "' + "c" * 80 + '" (true))))',  # a name longer than strVarSize
    '(say (rule (on ' + "r" * 80 + ')))',
    '(say (info (10 (true) (do our {} (pos (pt 0 0))))))',  # empty unum set
    '(say (info (10 (true) (do our {1} (bto (pt 0 0) {x})))))',  # no such ball move
    '(say (info (10 (time = 5) (do our {1} (pos (pt 0 0))))))',
    '(say (info (10 (true) (do all {1} (pos (pt 0 0))))))',
    '(say (meta (ver abc)))', '(say (meta (ver 1e400)))',
    '(say freeform "x")', '(say "text")', '(say (freeform text))',
    '(say (hear 1 online_coach_left 1 (meta (ver 8))))',
    '(say (info (5 (true) (do our {1} "a1")) "d1"))',  # a directive after the token's end
    '(say (info (5 (true) (do our {1} (pos (pt 0 0))))))\r',  # CR is no CLang whitespace
    '(say (info (5 (true) (do our {1} (pos (pt 0 0)))))))',
    '(say (define (definec "toolong1" (true))))', '(say (info (5 "abcdefg" "d1")))',
]


def _clang_messages() -> dict:
    s = Script()
    # one player's (clang) a phase: rcssserver reads the players' sockets in an order it
    # shuffles, and the coach is told of each in that order
    s.at(0, "a1", "(clang (ver 7 8))")
    s.at(0, "b1", "(clang (ver 7 8))")
    s.at(0, "coach_l", "(eye on)")
    s.at(1, "a2", "(clang (ver 1 6))")
    s.at(2, "a4", "(clang (ver 8 8))")
    s.at(3, "a5", "(clang (ver 7 7))")
    s.at(4, "a3", "(clang)", "(clang (ver 7))", "(clang (ver a b))", "(clang ver 7 8)",
         "(clang (ver 9 8))(clang (ver 8 9))")
    for k, text in enumerate(VALID):
        s.at(2 + k // 4, "coach_l", text)
    s.at(9, "coach_r", VALID[0], VALID[4])
    s.at(10, "trainer", "(change_mode play_on)")
    s.at(11, "coach_l", VALID[0], VALID[1], VALID[2], VALID[3], VALID[5], VALID[6])
    s.at(13, "a5", "(clang (ver 6 8))")
    s.at(14, "coach_l", VALID[4])
    s.at(20, "trainer", "(change_mode before_kick_off)")
    s.at(21, "coach_l", VALID[4])
    clients = [trainer(15), player("a1", "Left", 15), player("a2", "Left", 15),
               player("a3", "Left", 15), player("a4", "Left", 15), player("a5", "Left", 8),
               player("b1", "Right", 15), olcoach("coach_l", "Left", 15),
               olcoach("coach_r", "Right", 8)]
    return scenario("clang_messages", "CLang messages of every type and grammar rule from an "
                    "online coach, before kick-off and in play_on (clang_mess_delay 4): the "
                    "text players hear by their (clang (ver MIN MAX)), unsupported_clang, "
                    "the coach's clang ver notices, malformed (clang) commands", clients, s, 24,
                    params=["server::clang_mess_delay=4"])


def _clang_malformed() -> dict:
    s = Script()
    s.at(0, "a1", "(clang (ver 7 8))")
    for k, text in enumerate(MALFORMED):
        s.at(1 + k // 4, "coach_l", text)
    clients = [trainer(15), player("a1", "Left", 15), olcoach("coach_l", "Left", 15)]
    return scenario("clang_malformed", "online-coach say that rcssserver's CLang grammar "
                    "refuses: unbalanced, unknown types and conditions, bad numbers, too long "
                    "names and freeform texts, trailing text", clients, s, 12)


def _clang_windows() -> dict:
    s = Script()
    s.at(0, "a1", "(clang (ver 7 8))")
    s.at(1, "trainer", "(change_mode play_on)")
    kinds = [VALID[0], VALID[1], VALID[2], VALID[3], VALID[5], VALID[6]]
    for phase in (2, 3, 12, 13):
        s.at(phase, "coach_l", *kinds, *kinds)
    for phase in range(2, 22, 2):
        s.at(phase, "coach_r", '(say (freeform "ff"))')
    s.at(5, "coach_l", '(say (freeform "a"))', '(say (freeform "b"))')
    s.at(22, "trainer", "(change_mode free_kick_l)")
    s.at(23, "coach_l", *kinds, *kinds, '(say (freeform "c"))')
    s.at(23, "coach_r", '(say (freeform "ff"))')
    s.at(24, "coach_r", '(say (freeform "ff"))', '(say (freeform "ff"))')  # over cnt_max
    clients = [trainer(15), player("a1", "Left", 15), player("b1", "Right", 15),
               olcoach("coach_l", "Left", 15), olcoach("coach_r", "Right", 15)]
    return scenario("clang_windows", "the online coach's CLang allowances in play_on: "
                    "clang_*_win messages of each type per clang_win_size cycles, "
                    "clang_mess_delay and clang_mess_per_cycle, the freeform wait and send "
                    "periods and say_coach_cnt_max; no limit out of play_on", clients, s, 27,
                    params=["server::clang_win_size=10", "server::clang_mess_delay=2",
                            "server::clang_mess_per_cycle=1", "server::clang_info_win=2",
                            "server::clang_advice_win=1", "server::clang_define_win=1",
                            "server::clang_meta_win=1", "server::clang_rule_win=1",
                            "server::clang_del_win=1", "server::freeform_wait_period=6",
                            "server::freeform_send_period=3", "server::say_coach_cnt_max=4"])


def _deep(kind: str, depth: int) -> str:
    """A CLang message nested ``depth`` times in one of its recursive rules."""
    do = "(do our {1} (pos (pt 0 0)))"
    if kind == "not":  # (not (not ... (true)))
        return f"(say (info (10 {'(not ' * depth}(true){')' * depth} {do})))"
    if kind == "and":  # (and (and ... (true) (false)) (false))
        return f"(say (advice (10 {'(and ' * depth}(true){' (false))' * depth} {do})))"
    if kind == "pt":  # ((pt 1 1) + ((pt 1 1) + ... (pt 0 0)))
        pt = "((pt 1 1) + " * depth + "(pt 0 0)" + ")" * depth
        return f"(say (info (10 (true) (do our {{1}} (pos {pt})))))"
    if kind == "ptrel":  # (pt 1 2 (pt 1 2 ... (pt 0 0)))
        pt = "(pt 1 2 " * depth + "(pt 0 0)" + ")" * depth
        return f"(say (info (10 (true) (do our {{1}} (pos {pt})))))"
    if kind == "reg":  # (reg (reg ... (null)) (null))
        reg = "(reg " * depth + "(null)" + " (null))" * depth
        return f"(say (info (10 (bpos {reg}) {do})))"
    if kind == "rule":  # nested rules: ((true) ((true) ... r1))
        rule = "((true) " * depth + "r1" + ")" * depth
        return f"(say (define (definerule r2 model {rule})))"
    # a long unum set at the bottom of nested conditions
    unums = "{" + " ".join(str(1 + k % 11) for k in range(40)) + "}"
    return f"(say (info (10 {'(not ' * depth}(bowner our {unums}){')' * depth} {do})))"


# Each nesting at the deepest rcssserver's parser takes and one past it (where the emulated
# stack of protocol.clang, STACK_LIMIT, put them), and far past it.
DEEP = {"not": [94, 95, 400, 1340], "and": [94, 95, 570], "pt": [60, 61, 600],
        "ptrel": [45, 46], "reg": [93, 94], "rule": [94, 95], "unums": [93, 94]}


def _clang_deep() -> dict:
    s = Script()
    s.at(0, "a1", "(clang (ver 7 8))")
    phase = 1
    for kind, ds in DEEP.items():
        for d in ds:
            s.at(phase, "coach_l", _deep(kind, d))
            phase += 1
    clients = [trainer(15), player("a1", "Left", 15), olcoach("coach_l", "Left", 15)]
    return scenario("clang_deep", "deeply nested CLang (not, and, point arithmetic, relative "
                    "points, regions, rules, a long unum set) at the deepest rcssserver's "
                    "parser takes (its bison stack of 200 states), one past it, and up to a "
                    "datagram's size", clients, s, phase + 2)


SCENARIOS = [_clang_messages(), _clang_malformed(), _clang_windows(), _clang_deep()]
