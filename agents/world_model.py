"""What a player believes about the field, built only from its own sensor messages.

Why this shape: the learners of the thesis reason in two frames. Their states are *relative*
readings from the latest ``see`` (which slice of the view cone the ball, teammate and opponent
fall in, or "not seen"), while the meta-actions need *absolute* positions (run to a point
between the ball and the goal, kick towards the teammate). So the model keeps both: the latest
relative reading of every object, and a global estimate with the time it was last seen.

Self-localisation: every flag of a ``see`` has a known global position (``agents.landmarks``).
The head direction and position are the 2-D rigid fit (a closed-form Procrustes/Kabsch fit)
of the seen flags' relative Cartesian points onto their global points, weighting near flags
more (quantisation error grows with distance). Between ``see`` messages the model dead-reckons
from ``sense_body`` speed and from the last commands (a ``turn`` changes the body angle by
``moment / (1 + inertia_moment * speed)``, as the server computes it).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from agents.landmarks import FLAGS, GOAL_HALF_WIDTH, PITCH_HALF_LENGTH
from agents.sensors import Hear, See, SeenObject, SenseBody

__all__ = ["WorldModel", "ObjectState", "PlayerState", "norm_angle"]

#: rcssserver defaults for a player of type 0, used until ``server_param`` arrives.
DEFAULT_PARAMS: dict[str, float] = {
    "ball_decay": 0.94,
    "ball_size": 0.085,
    "ball_speed_max": 3.0,
    "ball_accel_max": 2.7,
    "player_size": 0.3,
    "player_decay": 0.4,
    "kickable_margin": 0.7,
    "kick_power_rate": 0.027,
    "dash_power_rate": 0.006,
    "inertia_moment": 5.0,
    "player_speed_max": 1.05,
    "maxpower": 100.0,
    "minpower": -100.0,
    "maxmoment": 180.0,
    "minmoment": -180.0,
    "visible_angle": 90.0,
    "catchable_area_l": 1.2,
    "catchable_area_w": 1.0,
    "catch_ban_cycle": 5,
    "goal_width": 14.02,
    "stamina_max": 8000.0,
}


#: Referee words that are play modes (rcssserver's PLAYMODE_STRINGS); other referee words
#: (``goalie_catch_ball_r``, ``yellow_card_l_5``, ...) are events and leave the mode alone.
PLAY_MODES = frozenset(
    "before_kick_off time_over play_on kick_off_l kick_off_r kick_in_l kick_in_r free_kick_l "
    "free_kick_r corner_kick_l corner_kick_r goal_kick_l goal_kick_r goal_l goal_r drop_ball "
    "offside_l offside_r penalty_kick_l penalty_kick_r first_half_over pause human_judge "
    "foul_charge_l foul_charge_r foul_push_l foul_push_r foul_multiple_attack_l "
    "foul_multiple_attack_r foul_ballout_l foul_ballout_r back_pass_l back_pass_r "
    "free_kick_fault_l free_kick_fault_r catch_fault_l catch_fault_r indirect_free_kick_l "
    "indirect_free_kick_r penalty_setup_l penalty_setup_r penalty_ready_l penalty_ready_r "
    "penalty_taken_l penalty_taken_r penalty_miss_l penalty_miss_r penalty_score_l "
    "penalty_score_r".split()
)


def norm_angle(a: float) -> float:
    """Degrees into (-180, 180]."""
    a = math.fmod(a, 360.0)
    if a > 180.0:
        a -= 360.0
    elif a <= -180.0:
        a += 360.0
    return a


@dataclass(slots=True)
class ObjectState:
    """Global estimate of a moving object plus its latest relative reading."""

    x: float = 0.0
    y: float = 0.0
    vx: float = 0.0
    vy: float = 0.0
    seen_time: int = -1
    rel_dist: float | None = None
    rel_dir: float | None = None

    def age(self, now: int) -> int:
        """Cycles since last seen (a large number if never)."""
        return now - self.seen_time if self.seen_time >= 0 else 10**6


@dataclass(slots=True)
class PlayerState(ObjectState):
    """Another player: ``mate`` is True/False/None (team unknown when too far)."""

    unum: int | None = None
    mate: bool | None = None
    goalie: bool = False
    body: float | None = None


@dataclass
class WorldModel:
    """Beliefs of one player. Feed it every parsed message; read positions and ages."""

    team: str = "Attackers"
    side: str = "l"
    unum: int = 0
    is_goalie: bool = False
    params: dict[str, float] = field(default_factory=lambda: dict(DEFAULT_PARAMS))
    time: int = 0
    play_mode: str = "before_kick_off"
    x: float = 0.0
    y: float = 0.0
    vx: float = 0.0
    vy: float = 0.0
    body: float = 0.0
    head_angle: float = 0.0  # neck angle relative to the body
    localised_time: int = -1
    stamina: float = 8000.0
    view_width: str = "normal"
    #: protocol >= 18 in synch mode: one see per cycle phase, wider cones (rcssserver's
    #: synch_see: narrow 60, normal 120, wide 180 degrees instead of 45 / 90 / 180).
    synch_see: bool = False
    ball: ObjectState = field(default_factory=ObjectState)
    players: list[PlayerState] = field(default_factory=list)
    last_see: See | None = None
    last_see_time: int = -1
    heard: list[Hear] = field(default_factory=list)
    collisions: list[str] = field(default_factory=list)
    #: (time sent, body rotation) of recent turns, re-applied after a localisation from an
    #: older ``see`` (v<18 sends ``see`` on its own 150 ms schedule, often after ``think``).
    turns: list[tuple[int, float]] = field(default_factory=list)
    #: neck angle by sense_body time, to split a fitted head direction into body + neck.
    necks: dict[int, float] = field(default_factory=dict)
    _origin: tuple[float, float, float] = (0.0, 0.0, 0.0)

    # ---------------------------------------------------------------- derived values
    @property
    def head(self) -> float:
        """Global direction of the head (body + neck)."""
        return norm_angle(self.body + self.head_angle)

    def view_cone(self) -> float:
        """Full width of the view cone in degrees for the current view width and see mode."""
        base = float(self.params.get("visible_angle", 90.0))
        k = {"narrow": 0, "normal": 1, "wide": 2}.get(self.view_width, 1)
        if self.synch_see:
            return base * (2.0, 4.0, 6.0)[k] / 3.0
        return base * (0.5, 1.0, 2.0)[k]

    @property
    def kickable_area(self) -> float:
        p = self.params
        return float(p["player_size"] + p["kickable_margin"] + p["ball_size"])

    @property
    def speed(self) -> float:
        return math.hypot(self.vx, self.vy)

    def ball_dist(self) -> float:
        return math.hypot(self.ball.x - self.x, self.ball.y - self.y)

    def ball_kickable(self) -> bool:
        """Kickable by the freshest reading: the latest ``see`` distance if it is from now."""
        b = self.ball
        if b.seen_time == self.time and b.rel_dist is not None:
            return b.rel_dist <= self.kickable_area
        return b.age(self.time) <= 3 and self.ball_dist() <= self.kickable_area

    def dir_to(self, x: float, y: float) -> float:
        """Direction of a global point relative to the body (degrees)."""
        return norm_angle(math.degrees(math.atan2(y - self.y, x - self.x)) - self.body)

    def dist_to(self, x: float, y: float) -> float:
        return math.hypot(x - self.x, y - self.y)

    def attack_goal(self) -> tuple[float, float]:
        """Centre of the goal this player attacks (global frame)."""
        return (PITCH_HALF_LENGTH, 0.0) if self.side == "l" else (-PITCH_HALF_LENGTH, 0.0)

    def own_goal(self) -> tuple[float, float]:
        gx, gy = self.attack_goal()
        return (-gx, gy)

    def goal_half_width(self) -> float:
        return float(self.params.get("goal_width", 2 * GOAL_HALF_WIDTH)) / 2.0

    def teammate(self) -> PlayerState | None:
        """The freshest teammate (2 vs 1: there is one)."""
        mates = [p for p in self.players if p.mate is True]
        return max(mates, key=lambda p: p.seen_time) if mates else None

    def opponent(self) -> PlayerState | None:
        """The freshest opponent (2 vs 1: the goalie)."""
        opps = [p for p in self.players if p.mate is False]
        return max(opps, key=lambda p: p.seen_time) if opps else None

    def seen_now(self, obj: ObjectState | None) -> bool:
        """True if ``obj`` was in the latest ``see``."""
        return obj is not None and obj.seen_time == self.last_see_time and obj.seen_time >= 0

    def forget_objects(self) -> None:
        """Drop beliefs about the ball and the other players (the trainer just moved them):
        nothing from before an episode may steer it, whatever was seen while others connected."""
        self.ball = ObjectState()
        self.players = []

    # ---------------------------------------------------------------- message intake
    def set_params(self, params: dict[str, object]) -> None:
        for k, v in params.items():
            if isinstance(v, int | float):
                self.params[k] = float(v)

    def on_sense_body(self, sb: SenseBody) -> None:
        """Advance beliefs one cycle: own velocity from ``speed``, ball by its decay."""
        steps = max(0, sb.time - self.time)
        self.time = sb.time
        self.head_angle = sb.head_angle
        self.necks[sb.time] = sb.head_angle
        if len(self.necks) > 8:
            for t in sorted(self.necks)[:-8]:
                del self.necks[t]
        self.stamina = sb.stamina
        self.view_width = sb.view_width
        self.collisions = [c for c in sb.collision if c != "none"]
        d = math.radians(self.head + sb.speed_dir)
        self.vx, self.vy = sb.speed * math.cos(d), sb.speed * math.sin(d)
        if self.localised_time < self.time:
            self.x += self.vx * steps
            self.y += self.vy * steps
        decay = self.params["ball_decay"]
        for _ in range(min(steps, 50)):
            self.ball.x += self.ball.vx
            self.ball.y += self.ball.vy
            self.ball.vx *= decay
            self.ball.vy *= decay

    def on_turn_sent(self, moment: float) -> None:
        """Dead-reckon the body angle for a ``turn`` sent this cycle (applied next step)."""
        actual = moment / (1.0 + self.params["inertia_moment"] * self.speed)
        self.body = norm_angle(self.body + actual)
        self.turns.append((self.time, actual))
        if len(self.turns) > 8:
            del self.turns[0]

    def on_hear(self, h: Hear) -> None:
        self.heard.append(h)
        if h.sender == "referee":
            mode = h.message
            if mode.startswith(("goal_l_", "goal_r_")):
                mode = mode[:6]  # the referee's goal_l_<score>
            if mode in PLAY_MODES:
                self.play_mode = mode

    def on_see(self, see: See) -> None:
        """Localise from flags, then place the ball and players globally."""
        self.last_see = see
        self.last_see_time = see.time
        if see.time > self.time:
            self.time = see.time
        # Objects are placed from where the head was when the see was taken: a see of time t
        # that arrives after this cycle's think (protocol < 18) does not show the turn just sent.
        fit = self._localise(see.objects)
        t = see.time
        pending = sum(a for ts, a in self.turns if ts >= t)
        if fit is not None:
            ox, oy, head_deg = fit
        else:
            lag = max(0, self.time - t)
            ox, oy = self.x - self.vx * lag, self.y - self.vy * lag
            head_deg = self.body - pending + self.necks.get(t, self.head_angle)
        self._origin = (ox, oy, head_deg)
        head = math.radians(head_deg)
        ch, sh = math.cos(head), math.sin(head)
        for p in self.players:
            p.rel_dist = p.rel_dir = None
        self.ball.rel_dist = self.ball.rel_dir = None
        seen_players: list[SeenObject] = []
        for o in see.objects:
            k = o.name[0]
            if k in ("b", "B"):
                self._place(self.ball, o, ch, sh)
            elif k in ("p", "P"):
                seen_players.append(o)
        self._update_players(seen_players, ch, sh)

    def _place(self, st: ObjectState, o: SeenObject, ch: float, sh: float) -> None:
        if o.dist is None:
            return
        a = math.radians(o.direction)
        rx, ry = o.dist * math.cos(a), o.dist * math.sin(a)
        ox, oy, _ = self._origin
        st.x = ox + rx * ch - ry * sh
        st.y = oy + rx * sh + ry * ch
        st.seen_time = self.last_see_time
        st.rel_dist, st.rel_dir = o.dist, o.direction
        if o.dist_chg is not None and o.dir_chg is not None:
            ex, ey = math.cos(a), math.sin(a)
            tang = math.radians(o.dir_chg) * o.dist
            vrx = o.dist_chg * ex - tang * ey
            vry = o.dist_chg * ey + tang * ex
            st.vx = self.vx + vrx * ch - vry * sh
            st.vy = self.vy + vrx * sh + vry * ch

    def _update_players(self, seen: list[SeenObject], ch: float, sh: float) -> None:
        """Match seen players to known ones by (team, unum), else by nearest position."""
        for o in seen:
            if o.dist is None:
                continue
            team = o.team
            mate = None if team is None else (team == self.team)
            unum = o.unum
            if mate is True and unum == self.unum:
                continue
            target: PlayerState | None = None
            if unum is not None and mate is not None:
                target = next((p for p in self.players if p.mate == mate and p.unum == unum), None)
            if target is None:
                a = math.radians(o.direction)
                ox, oy, _ = self._origin
                gx = ox + o.dist * (math.cos(a) * ch - math.sin(a) * sh)
                gy = oy + o.dist * (math.cos(a) * sh + math.sin(a) * ch)
                cands = [
                    p
                    for p in self.players
                    if (mate is None or p.mate in (None, mate)) and p.seen_time != self.last_see_time
                ]
                best = min(cands, key=lambda p: math.hypot(p.x - gx, p.y - gy), default=None)
                if best is not None and math.hypot(best.x - gx, best.y - gy) < 5.0:
                    target = best
            if target is None:
                target = PlayerState()
                self.players.append(target)
            self._place(target, o, ch, sh)
            if mate is not None:
                target.mate = mate
            if unum is not None:
                target.unum = unum
            target.goalie = target.goalie or o.goalie
            if o.body is not None:
                target.body = norm_angle(self._origin[2] + o.body)

    def _localise(self, objs: list[SeenObject]) -> tuple[float, float, float] | None:
        """Weighted rigid 2-D fit of relative flag readings onto their global positions.

        Returns (x, y, head direction) at the see's time, and updates the current estimate
        (position advanced by the own velocity, body by the turns sent since); None with fewer
        than two flags."""
        pts = []
        # the five weighted sums in one pass, each added in the order sum() would add it
        sw = swrx = swry = swgx = swgy = 0.0
        flags, cos, sin, radians = FLAGS, math.cos, math.sin, math.radians
        for o in objs:
            d = o.dist
            if d is None:
                continue
            g = flags.get(o.name)
            if g is None:
                continue
            a = radians(o.direction)
            w = 1.0 / (0.5 + d)
            rx, ry, gx, gy = d * cos(a), d * sin(a), g[0], g[1]
            pts.append((rx, ry, gx, gy, w))
            sw += w
            swrx += rx * w
            swry += ry * w
            swgx += gx * w
            swgy += gy * w
        if len(pts) < 2:
            return None
        rcx = swrx / sw
        rcy = swry / sw
        gcx = swgx / sw
        gcy = swgy / sw
        sdot = scross = 0.0
        for rx, ry, gx, gy, w in pts:
            rx -= rcx
            ry -= rcy
            gx -= gcx
            gy -= gcy
            sdot += w * (rx * gx + ry * gy)
            scross += w * (rx * gy - ry * gx)
        theta = math.atan2(scross, sdot)
        c, s = math.cos(theta), math.sin(theta)
        t = self.last_see_time
        lag = max(0, self.time - t)
        sx, sy = gcx - (rcx * c - rcy * s), gcy - (rcx * s + rcy * c)
        self.x = sx + self.vx * lag
        self.y = sy + self.vy * lag
        body = math.degrees(theta) - self.necks.get(t, self.head_angle)
        body += sum(a for ts, a in self.turns if ts >= t)  # turns the see cannot show yet
        self.body = norm_angle(body)
        self.localised_time = self.time
        return sx, sy, math.degrees(theta)
