"""The world state of one simulated match, held as numpy arrays.

rcssserver keeps one C++ object per player; we keep one array per quantity, indexed by a FIXED
player slot, so that physics, vision and sensors can work on all 22 players at once:

    slot = side_index * 11 + (unum - 1)      side_index 0 = left (``l``), 1 = right (``r``)

A slot exists whether or not a client is connected; ``active[slot]`` says whether the player
takes part (rcssserver's ``isEnabled()``).  Units follow rcssserver's protocol, not its internals:
positions in metres, velocities in metres per cycle, angles in DEGREES (``body`` is the committed
body direction in (-180, 180], ``neck`` the committed neck angle relative to the body).  The field
names are rcssserver's where it has one, and other modules (sensors, endpoints, referee, monitor)
read them by name, so they are stable.

Fields that are per-cycle flags follow rcssserver's life cycle:

* ``collide_ball/collide_player/collide_post`` are set by the physics and must be cleared by
  whoever sends ``sense_body`` (rcssserver resets them right after sending it), see
  :func:`reset_collision_flags`.
* ``state`` is rcssserver's per-player state bitmask (``STAND``, ``KICK``, ``TACKLE``, ...; the
  monitor and game log show it); the physics sets command bits during a step and clears the
  transient ones at the end of it, like ``Player::resetState``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from server.physics.params_view import NUM_SLOTS, TEAM_SIZE, PhysicsParams

LEFT = 0
RIGHT = 1

# rcssserver's Side values (LEFT = 1, RIGHT = -1), per slot: used as ``x * side``.
SIDE_SIGN = np.concatenate([np.ones(TEAM_SIZE), -np.ones(TEAM_SIZE)])
SLOT_SIDE = np.concatenate([np.zeros(TEAM_SIZE, dtype=np.int64), np.ones(TEAM_SIZE, dtype=np.int64)])
SLOT_UNUM = np.concatenate([np.arange(1, TEAM_SIZE + 1)] * 2)

# view width / quality codes (rcss::pcom::VIEW_WIDTH, VIEW_QUALITY)
VIEW_NARROW = 0
VIEW_NORMAL = 1
VIEW_WIDE = 2
VIEW_WIDTH_NAMES = ("narrow", "normal", "wide")
VIEW_LOW = 0
VIEW_HIGH = 1
VIEW_QUALITY_NAMES = ("low", "high")

# cards
CARD_NONE = 0
CARD_YELLOW = 1
CARD_RED = 2

# rcssserver's PlayerState bits (types.h)
DISABLE = 0x00000000
STAND = 0x00000001
KICK = 0x00000002
KICK_FAULT = 0x00000004
GOALIE = 0x00000008
CATCH = 0x00000010
CATCH_FAULT = 0x00000020
BALL_TO_PLAYER = 0x00000040
PLAYER_TO_BALL = 0x00000080
DISCARD = 0x00000100
LOST = 0x00000200
BALL_COLLIDE = 0x00000400
PLAYER_COLLIDE = 0x00000800
TACKLE = 0x00001000
TACKLE_FAULT = 0x00002000
BACK_PASS = 0x00004000
FREE_KICK_FAULT = 0x00008000
POST_COLLIDE = 0x00010000
FOUL_CHARGED = 0x00020000
YELLOW_CARD = 0x00040000
RED_CARD = 0x00080000
ILLEGAL_DEFENSE = 0x00100000

# field geometry constants of rcssserver (ServerParam statics, not in server_param messages)
PITCH_LENGTH = 105.0
PITCH_WIDTH = 68.0
GOAL_DEPTH = 2.44
GOAL_POST_RADIUS = 0.06
WIND_WEIGHT = 10000.0


def slot_of(side: int, unum: int) -> int:
    """Slot of player ``unum`` (1..11) of side ``side`` (LEFT=0 / RIGHT=1)."""
    if not 1 <= unum <= TEAM_SIZE or side not in (LEFT, RIGHT):
        raise ValueError(f"no slot for side={side} unum={unum}")
    return side * TEAM_SIZE + unum - 1


def side_unum(slot: int) -> tuple[int, int]:
    """Inverse of :func:`slot_of`."""
    return slot // TEAM_SIZE, slot % TEAM_SIZE + 1


def home_position(slot: int) -> tuple[float, float]:
    """Where rcssserver puts a new or disconnected player: (-3 unum side, -PITCH_WIDTH/2 - 3)."""
    _, unum = side_unum(slot)
    return -(unum * 3.0 * SIDE_SIGN[slot]), -PITCH_WIDTH / 2.0 - 3.0


def _f(n: int = NUM_SLOTS) -> np.ndarray:
    return np.zeros(n, dtype=np.float64)


def _i(n: int = NUM_SLOTS) -> np.ndarray:
    return np.zeros(n, dtype=np.int64)


def _b(n: int = NUM_SLOTS) -> np.ndarray:
    return np.zeros(n, dtype=bool)


@dataclass
class World:
    """All mutable state of a match.  Arrays are indexed by slot (see module docstring)."""

    # --- players: presence and type
    active: np.ndarray = field(default_factory=_b)
    goalie: np.ndarray = field(default_factory=_b)
    ptype: np.ndarray = field(default_factory=_i)
    # protocol version of each player's client (the tackle model differs before v12)
    version: np.ndarray = field(default_factory=lambda: np.full(NUM_SLOTS, 19.0))
    # --- players: kinematics (m, m/cycle, deg)
    pos: np.ndarray = field(default_factory=lambda: np.zeros((NUM_SLOTS, 2)))
    vel: np.ndarray = field(default_factory=lambda: np.zeros((NUM_SLOTS, 2)))
    accel: np.ndarray = field(default_factory=lambda: np.zeros((NUM_SLOTS, 2)))
    body: np.ndarray = field(default_factory=_f)
    neck: np.ndarray = field(default_factory=_f)
    # rcssserver's uncommitted M_angle_body / M_angle_neck: a turn, turn_neck or catch sets
    # these, and the movement step commits them into body / neck.  Whoever sets ``body``
    # directly must set ``body_next`` too (move_player does).
    body_next: np.ndarray = field(default_factory=_f)
    neck_next: np.ndarray = field(default_factory=_f)
    # --- players: stamina model (v13 capacity model)
    stamina: np.ndarray = field(default_factory=_f)
    effort: np.ndarray = field(default_factory=_f)
    recovery: np.ndarray = field(default_factory=_f)
    capacity: np.ndarray = field(default_factory=_f)
    consumed_stamina: np.ndarray = field(default_factory=_f)
    # --- players: command counters as sense_body prints them
    kick_count: np.ndarray = field(default_factory=_i)
    dash_count: np.ndarray = field(default_factory=_i)
    turn_count: np.ndarray = field(default_factory=_i)
    say_count: np.ndarray = field(default_factory=_i)
    turn_neck_count: np.ndarray = field(default_factory=_i)
    catch_count: np.ndarray = field(default_factory=_i)
    move_count: np.ndarray = field(default_factory=_i)
    change_view_count: np.ndarray = field(default_factory=_i)
    change_focus_count: np.ndarray = field(default_factory=_i)
    tackle_count: np.ndarray = field(default_factory=_i)
    # --- players: view (codes VIEW_*); synch_see: the client asked (synch_see) (v18+ default)
    synch_see: np.ndarray = field(default_factory=_b)
    view_width: np.ndarray = field(default_factory=lambda: np.full(NUM_SLOTS, VIEW_NORMAL))
    view_quality: np.ndarray = field(default_factory=lambda: np.full(NUM_SLOTS, VIEW_HIGH))
    # --- players: arm (pointto).  arm_timer counts cycles since pointing started (rcssserver's
    # Arm::M_timer, starts at point_to_duration = not pointing); arm_dest is the absolute point.
    arm_timer: np.ndarray = field(default_factory=_i)
    arm_dest: np.ndarray = field(default_factory=lambda: np.zeros((NUM_SLOTS, 2)))
    arm_count: np.ndarray = field(default_factory=_i)
    # --- players: attention (attentionto) and v18 focus point (change_focus)
    focus_target: np.ndarray = field(default_factory=lambda: np.full(NUM_SLOTS, -1))
    focus_count: np.ndarray = field(default_factory=_i)
    focus_dist: np.ndarray = field(default_factory=_f)
    focus_dir: np.ndarray = field(default_factory=_f)  # deg, relative to the neck
    # --- players: cycles left of multi-cycle actions (rcssserver's M_*_cycles)
    kick_cycles: np.ndarray = field(default_factory=_i)
    dash_cycles: np.ndarray = field(default_factory=_i)
    tackle_cycles: np.ndarray = field(default_factory=_i)  # sense_body (tackle (expires N))
    foul_cycles: np.ndarray = field(default_factory=_i)  # sense_body (foul (charged N))
    foul_count: np.ndarray = field(default_factory=_i)
    card: np.ndarray = field(default_factory=_i)  # CARD_*
    # --- players: goalie
    catch_ban: np.ndarray = field(default_factory=_i)
    goalie_moves_since_catch: np.ndarray = field(default_factory=_i)
    # --- players: collision flags for the next sense_body
    collide_ball: np.ndarray = field(default_factory=_b)
    collide_player: np.ndarray = field(default_factory=_b)
    collide_post: np.ndarray = field(default_factory=_b)
    # --- players: hear capacity (hear_max / hear_inc / hear_decay)
    hear_capacity_teammate: np.ndarray = field(default_factory=_i)
    hear_capacity_opponent: np.ndarray = field(default_factory=_i)
    # --- players: rcssserver state bitmask (STAND, KICK, ...)
    state: np.ndarray = field(default_factory=_i)
    # the state bits as they were when the step ended, before the transient ones were cleared:
    # what rcssserver's monitor and game log show for that cycle
    shown_state: np.ndarray = field(default_factory=_i)
    # --- ball
    ball_pos: np.ndarray = field(default_factory=lambda: np.zeros(2))
    ball_vel: np.ndarray = field(default_factory=lambda: np.zeros(2))
    ball_accel: np.ndarray = field(default_factory=lambda: np.zeros(2))
    ball_catcher: int = -1  # slot of the goalie holding the ball, -1 none
    # --- weather (Weather::init): wind vector and wind randomness
    wind_vector: np.ndarray = field(default_factory=lambda: np.zeros(2))
    wind_rand: float = 0.0
    # --- game
    time: int = 0
    stoppage_time: int = 0
    play_mode: str = "before_kick_off"
    team_names: list[str | None] = field(default_factory=lambda: [None, None])
    score: np.ndarray = field(default_factory=lambda: np.zeros(2, dtype=np.int64))
    # events of the last step / trainer action, for the referee and logs (see physics.step)
    events: list[tuple[Any, ...]] = field(default_factory=list)
    # the parameters the physics uses when a call passes none (set by new_world); shared, not
    # copied, by copy()
    params: Any = None

    def copy(self) -> World:
        """A deep copy (arrays copied), e.g. to keep the state before a step."""
        kw = {}
        for name in self.__dataclass_fields__:
            v = getattr(self, name)
            if isinstance(v, np.ndarray):
                kw[name] = v.copy()
            elif isinstance(v, list) and name != "params":
                kw[name] = list(v)
            else:
                kw[name] = v
        return World(**kw)

    @property
    def side_sign(self) -> np.ndarray:
        """rcssserver Side per slot: +1 left, -1 right."""
        return SIDE_SIGN


def new_world(sp: Any, player_types: list[Any] | None = None) -> World:
    """A world before kick-off with no player enabled, every slot at its home position and
    every player's stamina, effort and capacity as rcssserver's Player constructor sets them
    (``recoverAll`` with player type 0)."""
    w = World()
    if player_types is not None:
        w.params = PhysicsParams(sp, player_types)
    for s in range(NUM_SLOTS):
        w.pos[s] = home_position(s)
    w.body[:] = 0.0
    w.arm_timer[:] = int(sp.point_to_duration)
    w.view_width[:] = VIEW_NORMAL
    w.view_quality[:] = VIEW_HIGH
    w.stamina[:] = sp.stamina_max
    w.recovery[:] = 1.0
    w.effort[:] = player_types[0].effort_max if player_types else sp.effort_init
    w.capacity[:] = sp.stamina_capacity
    w.hear_capacity_teammate[:] = int(sp.hear_max)
    w.hear_capacity_opponent[:] = int(sp.hear_max)
    return w


def enable_player(world: World, slot: int, sp: Any, player_types: list[Any], ptype: int = 0,
                  goalie: bool = False) -> None:
    """Bring a player in, as rcssserver's ``Player::init``: enabled, standing, facing the
    opponent goal (body 0 for left, 180 for right), stamina fully recovered."""
    world.active[slot] = True
    world.goalie[slot] = goalie
    world.ptype[slot] = ptype
    world.state[slot] = STAND | (GOALIE if goalie else 0)
    # rcssserver sets only the committed angle (SideDirection); M_angle_body stays 0, so a right
    # player that neither turns nor is moved faces 0 after the next step.
    world.body[slot] = 0.0 if SLOT_SIDE[slot] == LEFT else 180.0
    world.body_next[slot] = 0.0
    world.neck[slot] = 0.0
    world.neck_next[slot] = 0.0
    world.catch_ban[slot] = 0
    world.goalie_moves_since_catch[slot] = 0
    recover_player(world, slot, sp, player_types)


def disable_player(world: World, slot: int) -> None:
    """A player leaves (``Player::disable``): back to its home position at rest; cards stay."""
    world.active[slot] = False
    if world.ball_catcher == slot:
        world.ball_catcher = -1
    world.state[slot] = world.state[slot] & (YELLOW_CARD | RED_CARD)
    world.pos[slot] = home_position(slot)
    world.vel[slot] = 0.0
    world.accel[slot] = 0.0


def recover_player(world: World, slot: int | np.ndarray, sp: Any, player_types: list[Any]) -> None:
    """rcssserver's ``Player::recoverAll`` for one slot (or an index array)."""
    idx = np.atleast_1d(slot)
    world.stamina[idx] = sp.stamina_max
    world.recovery[idx] = 1.0
    world.effort[idx] = [player_types[t].effort_max for t in world.ptype[idx]]
    world.capacity[idx] = sp.stamina_capacity
    world.consumed_stamina[idx] = 0.0
    world.hear_capacity_teammate[idx] = int(sp.hear_max)
    world.hear_capacity_opponent[idx] = int(sp.hear_max)


def reset_collision_flags(world: World, slots: np.ndarray | slice | None = None) -> None:
    """Clear the sense_body collision flags (rcssserver does it right after sending sense_body)."""
    s = slice(None) if slots is None else slots
    world.collide_ball[s] = False
    world.collide_player[s] = False
    world.collide_post[s] = False
