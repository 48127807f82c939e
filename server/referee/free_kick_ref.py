"""rcssserver 19's FreeKickRef: free kicks, kick-offs, kick-ins, corners, goal kicks and their faults."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from server.physics.world import (
    FREE_KICK_FAULT,
    LEFT,
    PITCH_LENGTH,
    RIGHT,
)
from server.referee.geometry import (
    NEUTRAL,
    PENALTY_AREA_LENGTH,
    PENALTY_AREA_WIDTH,
    Pos,
    RArea,
    in_penalty_area,
    is_penalty_shoot_out,
    mode_of,
    move_out_of_penalty,
    opp,
    truncate_to_pitch,
)
from server.referee.rule import (
    FREE_KICKS,
    GOAL_KICKS,
    STOPPED,
    Rule,
    side,
)

if TYPE_CHECKING:
    from server.referee.referee import Referee


class FreeKickRef(Rule):
    """Set pieces: play_on at the first kick, free_kick_fault (the taker plays the ball twice
    after dashing), goal kicks out of the penalty area, a drop ball after drop_ball_time."""

    def __init__(self, ref: Referee) -> None:
        super().__init__(ref)
        self.kick_taken_ = False
        self.taker = -1
        self.taker_dashes = 0
        self.goal_kick_count = 0
        self.timer = -1
        self.after_fault_time = 0

    def _dashes(self, slot: int) -> int:
        return int(self.ref.world.dash_count[slot])

    def _take(self, slot: int) -> None:
        self.kick_taken_ = True
        self.taker = slot
        self.taker_dashes = self._dashes(slot)

    def _fault(self, fault_side: int) -> None:
        self.ref.set_player_state(self.taker, FREE_KICK_FAULT)
        self._call_fault(fault_side, self.ref.ball())

    def kick_taken(self, slot: int, accel_r: float) -> None:
        pm = self.mode
        ref = self.ref
        sp = self.sp
        if is_penalty_shoot_out(pm):
            return
        if pm in GOAL_KICKS:
            if (pm == "goal_kick_l") != (side(slot) == LEFT):
                ref.award_goal_kick(1 - side(slot), ref.ball())
                self.goal_kick_count = -1
                self.kick_taken_ = False
                return
            if self.kick_taken_:
                if slot != self.taker:
                    if sp.proper_goal_kicks:
                        ref.award_goal_kick(side(self.taker), ref.ball())
                elif self.taker_dashes != self._dashes(self.taker):
                    if sp.free_kick_faults:
                        self._fault(side(slot))
                    elif sp.proper_goal_kicks:
                        ref.award_goal_kick(side(self.taker), ref.ball())
            self._take(slot)
        elif pm in ("offside_l", "offside_r"):
            pass
        elif pm != "play_on":
            self._take(slot)
            ref.change_play_mode("play_on")
        elif self.kick_taken_:
            if self.taker == slot and sp.free_kick_faults:
                if self._dashes(self.taker) > self.taker_dashes:
                    self._fault(side(self.taker))
            else:
                self.kick_taken_ = False

    def tackle_taken(self, slot: int, accel_r: float, foul: bool) -> None:
        self.kick_taken(slot, accel_r)

    def ball_touched(self, slot: int) -> None:
        pm = self.mode
        if pm in GOAL_KICKS and (pm == "goal_kick_l") != (side(slot) == LEFT):
            self.ref.award_goal_kick(1 - side(slot), self.ref.ball())
            self.goal_kick_count = -1
            self.kick_taken_ = False
            return
        if self.kick_taken_:
            if self.taker == slot and self.sp.free_kick_faults:
                if self._dashes(self.taker) > self.taker_dashes:
                    self._fault(side(self.taker))
            else:
                self.kick_taken_ = False

    def analyse(self) -> None:
        pm = self.mode
        ref = self.ref
        if is_penalty_shoot_out(pm):
            return
        if pm in ("free_kick_fault_l", "free_kick_fault_r"):
            fault = LEFT if pm.endswith("_l") else RIGHT
            self._after_stoppage("after_fault_time", fault, mode_of("free_kick", 1 - fault))
            return
        if pm in ("back_pass_l", "back_pass_r", "catch_fault_l", "catch_fault_r"):
            return
        if pm in GOAL_KICKS:
            self._place_players_for_goal_kick()
            ref.place_players_in_field()
            if not in_penalty_area(NEUTRAL, ref.ball(), float(self.sp.ball_size)):
                ref.change_play_mode("play_on")
            elif self.kick_taken_ and self.sp.proper_goal_kicks:
                v = ref.world.ball_vel
                if math.hypot(float(v[0]), float(v[1])) < float(self.sp.stopped_ball_vel):
                    if self.goal_kick_count >= int(self.sp.max_goal_kicks):
                        ref.award_free_kick(1 - side(self.taker), ref.ball())
                    else:
                        ref.award_goal_kick(side(self.taker), ref.ball())
            else:
                self._count_down()
            return
        if (pm not in ("play_on", "before_kick_off", "time_over") and pm not in STOPPED):
            v = ref.world.ball_vel
            if v[0] != 0.0 or v[1] != 0.0:
                ref.change_play_mode("play_on")
        ref.place_players_in_field()
        # (rcssserver's list here leaves out before_kick_off and goal_l/r: they are cleared too)
        if (pm not in ("play_on", "time_over") and pm not in GOAL_KICKS
                and (pm not in STOPPED or pm in ("goal_l", "goal_r"))):
            ref.clear_players_from_ball(opp(ref.host.kick_off_side))
        if pm in FREE_KICKS:
            self._count_down()

    def _count_down(self) -> None:
        if self.timer > -1:
            self.timer -= 1
        if self.timer == 0:
            self.ref.award_drop_ball(self.ref.ball())

    def play_mode_change(self, mode: str) -> None:
        ref = self.ref
        if mode != "play_on":
            self.kick_taken_ = False
        if mode in FREE_KICKS or mode in GOAL_KICKS:
            ref.clear_players_from_ball(RIGHT if mode.endswith("_l") else LEFT)
        elif mode == "drop_ball":
            ref.clear_players_from_ball(NEUTRAL)
        if mode in GOAL_KICKS:
            self.timer = int(self.sp.drop_ball_time)
            # rcssserver compares with the mode already changed: a goal kick always counts on
            self.goal_kick_count = (0 if self.mode not in GOAL_KICKS
                                    else self.goal_kick_count + 1)
        else:
            self.goal_kick_count = 0
        if mode in FREE_KICKS:
            self.timer = int(self.sp.drop_ball_time)
        if mode not in FREE_KICKS and mode not in GOAL_KICKS:
            self.timer = -1
        if mode in ("free_kick_fault_l", "free_kick_fault_r"):
            ref.clear_ball_catcher()
            self.after_fault_time = 0

    def _call_fault(self, fault_side: int, pos: Pos) -> None:
        pos = move_out_of_penalty(fault_side, truncate_to_pitch(pos))
        self.ref.clear_ball_catcher()
        self.ref.place_ball(mode_of("free_kick_fault", fault_side), 1 - fault_side, pos)
        self.after_fault_time = 0

    def _place_players_for_goal_kick(self) -> None:
        ref = self.ref
        left_kick = self.mode == "goal_kick_l"
        opp_side = RIGHT if left_kick else LEFT
        sgn = -1.0 if left_kick else 1.0  # rcssserver's oppside value
        cx = (-PITCH_LENGTH / 2 + PENALTY_AREA_LENGTH / 2.0) if left_kick else (
            PITCH_LENGTH / 2 - PENALTY_AREA_LENGTH / 2.0)
        area = RArea.centred(cx, 0.0, PENALTY_AREA_LENGTH, PENALTY_AREA_WIDTH)
        for s in ref.enabled_slots():
            if side(s) != opp_side:
                continue
            size = ref.size(s)
            expand = RArea(area.left - size, area.right + size, area.top - size,
                           area.bottom + size)
            p = ref.pos(s)
            if expand.contains(p):
                nx, ny = expand.nearest_edge(p)
                if nx * sgn >= PITCH_LENGTH / 2:
                    nx = (PITCH_LENGTH / 2 - PENALTY_AREA_LENGTH - size) * sgn
                ref.move_player_to(s, (nx, ny))
