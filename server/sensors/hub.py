"""Glue between the stadium's cycle and the sensor modules (vision, body sensor, audio).

The sensor modules are pure functions of the world; this hub knows the clients: who gets a
``see`` this visual tick (each player's ``visual_send_interval``), who hears what, and when the
per-cycle flags are reset (collision flags right after sense_body, as rcssserver does).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from server.physics.draws import permuted
from server.physics.world import SLOT_SIDE, reset_collision_flags
from server.sensors import audio, body_sensor, fullstate, vision

if TYPE_CHECKING:  # pragma: no cover
    from server.net.clients import CoachClient, PlayerClient
    from server.stadium import Stadium

__all__ = ["SensorHub"]


class SensorHub:
    def __init__(self, stadium: Stadium) -> None:
        self.st = stadium
        self.audio = audio.AudioModel(stadium.sp)

    # ------------------------------------------------------------------ geometry of the view
    def visible_angle(self, c: PlayerClient) -> float:
        """Full view-cone width in degrees for this player's view width and see mode."""
        base = float(self.st.sp.visible_angle)
        width = int(self.st.world.view_width[c.slot])
        if c.synch_see:
            return base * (2.0, 4.0, 6.0)[width] / 3.0
        return base * (0.5, 1.0, 2.0)[width]

    # ------------------------------------------------------------------ sense_body
    def send_sense_body(self, c: PlayerClient) -> None:
        st = self.st
        st.send(c, body_sensor.sense_body_message(st.world, c.slot, c.version, st.sp))

    def send_all_sense_body(self, clients: list[PlayerClient]) -> None:
        st = self.st
        sp = st.sp
        due = [c for c in clients if st.world.active[c.slot] and c.connected]
        texts = body_sensor.sense_body_messages(st.world, [c.slot for c in due],
                                               [c.version for c in due], sp) if due else []
        full = (sp.fullstate_l, sp.fullstate_r)
        for c, text in zip(due, texts, strict=True):
            st.send(c, text)
            if full[SLOT_SIDE[c.slot]]:
                st.send(c, fullstate.fullstate_message(st.world, c.slot, c.version, sp))
        reset_collision_flags(st.world)
        self.audio.new_cycle(st)

    # ------------------------------------------------------------------ see
    def send_visuals(self, clients: list[PlayerClient], synch: bool) -> None:
        """Each player's visual tick; those due get a ``see``, built in one vectorised pass.

        rcssserver shuffles all its players at every visual tick; the order only decides the
        interleaving of the datagrams sent, so we shuffle just the players that are due. Then
        a tick that sends nothing draws nothing, and the random stream does not depend on the
        tick's phase in the lcm cycle (which is set by when the game started).
        """
        st = self.st
        w = st.world
        due: list[PlayerClient] = []
        for c in clients:
            if c.synch_see != synch or not w.active[c.slot] or not c.connected:
                continue
            c.visual_count += 1
            if c.visual_count < c.visual_send_interval:
                continue
            c.visual_count = 0
            due.append(c)
        if not due:
            return
        if len(due) > 1:
            due = [due[i] for i in permuted(st.rng, len(due))]
        texts = vision.see_for(
            w, tuple([int(c.slot) for c in due]), tuple([float(c.version) for c in due]),
            tuple([self.visible_angle(c) for c in due]),
            tuple([bool(c.gaussian_see) for c in due]), st.sp, st.rng,
        )
        for c, text in zip(due, texts, strict=True):
            st.send(c, text)

    # ------------------------------------------------------------------ audio
    def referee_audio(self, msg: str) -> None:
        """Stadium::sendRefereeAudio: every enabled player, coaches with ear on, shuffled."""
        st = self.st
        t = st.world.time
        listeners: list = [st.players[s] for s in sorted(st.players)]
        if st.trainer is not None:
            listeners.append(st.trainer)
        listeners += [c for c in st.olcoaches if c is not None]
        order = st.rng.permutation(len(listeners))
        for i in order:
            c = listeners[int(i)]
            if hasattr(c, "slot"):
                if st.world.active[c.slot]:
                    st.send(c, f"(hear {t} referee {msg})")
            elif c is st.trainer:
                if c.ear:
                    st.send(c, f"(hear referee {t} {msg})")
            else:
                st.send(c, f"(hear {t} referee {msg})")

    def player_say(self, c: PlayerClient, msg: str) -> None:
        st = self.st
        if len(msg) > int(st.sp.say_msg_size):
            return
        st.world.say_count[c.slot] += 1
        self.audio.player_say(st, c, msg)

    def coach_audio(self, coach: CoachClient | None, msg: str) -> None:
        self.audio.coach_say(self.st, coach, msg)
