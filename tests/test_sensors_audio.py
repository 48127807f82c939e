"""The hear model (rcssserver's AudioSenderPlayerv1/v7/v8, AudioSenderCoach, AudioSenderOnlineCoach)
driven through a fake stadium: who hears which say, when, and in which format."""

from __future__ import annotations

from dataclasses import dataclass, field
from types import SimpleNamespace

import numpy as np
from physics_refdata import reference_params

from server.physics.world import enable_player, new_world
from server.sensors.audio import AudioModel

PARAMS = reference_params()
SP = PARAMS.sp


@dataclass(eq=False)
class Listener:
    version: float
    slot: int = -1
    side: int | None = None
    ear: bool = False
    connected: bool = True
    ear_partial: list[bool] = field(default_factory=lambda: [False, False])
    ear_complete: list[bool] = field(default_factory=lambda: [True, True])
    got: list[str] = field(default_factory=list)


class Coach(Listener):
    """A coach listener has no slot (the model tells players from coaches by ``slot``)."""

    def __getattribute__(self, name: str):
        if name == "slot":
            raise AttributeError(name)
        return super().__getattribute__(name)


class FakeStadium:
    def __init__(self, versions: dict[int, float], seed: int = 0) -> None:
        self.sp = SP
        self.world = new_world(SP, PARAMS.types)
        self.world.team_names[:] = ["Left", "Right"]
        self.players = {}
        for slot, v in versions.items():
            enable_player(self.world, slot, SP, PARAMS.types, goalie=slot in (0, 11))
            self.players[slot] = Listener(version=v, slot=slot)
            self.world.pos[slot] = (slot % 11 * 3.0, 0.0)
            self.world.body[slot] = 0.0
        self.world.time = 42
        self.trainer = None
        self.olcoaches = [None, None]
        self.rng = np.random.default_rng(seed)

    def send(self, c, text: str) -> None:
        c.got.append(text)


def test_v8_hears_after_new_cycle_older_versions_at_once() -> None:
    st = FakeStadium({1: 15.0, 2: 7.0, 3: 6.0, 4: 18.0})
    am = AudioModel(SP)
    am.player_say(st, st.players[4], "hello")
    p = st.players
    assert p[2].got == ['(hear 42 0 "hello")']  # v7: quoted, rounded direction
    assert p[3].got == ["(hear 42 0 hello)"]  # v<7: no quotes
    assert p[1].got == [] and p[4].got == []  # v>=8: cached
    st.world.time = 43
    am.new_cycle(st)
    assert p[1].got == ['(hear 43 0 our 5 "hello")']
    assert p[4].got == ['(hear 43 self "hello")']
    am.new_cycle(st)
    assert len(p[1].got) == 1  # delivered once


def test_audio_cut_dist_opponents_and_direction_relative_to_body() -> None:
    st = FakeStadium({1: 15.0, 12: 15.0, 13: 15.0})
    w = st.world
    w.pos[12] = (0.0, 10.0)
    w.body[12] = 45.0
    w.neck[12] = 30.0  # the direction is relative to the body only
    w.pos[13] = (0.0, 60.0)  # 60 m away: beyond audio_cut_dist 50
    am = AudioModel(SP)
    am.player_say(st, st.players[1], "x")
    am.new_cycle(st)
    # from (0, 10) facing 45: the sender at (3, 0) is at -73.3 deg -> -118.3, truncated
    assert st.players[12].got == ['(hear 42 -118 opp "x")']
    assert st.players[13].got == []


def test_hear_capacity_and_partial_ear() -> None:
    st = FakeStadium({1: 15.0, 2: 15.0, 3: 15.0, 12: 15.0})
    am = AudioModel(SP)
    am.player_say(st, st.players[2], "a")
    am.player_say(st, st.players[3], "b")
    am.player_say(st, st.players[12], "c")
    am.new_cycle(st)
    got = st.players[1].got
    # hear_max 1, hear_decay 1: one teammate message and one opponent message in full,
    # the second teammate's is dropped (partial ear off by default)
    assert sorted(got) in (
        ['(hear 42 0 opp "c")', '(hear 42 0 our 3 "a")'],
        ['(hear 42 0 opp "c")', '(hear 42 0 our 4 "b")'],
    )
    assert st.world.hear_capacity_teammate[1] == 0 and st.world.hear_capacity_opponent[1] == 0
    # with the partial ear on, the capacity-less message arrives without its text
    st2 = FakeStadium({1: 15.0, 2: 15.0, 3: 15.0})
    st2.players[1].ear_partial = [True, True]
    am2 = AudioModel(SP)
    am2.player_say(st2, st2.players[2], "a")
    am2.player_say(st2, st2.players[3], "b")
    am2.new_cycle(st2)
    assert len(st2.players[1].got) == 2
    assert any(m in ("(hear 42 our 3)", "(hear 42 our 4)") for m in st2.players[1].got)
    # ear off for a side: nothing from it is even cached
    st3 = FakeStadium({1: 15.0, 12: 15.0})
    st3.players[1].ear_complete = [True, False]
    am3 = AudioModel(SP)
    am3.player_say(st3, st3.players[12], "z")
    am3.new_cycle(st3)
    assert st3.players[1].got == []


def test_attentionto_target_is_heard_first() -> None:
    firsts = set()
    for seed in range(20):
        st = FakeStadium({1: 15.0, 2: 15.0, 3: 15.0, 4: 15.0}, seed=seed)
        st.world.focus_target[1] = 3
        am = AudioModel(SP)
        for s in (2, 4, 3):
            am.player_say(st, st.players[s], f"m{s}")
        am.new_cycle(st)
        firsts.add(st.players[1].got[0])
    assert firsts == {'(hear 42 0 our 4 "m3")'}


def test_coaches_hear_players() -> None:
    st = FakeStadium({0: 15.0, 12: 15.0})
    st.trainer = Coach(version=15.0, ear=True)
    st.olcoaches = [Coach(version=15.0, side=0), Coach(version=6.0, side=1)]
    sp = SimpleNamespace(**vars(SP))
    sp.fixed_teamname_l = "Anon"
    am = AudioModel(sp)
    am.player_say(st, st.players[0], "hi")
    assert st.trainer.got == ['(hear 42 (p "Left" 1 goalie) "hi")']
    assert st.olcoaches[0].got == ['(hear 42 (p "Left" 1 goalie) "hi")']
    assert st.olcoaches[1].got == ["(hear 42 (player Anon 1) hi)"]  # v<7: long name, no quotes
    st.trainer.ear = False
    am.player_say(st, st.players[12], "yo")
    assert len(st.trainer.got) == 1


def test_coach_say_reaches_players_and_coaches() -> None:
    st = FakeStadium({1: 15.0, 2: 6.0, 3: 7.0})
    st.olcoaches = [Coach(version=15.0, side=0), None]
    am = AudioModel(SP)
    am.coach_say(st, None, "go")  # the trainer
    assert st.players[2].got == ["(hear 42 referee go)"]
    assert st.players[3].got == ['(hear 42 coach "go")']
    assert st.olcoaches[0].got == ["(hear 42 referee go)"]
    am.coach_say(st, st.olcoaches[0], "freeform")  # an online coach's freeform message
    st.world.time = 43
    am.new_cycle(st)
    assert st.players[1].got == ['(hear 43 coach "go")', '(hear 43 online_coach_left "freeform")']
