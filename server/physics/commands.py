"""The player commands of one cycle, as per-slot arrays, for :func:`server.physics.step.step`.

rcssserver executes a player's commands as their datagrams arrive during the think phase; we
collect them per slot and execute them at the start of the step, in arrival order.  A body
command is the first of dash/turn/kick/tackle/catch/move the player sent this cycle (rcssserver
ignores the others: ``M_command_done``); turn_neck, change_view, say, pointto, attentionto and
change_focus are separate fields because rcssserver lets them go with any body command.

Build one with the methods (``cmds.dash(slot, 100, 0)``, ``cmds.turn_neck(slot, 30)`` ...) or
:meth:`Commands.from_dict`; arguments are the numbers the client sent (degrees, rcssserver's
power units), unclamped: the physics clamps them as rcssserver does.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field

import numpy as np

from server.physics.world import NUM_SLOTS, VIEW_HIGH, VIEW_LOW, VIEW_NARROW, VIEW_NORMAL, VIEW_WIDE

# body command kinds
NONE = 0
DASH = 1
TURN = 2
KICK = 3
TACKLE = 4
CATCH = 5
MOVE = 6
BODY_KINDS = {"dash": DASH, "turn": TURN, "kick": KICK, "tackle": TACKLE, "catch": CATCH,
              "move": MOVE}

# what each leg (Player::M_left_leg / M_right_leg, index 0 left, 1 right) was told this cycle:
# LEG_DASH by a one-power dash (which rcssserver drops when the player is busy with a tackle, a
# foul charge or a long kick), LEG_BIPED by ``(dash (l P D) (r P D))`` (which goes straight to
# the leg, busy or not, after a kick or a catch too), LEG_OTHER by a turn, move or tackle.
LEG_NONE = 0
LEG_DASH = 1
LEG_BIPED = 2
LEG_OTHER = 3

# pointto / attentionto markers
POINT_NONE = -1
POINT_OFF = 0
POINT_ON = 1
ATTENTION_NONE = -2
ATTENTION_OFF = -1

_WIDTHS = {"narrow": VIEW_NARROW, "normal": VIEW_NORMAL, "wide": VIEW_WIDE}
_QUALITIES = {"low": VIEW_LOW, "high": VIEW_HIGH}


def _nan() -> np.ndarray:
    return np.full(NUM_SLOTS, np.nan)


@dataclass
class Commands:
    """Per-slot commands of one think phase.

    ``kind[s]`` is the body command (NONE, DASH, TURN, KICK, TACKLE, CATCH, MOVE) with its
    arguments in ``arg1``/``arg2``: dash (power, dir), turn (moment, -), kick (power, dir),
    tackle (power_or_angle, -) with ``foul``, catch (dir, -), move (x, y).
    ``turn_neck_moment`` is NaN when no turn_neck was sent; ``view_width`` is -1 when no
    change_view was sent (``view_quality`` -1 when the command had no quality); ``say`` counts
    accepted say messages; ``point`` is POINT_NONE/OFF/ON with ``point_dist``/``point_dir``;
    ``attention`` is ATTENTION_NONE, ATTENTION_OFF or the target slot; ``focus_moment_dist`` /
    ``focus_moment_dir`` are NaN when no change_focus was sent.  ``order`` is the arrival order
    of the slots (earlier first); None means the step shuffles it, as rcssserver's shuffled
    serving of clients does.
    """

    kind: np.ndarray = field(default_factory=lambda: np.zeros(NUM_SLOTS, dtype=np.int64))
    arg1: np.ndarray = field(default_factory=lambda: np.zeros(NUM_SLOTS))
    arg2: np.ndarray = field(default_factory=lambda: np.zeros(NUM_SLOTS))
    foul: np.ndarray = field(default_factory=lambda: np.zeros(NUM_SLOTS, dtype=bool))
    turn_neck_moment: np.ndarray = field(default_factory=_nan)
    view_width: np.ndarray = field(default_factory=lambda: np.full(NUM_SLOTS, -1))
    view_quality: np.ndarray = field(default_factory=lambda: np.full(NUM_SLOTS, -1))
    say: np.ndarray = field(default_factory=lambda: np.zeros(NUM_SLOTS, dtype=np.int64))
    point: np.ndarray = field(default_factory=lambda: np.full(NUM_SLOTS, POINT_NONE))
    point_dist: np.ndarray = field(default_factory=lambda: np.zeros(NUM_SLOTS))
    point_dir: np.ndarray = field(default_factory=lambda: np.zeros(NUM_SLOTS))
    attention: np.ndarray = field(default_factory=lambda: np.full(NUM_SLOTS, ATTENTION_NONE))
    focus_moment_dist: np.ndarray = field(default_factory=_nan)
    focus_moment_dir: np.ndarray = field(default_factory=_nan)
    leg_kind: np.ndarray = field(default_factory=lambda: np.zeros((2, NUM_SLOTS), dtype=np.int64))
    leg_power: np.ndarray = field(default_factory=lambda: np.zeros((2, NUM_SLOTS)))
    leg_dir: np.ndarray = field(default_factory=lambda: np.zeros((2, NUM_SLOTS)))
    order: list[int] | None = None

    # --- body commands: the first one of a cycle counts
    def _body(self, slot: int, kind: int, a1: float, a2: float = 0.0, foul: bool = False) -> bool:
        if self.kind[slot] != NONE:
            return False
        self.kind[slot] = kind
        self.arg1[slot] = a1
        self.arg2[slot] = a2
        self.foul[slot] = foul
        if kind in (DASH, TURN, MOVE, TACKLE):
            for leg in (0, 1):
                self._leg(slot, leg, LEG_DASH if kind == DASH else LEG_OTHER, a1, a2)
        return True

    def _leg(self, slot: int, leg: int, kind: int, power: float, direction: float) -> bool:
        """``Leg::dash`` / ``turn`` / ...: the first command a leg gets in a cycle is its."""
        if self.leg_kind[leg, slot] != LEG_NONE:
            return False
        self.leg_kind[leg, slot] = kind
        if kind in (LEG_DASH, LEG_BIPED):
            self.leg_power[leg, slot] = power
            self.leg_dir[leg, slot] = direction
        return True

    def dash(self, slot: int, power: float, direction: float = 0.0) -> bool:
        return self._body(slot, DASH, power, direction)

    def dash_legs(self, slot: int, left: tuple[float, float] | None,
                  right: tuple[float, float] | None) -> None:
        """``(dash (l POWER DIR) (r POWER DIR))`` (either leg may be missing): each leg takes
        its part unless it already has a command this cycle; later body commands of the cycle
        are then ignored (``Player::dashLeftLeg`` sets ``M_command_done``)."""
        for leg, arg in ((0, left), (1, right)):
            if arg is not None and self._leg(slot, leg, LEG_BIPED, arg[0], arg[1]) \
                    and self.kind[slot] == NONE:
                self.kind[slot] = DASH
                self.arg1[slot] = np.nan  # no one-power dash: apply_dash reads the legs
                self.arg2[slot] = np.nan

    def turn(self, slot: int, moment: float) -> bool:
        return self._body(slot, TURN, moment)

    def kick(self, slot: int, power: float, direction: float) -> bool:
        return self._body(slot, KICK, power, direction)

    def tackle(self, slot: int, power_or_angle: float, foul: bool = False) -> bool:
        return self._body(slot, TACKLE, power_or_angle, 0.0, foul)

    def catch(self, slot: int, direction: float) -> bool:
        return self._body(slot, CATCH, direction)

    def move(self, slot: int, x: float, y: float) -> bool:
        return self._body(slot, MOVE, x, y)

    # --- other commands
    def turn_neck(self, slot: int, moment: float) -> None:
        if np.isnan(self.turn_neck_moment[slot]):
            self.turn_neck_moment[slot] = moment

    def change_view(self, slot: int, width: str, quality: str | None = None) -> None:
        self.view_width[slot] = _WIDTHS[width]
        self.view_quality[slot] = -1 if quality is None else _QUALITIES[quality]

    def add_say(self, slot: int) -> None:
        self.say[slot] += 1

    def pointto(self, slot: int, dist: float | None, direction: float = 0.0) -> None:
        """``dist=None`` is ``(pointto off)``."""
        self.point[slot] = POINT_OFF if dist is None else POINT_ON
        self.point_dist[slot] = 0.0 if dist is None else dist
        self.point_dir[slot] = direction

    def attentionto(self, slot: int, target_slot: int | None) -> None:
        """``target_slot=None`` is ``(attentionto off)``."""
        self.attention[slot] = ATTENTION_OFF if target_slot is None else target_slot

    def change_focus(self, slot: int, moment_dist: float, moment_dir: float) -> None:
        self.focus_moment_dist[slot] = moment_dist
        self.focus_moment_dir[slot] = moment_dir

    def any(self) -> bool:
        return bool((self.kind != NONE).any())

    @classmethod
    def blank(cls) -> Commands:
        """A cycle with no command yet, as ``Commands()`` is, built from three array copies.

        Why: the stadium starts one every cycle, and the dataclass's 17 default factories
        (``np.zeros`` / ``np.full`` each) cost more than the rest of an idle step's Python.
        The fields are rows of three blocks here; no code relies on them being separate
        allocations (a field that is reassigned simply stops being a row).
        """
        c = cls.__new__(cls)
        i = _BLANK_INT.copy()
        f = _BLANK_FLOAT.copy()
        foul = np.zeros(NUM_SLOTS, dtype=bool)
        c._blocks = (i, f, foul)
        c._views = (*i[:6], i[6:8], *f[:7], f[7:9], f[9:11], foul)
        c._bind()
        return c

    def _bind(self) -> None:
        (self.kind, self.view_width, self.view_quality, self.say, self.point, self.attention,
         self.leg_kind, self.arg1, self.arg2, self.turn_neck_moment, self.point_dist,
         self.point_dir, self.focus_moment_dist, self.focus_moment_dir, self.leg_power,
         self.leg_dir, self.foul) = self._views
        self.order = None

    def reset(self) -> Commands:
        """This object blanked again in place (as :meth:`blank` builds a new one), or a new
        blank one if it was not built by :meth:`blank`. Why: the stadium alternates two
        objects, and refilling three blocks costs less than allocating and slicing them
        afresh every cycle."""
        blocks = getattr(self, "_blocks", None)
        if blocks is None:
            return Commands.blank()
        i, f, foul = blocks
        i[:] = _BLANK_INT
        f[:] = _BLANK_FLOAT
        foul[:] = False
        self._bind()  # a field a caller reassigned is a row of the blocks again
        return self

    @classmethod
    def from_dict(cls, per_slot: Mapping[int, Iterable[tuple]],
                  order: list[int] | None = None) -> Commands:
        """``{slot: [("dash", 100, 0), ("turn_neck", 30), ("change_view", "narrow"), ...]}``:
        commands of each slot in the order sent."""
        c = cls(order=order)
        for slot, cmds in per_slot.items():
            for cmd in cmds:
                name, args = cmd[0], cmd[1:]
                if name in BODY_KINDS:
                    getattr(c, name)(slot, *args)
                elif name == "say":
                    c.add_say(slot)
                else:
                    getattr(c, name)(slot, *args)
        return c


def _blank_blocks() -> tuple[np.ndarray, np.ndarray]:
    d = Commands()
    ints = np.stack([d.kind, d.view_width, d.view_quality, d.say, d.point, d.attention,
                     *d.leg_kind]).astype(np.int64)
    floats = np.stack([d.arg1, d.arg2, d.turn_neck_moment, d.point_dist, d.point_dir,
                       d.focus_moment_dist, d.focus_moment_dir, *d.leg_power, *d.leg_dir])
    return ints, floats


_BLANK_INT, _BLANK_FLOAT = _blank_blocks()
