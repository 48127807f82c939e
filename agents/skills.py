"""The thesis's meta-actions: multi-cycle behaviours a learner chooses between.

A meta-action is an object with ``step(wm) -> str | None``: each cycle it returns the one body
command it wants sent (``(dash 100)``, ``(turn 35)``, ``(kick 80 -10)``...) or ``None`` once it
is over (achieved, impossible, or out of budget). The learner decides again only when a
meta-action ends or the agent's role changes, which is why the thesis's decisions are few and
its Q-tables small.

Kick arithmetic follows rcssserver: a kick's acceleration is ``power * kick_power_rate *
(1 - 0.25 * dir_diff / 180 - 0.25 * gap / kickable_margin)`` where ``dir_diff`` is the ball's
angle off the body and ``gap`` the distance between the ball's and the player's edges; the
acceleration is capped at ``ball_accel_max`` and the new speed at ``ball_speed_max``. A ball
kicked at speed ``v0`` travels ``(v0 - v_end) / (1 - ball_decay)`` metres before slowing to
``v_end``. Turns are divided by ``1 + inertia_moment * speed``, so the command asks for that
much more.
"""

from __future__ import annotations

import math

from agents.world_model import WorldModel, norm_angle

__all__ = [
    "MetaAction",
    "CaptureBall",
    "RunToOpen",
    "Pass",
    "Shoot",
    "Dribble",
    "turn_command",
    "kick_towards",
    "neck_to_ball",
    "neck_towards",
    "go_to",
]


def turn_command(wm: WorldModel, angle: float) -> str:
    """A ``turn`` that rotates the body by ``angle`` degrees despite inertia (clamped)."""
    p = wm.params
    moment = angle * (1.0 + p["inertia_moment"] * wm.speed)
    moment = max(p["minmoment"], min(p["maxmoment"], moment))
    wm.on_turn_sent(moment)
    return f"(turn {moment:.2f})"


def _kick_rate(wm: WorldModel) -> float:
    """Effective kick power rate for the ball where the model believes it is now."""
    p = wm.params
    b = wm.ball
    dist = math.hypot(b.x - wm.x, b.y - wm.y)
    gap = max(0.0, dist - p["player_size"] - p["ball_size"])
    dir_diff = abs(wm.dir_to(b.x, b.y)) if dist > 1e-6 else 0.0
    rate = 1.0 - 0.25 * dir_diff / 180.0 - 0.25 * gap / p["kickable_margin"]
    return p["kick_power_rate"] * max(0.0, rate)


def kick_towards(wm: WorldModel, tx: float, ty: float, speed: float) -> str:
    """The ``kick`` that sends the ball towards (tx, ty) with initial ``speed`` m/cycle.

    The current ball velocity is cancelled, so the kick is aimed at the desired new velocity,
    not just in the target's direction. Power is capped at ``maxpower``.
    """
    p = wm.params
    b = wm.ball
    speed = min(speed, p["ball_speed_max"])
    ang = math.atan2(ty - b.y, tx - b.x)
    ax, ay = speed * math.cos(ang) - b.vx, speed * math.sin(ang) - b.vy
    accel = min(math.hypot(ax, ay), p["ball_accel_max"])
    rate = _kick_rate(wm)
    power = p["maxpower"] if rate <= 0 else min(p["maxpower"], accel / rate)
    kdir = norm_angle(math.degrees(math.atan2(ay, ax)) - wm.body)
    return f"(kick {power:.2f} {kdir:.2f})"


def neck_to_ball(wm: WorldModel) -> str | None:
    """A ``turn_neck`` keeping the ball (if known) in the middle of the view cone."""
    if wm.ball.age(wm.time) > 20:
        return neck_towards(wm, None)
    return neck_towards(wm, (wm.ball.x, wm.ball.y))


def neck_towards(wm: WorldModel, point: tuple[float, float] | None) -> str | None:
    """A ``turn_neck`` pointing the head at a global point (straight ahead if None).

    The body direction used is the model's, already advanced by a ``turn`` sent this cycle, so
    the neck command sent beside it aims from where the body will be.
    """
    target = 0.0 if point is None else max(-90.0, min(90.0, wm.dir_to(*point)))
    moment = target - wm.head_angle
    if abs(moment) < 1.0:
        return None
    return f"(turn_neck {moment:.2f})"


def go_to(wm: WorldModel, x: float, y: float, power: float = 100.0,
           tolerance: float = 10.0) -> str:
    """Turn towards (x, y) if off by more than ``tolerance`` degrees, else dash."""
    ang = wm.dir_to(x, y)
    dist = wm.dist_to(x, y)
    tol = max(tolerance, math.degrees(math.atan2(1.0, max(dist, 1e-3))))
    if abs(ang) > tol:
        return turn_command(wm, ang)
    return f"(dash {power:.0f})"


class MetaAction:
    """Base: ``name`` is the thesis's action name, ``cycles`` counts steps taken."""

    name = "meta"

    def __init__(self) -> None:
        self.cycles = 0
        self.done = False
        self.success = False

    def step(self, wm: WorldModel) -> str | None:
        if self.done:
            return None
        cmd = self._step(wm)
        if cmd is None:
            self.done = True
        else:
            self.cycles += 1
        return cmd

    def _step(self, wm: WorldModel) -> str | None:
        raise NotImplementedError


class CaptureBall(MetaAction):
    """``captureBall(n)``: turn to the ball and dash until it is kickable or ``n`` dashes are done.

    The agent runs at the ball's predicted position (the first cycle k at which the ball,
    decaying, is within k cycles' run at ``player_speed_max``), not at where it is now. A ball
    not seen for ``search_after`` cycles is searched for by turning (each turn counts as a
    dash against the budget, so the action always ends).
    """

    name = "captureBall"

    def __init__(self, n: int = 10, search_after: int = 4, search_turn: float = 60.0) -> None:
        super().__init__()
        self.n = n
        self.search_after = search_after
        self.search_turn = search_turn
        self.dashes = 0

    def _step(self, wm: WorldModel) -> str | None:
        if wm.ball_kickable():
            self.success = True
            return None
        if self.dashes >= self.n:
            return None
        self.dashes += 1
        if wm.ball.age(wm.time) > self.search_after:
            return turn_command(wm, self.search_turn)
        tx, ty = self.intercept_point(wm)
        return go_to(wm, tx, ty)

    @staticmethod
    def intercept_point(wm: WorldModel, horizon: int = 30) -> tuple[float, float]:
        b = wm.ball
        decay = wm.params["ball_decay"]
        vmax = wm.params["player_speed_max"]
        reach = wm.kickable_area * 0.8
        x, y, vx, vy = b.x, b.y, b.vx, b.vy
        for k in range(horizon):
            if math.hypot(x - wm.x, y - wm.y) - reach <= k * vmax:
                return x, y
            x, y = x + vx, y + vy
            vx, vy = vx * decay, vy * decay
        return x, y


class RunToOpen(MetaAction):
    """``runToOpen(n)``: get open for a pass, on the side of the ball-goal line one started on.

    The target is ``advance`` metres from the ball along the ball-goal line, then ``lateral``
    metres off that line towards ``side`` (+1: the side the agent started on, -1: the other).
    The agent turns and dashes there, and once within ``arrive`` metres of the target holds
    it, turning to face the ball; the action ends after ``n`` cycles.

    The defaults (10 m along, 7.5 m off: 12.5 m from the ball) put the open player in the
    middle of the task-1 state's third distance slice (10-15 m), the slice the task-1 reward
    asks of the receiver (the thesis's "distance(other) > 2", read as slice index above 2:
    farther than 10 m). An open point exactly 10 m away, as before, left the reward to the
    noise of each agent's estimate.
    """

    name = "runToOpen"
    ADVANCE = 10.0
    LATERAL = 7.5

    def __init__(self, side: int, n: int = 10, advance: float = ADVANCE,
                 lateral: float = LATERAL, arrive: float = 1.0, sweep: float = 45.0) -> None:
        super().__init__()
        self.side = 1 if side >= 0 else -1
        self.n = n
        self.advance = advance
        self.lateral = lateral
        self.arrive = arrive
        self.sweep = sweep
        self.dashes = 0

    def open_point(self, wm: WorldModel) -> tuple[float, float]:
        """The open spot: ``advance`` m along the ball-goal line, ``lateral`` m off it."""
        gx, gy = wm.attack_goal()
        bx, by = wm.ball.x, wm.ball.y
        dx, dy = gx - bx, gy - by
        d = math.hypot(dx, dy) or 1.0
        ux, uy = dx / d, dy / d
        adv = min(self.advance, max(0.0, d - 3.0))
        # perpendicular (-uy, ux) points to +y when attacking +x; `side` picks which
        px, py = -uy * self.side, ux * self.side
        tx = bx + ux * adv + px * self.lateral
        ty = by + uy * adv + py * self.lateral
        return tx, ty

    def target(self, wm: WorldModel) -> tuple[float, float]:
        """Where to run this cycle: the open spot, or a point on its circle around the ball.

        Seen from the ball, an agent more than ``sweep`` degrees away from the open spot runs
        to the point at the open spot's distance from the ball, ``sweep`` degrees round
        from its own bearing towards the spot's. So it first leaves the ball's neighbourhood
        (the quickest way to be open) and then circles at that distance, instead of cutting
        past the ball on a straight line (where it would not be open on the way).
        """
        tx, ty = self.open_point(wm)
        bx, by = wm.ball.x, wm.ball.y
        radius = math.hypot(tx - bx, ty - by)
        spot = math.degrees(math.atan2(ty - by, tx - bx))
        if math.hypot(wm.x - bx, wm.y - by) < 1e-6:
            return tx, ty
        own = math.degrees(math.atan2(wm.y - by, wm.x - bx))
        delta = norm_angle(spot - own)
        if abs(delta) <= self.sweep:
            return tx, ty
        a = math.radians(own + math.copysign(self.sweep, delta))
        return bx + radius * math.cos(a), by + radius * math.sin(a)

    def _step(self, wm: WorldModel) -> str | None:
        if self.dashes >= self.n:
            return None
        self.dashes += 1
        tx, ty = self.target(wm)
        if wm.dist_to(tx, ty) <= self.arrive:
            # open: hold the spot facing the ball for the rest of the n cycles. Ending on
            # arrival instead made a decision every cycle (or several in one cycle) once there,
            # each a chance to leave the spot while the teammate takes the ball
            return turn_command(wm, wm.dir_to(wm.ball.x, wm.ball.y))
        return go_to(wm, tx, ty)


class _KickAction(MetaAction):
    """Turn the body towards a target (while the ball stays kickable), then kick once."""

    turn_threshold = 20.0

    def __init__(self) -> None:
        super().__init__()
        self.kicked = False
        self.turns = 0

    def aim(self, wm: WorldModel) -> tuple[float, float, float] | None:
        """(target x, target y, initial ball speed), or None if there is nothing to aim at."""
        raise NotImplementedError

    def _ball_stays_kickable(self, wm: WorldModel) -> bool:
        """Will the ball still be kickable after one cycle spent turning (with a margin)?"""
        b = wm.ball
        pd = wm.params["player_decay"]
        nbx, nby = b.x + b.vx, b.y + b.vy
        nx, ny = wm.x + wm.vx * pd, wm.y + wm.vy * pd
        return math.hypot(nbx - nx, nby - ny) < wm.kickable_area - 0.15

    def _step(self, wm: WorldModel) -> str | None:
        if self.kicked or not wm.ball_kickable():
            return None
        aim = self.aim(wm)
        if aim is None:
            return None
        tx, ty, speed = aim
        ang = wm.dir_to(tx, ty)
        if abs(ang) > self.turn_threshold and self.turns < 1 and self._ball_stays_kickable(wm):
            self.turns += 1
            return turn_command(wm, ang)
        self.kicked = True
        self.success = True
        return kick_towards(wm, tx, ty, speed)


class Pass(_KickAction):
    """``pass()``: turn to the teammate and kick so the ball arrives near it.

    The ball's initial speed is ``arrive_speed + distance * (1 - ball_decay)`` so it reaches
    the teammate still rolling at about ``arrive_speed`` (easy to stop, hard to intercept). The
    teammate's position is its last-seen estimate; no teammate known means no pass.
    """

    name = "pass"

    def __init__(self, arrive_speed: float = 0.5) -> None:
        super().__init__()
        self.arrive_speed = arrive_speed

    def aim(self, wm: WorldModel) -> tuple[float, float, float] | None:
        mate = wm.teammate()
        if mate is None or mate.age(wm.time) > 50:
            return None
        d = math.hypot(mate.x - wm.ball.x, mate.y - wm.ball.y)
        return mate.x, mate.y, self.arrive_speed + d * (1.0 - wm.params["ball_decay"])


class Shoot(_KickAction):
    """``shoot()``: turn to the goal and kick hard enough to score from about 10 m.

    The initial speed is ``arrive_speed + score_distance * (1 - ball_decay)`` (capped at
    ``ball_speed_max``): from ``score_distance`` metres the ball still crosses the line at
    ``arrive_speed``; from much farther it arrives slow enough for the goalie to catch, which is
    what makes getting closer (dribbling, passing) worth learning. Aims ``post_margin`` metres
    inside the post farther from the opponent (the goal centre if no opponent is known).
    """

    name = "shoot"

    def __init__(self, score_distance: float = 10.0, arrive_speed: float = 1.2,
                 post_margin: float = 1.5) -> None:
        super().__init__()
        self.score_distance = score_distance
        self.arrive_speed = arrive_speed
        self.post_margin = post_margin

    def aim(self, wm: WorldModel) -> tuple[float, float, float] | None:
        gx, gy = wm.attack_goal()
        opp = wm.opponent()
        ty = gy
        if opp is not None and opp.age(wm.time) < 30:
            off = wm.goal_half_width() - self.post_margin
            ty = gy + (off if opp.y < gy else -off)
        speed = self.arrive_speed + self.score_distance * (1.0 - wm.params["ball_decay"])
        return gx, ty, speed


class Dribble(_KickAction):
    """``dribble()``: turn to the goal and kick softly so the ball rolls ``distance`` metres."""

    name = "dribble"

    def __init__(self, distance: float = 4.0) -> None:
        super().__init__()
        self.distance = distance

    def aim(self, wm: WorldModel) -> tuple[float, float, float] | None:
        gx, gy = wm.attack_goal()
        return gx, gy, self.distance * (1.0 - wm.params["ball_decay"])
