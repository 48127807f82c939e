"""rcssserver 19's OffsideRef: offside lines, the offside call and the free kick after it."""

from __future__ import annotations

from typing import TYPE_CHECKING

from server.physics.world import (
    LEFT,
    PITCH_LENGTH,
    PITCH_WIDTH,
    RIGHT,
)
from server.referee.geometry import (
    CLEAR_PLAYER_TIME,
    GOAL_AREA_LENGTH,
    GOAL_AREA_WIDTH,
    Pos,
    RArea,
    circle_contains,
    circle_nearest_edge,
    is_penalty_shoot_out,
    mode_of,
)
from server.referee.rule import (
    AFTER_WAIT,
    Rule,
    side,
)

if TYPE_CHECKING:
    from server.referee.referee import Referee


class OffsideRef(Rule):
    """Offside marks at each kick; a marked player who plays the ball is offside."""

    def __init__(self, ref: Referee) -> None:
        super().__init__(ref)
        self.candidates: list[tuple[int, Pos]] = []
        self.offside_pos: Pos = (0.0, 0.0)
        self.last_kick_time = -1
        self.last_kick_stoppage_time = -1
        self.last_kick_accel_r = 0.0
        self.last_kicker_side: int | None = None
        self.after_offside_time = 0

    def kick_taken(self, slot: int, accel_r: float) -> None:
        self._set_mark(slot, accel_r)

    def tackle_taken(self, slot: int, accel_r: float, foul: bool) -> None:
        self._set_mark(slot, accel_r)

    def failed_kick_taken(self, slot: int) -> None:
        self._intentional(slot)

    def failed_tackle_taken(self, slot: int, foul: bool) -> None:
        self._intentional(slot)

    def ball_touched(self, slot: int) -> None:
        self._set_mark(slot, 0.0)

    def _intentional(self, slot: int) -> None:
        if not self.sp.use_offside:
            return
        area2 = float(self.sp.offside_active_area_size) ** 2
        bx, by = self.ref.ball()
        for s, p in list(self.candidates):
            px, py = self.ref.pos(s)
            if s == slot and (px - bx) ** 2 + (py - by) ** 2 < area2:
                self.offside_pos = p
                self._call()

    def analyse(self) -> None:
        if not self.sp.use_offside or is_penalty_shoot_out(self.mode):
            return
        pm = self.mode
        if pm in ("before_kick_off", "kick_off_l", "kick_off_r"):
            if self.sp.forbid_kick_off_offside:
                self.ref.place_players_in_their_field()
            return
        if pm in ("offside_l", "offside_r"):
            self.after_offside_time += 1
            fault = LEFT if pm == "offside_l" else RIGHT
            if self.after_offside_time > AFTER_WAIT - CLEAR_PLAYER_TIME:
                self.ref.clear_players_from_ball(fault)
            self._check_after()
            if self.after_offside_time > AFTER_WAIT:
                self.ref.change_play_mode(mode_of("free_kick", 1 - fault))
            return
        if pm != "play_on":
            self.candidates.clear()

    def play_mode_change(self, mode: str) -> None:
        if mode != "play_on":
            self.candidates.clear()

    def _set_mark(self, slot: int, accel_r: float) -> None:
        if not self.sp.use_offside:
            return
        w = self.ref.world
        if self.last_kick_time == w.time and self.last_kick_stoppage_time == w.stoppage_time:
            self.last_kicker_side = None
            self.candidates.clear()
            return
        if self.last_kick_time != w.time:
            self.last_kick_accel_r = 0.0
        self.last_kick_time = w.time
        self.last_kick_stoppage_time = w.stoppage_time
        if self.last_kick_accel_r < accel_r:
            self.last_kicker_side = side(slot)
            self.last_kick_accel_r = accel_r
        for s, p in self.candidates:
            if s == slot:
                self.offside_pos = p
                self._call()
                return
        self.candidates.clear()
        if self.mode in ("goal_kick_l", "goal_kick_r", "kick_in_l", "kick_in_r",
                         "corner_kick_l", "corner_kick_r"):
            return
        ref = self.ref
        me = side(slot)
        sgn = 1.0 if me == LEFT else -1.0
        first = second = 0.0
        # the second-last opponent (compared as sgn * x so one loop serves both sides)
        for s in ref.enabled_slots():
            if side(s) != me:
                x = sgn * ref.pos(s)[0]
                if x > second:
                    second = x
                    if second > first:
                        first, second = second, first
        bx = sgn * ref.ball()[0]
        line = second if second > bx else bx
        for s in ref.enabled_slots():
            p = ref.pos(s)
            if side(s) == me and sgn * p[0] > line and s != slot:
                self.candidates.append((s, (sgn * line, p[1])))

    def _call(self) -> None:
        if is_penalty_shoot_out(self.mode) or self.last_kicker_side is None:
            return
        m = float(self.sp.ckick_margin)
        pt = RArea.centred(0.0, 0.0, PITCH_LENGTH - 2.0 * m, PITCH_WIDTH - 2.0 * m)
        g_l = RArea.centred(-PITCH_LENGTH / 2.0 + GOAL_AREA_LENGTH / 2.0, 0.0,
                            GOAL_AREA_LENGTH, GOAL_AREA_WIDTH)
        g_r = RArea.centred(PITCH_LENGTH / 2.0 - GOAL_AREA_LENGTH / 2.0, 0.0,
                            GOAL_AREA_LENGTH, GOAL_AREA_WIDTH)
        op = self.offside_pos
        if op[0] > PITCH_LENGTH / 2.0 or g_r.contains(op):
            pos = (PITCH_LENGTH / 2.0 - GOAL_AREA_LENGTH,
                   (1 if op[1] > 0 else -1) * GOAL_AREA_WIDTH / 2.0)
        elif op[0] < -PITCH_LENGTH / 2.0 or g_l.contains(op):
            pos = (-PITCH_LENGTH / 2.0 + GOAL_AREA_LENGTH,
                   (1 if op[1] > 0 else -1) * GOAL_AREA_WIDTH / 2.0)
        elif not pt.contains(op):
            pos = pt.nearest_edge(op)
        else:
            pos = op
        ks = self.last_kicker_side
        self.ref.place_ball(mode_of("offside", ks), 1 - ks, pos)
        self.ref.clear_ball_catcher()
        self.candidates.clear()
        self.ref.place_players_in_field()
        self.after_offside_time = 0

    def _check_after(self) -> None:
        """OffsideRef::checkPlayerAfterOffside: the offside team behind the offside line."""
        ref = self.ref
        ox = self.offside_pos[0]
        if self.mode == "offside_r":
            fld = RArea.centred(PITCH_LENGTH / 4 + ox / 2, 0.0, PITCH_LENGTH / 2 - ox, PITCH_WIDTH)
            offside_side, shift = RIGHT, float(self.sp.offside_kick_margin)
        else:
            fld = RArea.centred(-PITCH_LENGTH / 4 + ox / 2, 0.0, PITCH_LENGTH / 2 + ox, PITCH_WIDTH)
            offside_side, shift = LEFT, -float(self.sp.offside_kick_margin)
        for s in ref.enabled_slots():
            if side(s) != offside_side:
                continue
            if circle_contains(self.offside_pos, 2.5, ref.pos(s)):
                ref.move_player_to(s, circle_nearest_edge(self.offside_pos, 2.5, ref.pos(s)))
            if not fld.contains(ref.pos(s)):
                x, y = fld.nearest_v_edge(ref.pos(s))
                ref.move_player_to(s, (x + shift, y))
