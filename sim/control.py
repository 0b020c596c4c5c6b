"""The swimmer's controller (thesis 3.4): a time-based key-pose state machine driving the PD
servos, the balance (rollErr) feedback at the waist, steering, and breathing.

No "hand of god": the pelvis is free; the controller acts only through the joint servos and the
torso's density.

Steering (docs/swimming.md "Steering"). The swimmer follows the line from its start to the
target. A heading loop (proportional and integral on the heading error, the heading averaged
over one stroke cycle) asks for a turn rate; steering *patterns* (joint offsets added to the
key-pose targets: the waist's sideways bend, the arms swept wider on one side) deliver it. How
fast, and which way, each pattern turns a given style is not derived but measured before the
swim (:func:`identify_turn_rates`): the same bend turns the front crawl clockwise and the
butterfly counter-clockwise, and an edited style may differ again.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

import numpy as np

from sim.breathing import Breathing
from sim.style import Style
from sim.world import World

WAIST_ROLL_DOF = "waist_rotation"  # about the trunk's long axis


def wrap_angle(a: float) -> float:
    """An angle in radians brought into [-pi, pi)."""
    return (a + math.pi) % (2 * math.pi) - math.pi


@dataclass(frozen=True)
class Feedback:
    """Balance and steering settings (``sample_configs/swim.yaml``), in radians and seconds."""

    roll_gain: float  # rad of waist rotation per rad of roll error
    max_roll_offset_rad: float
    heading_gain_per_s: float  # asked turn rate (rad/s) per rad of heading error
    heading_integral_per_s2: float  # asked turn rate per rad s of accumulated heading error
    line_gain_per_m: float  # goal heading turned back toward the line by atan(gain * offset)
    max_line_angle_rad: float  # at most this far off the line's heading
    # pattern name -> DOF name -> offset (rad) at full command; left and right as written
    patterns: Mapping[str, Mapping[str, float]] = field(default_factory=dict)
    min_turn_rate_rad_s: float = 0.0  # patterns that turn slower than this are not used
    # a pattern is used before the ones listed ahead of it only if it turns faster than each by
    # more than this (rad/s) times how many places it stands behind it
    lead_rad_s: float = 0.0
    # no steering before this time: a swimmer at rest pivots on its arms, and the turn rates
    # are measured from then on
    steer_from_s: float = 0.0


class Controller:
    """Sets the PD targets and the torso density of ``world`` from time, style and state.

    ``turn_rates`` (from :func:`identify_turn_rates`) enable the steering; without them the
    swimmer holds no line. ``steer`` fixes the command of one pattern instead (``(name,
    command)``, name "" for none): open-loop, for the identification.
    """

    def __init__(self, world: World, style: Style, breathing: Breathing,
                 target_xy_m: tuple[float, float], feedback: Feedback,
                 start_xy_m: tuple[float, float] | None = None,
                 turn_rates: TurnRates | None = None,
                 steer: tuple[str, float] | None = None):
        self.world, self.style, self.breathing = world, style, breathing
        self.target = target_xy_m
        self.start = start_xy_m or tuple(world.data.body(world.body.root.name).xpos[:2])
        self.fb = feedback
        self.roll_ref = 0.0 if style.orientation == "prone" else math.pi
        m = world.model
        self._roll_dof = WAIST_ROLL_DOF if WAIST_ROLL_DOF in world.target_names else None
        self._roll_id = m.joint(self._roll_dof).id if self._roll_dof else None
        self._pelvis = world.body.root.name
        self._lungs = world.body.lungs[0] if world.body.lungs else None
        self.pose_index = -1
        self.cycle_index = 0
        # the stroke's clock: the cycle now, when it began, and how many cycles came before;
        # a change asked for (set_cycle) waits for the next cycle's start
        self._cycle_s = style.cycle_duration_s
        self._t0, self._cycles_before = 0.0, 0
        self._next: tuple[int, float] | None = None
        self.roll_error = 0.0  # the pelvis' roll off the key-pose's (orientation + body_roll)
        self.roll_off_rad = 0.0  # the pelvis' roll off the style's orientation alone (flips)
        self.heading = 0.0  # the pelvis' heading averaged over the last cycle (rad, from +x)
        self.yaw_error = 0.0  # goal heading minus that
        self.cross_track_m = 0.0  # the head's distance from the line, > 0 to the left
        self.steer_command = 0.0  # in [-1, 1]: > 0 asks to turn left (counter-clockwise)
        self.density = breathing.inhaled_kg_m3
        world.scale_gains(style.gain_scale)
        # the targets as one vector in the world's target order, each clock filling its DOFs'
        # entries from its key-poses; feedback adds to some entries
        order = world.target_names
        self._clocks = [(c, np.array([order.index(n) for n in c.dofs]), np.array(c.targets))
                        for c in style.clocks]
        self._ctrl = np.zeros(len(order))
        self._roll_act = order.index(self._roll_dof) if self._roll_dof else None
        self._lo, self._hi = world.target_ranges()
        # steering: per identified pattern its offset vector at full command (the pattern times
        # the scale it was identified at) and its turn rates (rad/s, > 0 counter-clockwise at
        # command +1) per stroke cycle: the early cycles' as identified cycle by cycle (from
        # rest a pattern can turn the swimmer the other way than under way), then the steady
        # one (self._rates[k]: the rates in cycle k, the last row for every later cycle)
        self._steer_vecs: list[np.ndarray] = []
        self._fixed = None
        self._rates = np.zeros((1, 0))
        if steer is not None:
            name, command = steer
            self._fixed = (self._pattern_vector(feedback.patterns[name], order) * command
                           if name else np.zeros(len(order)))
        elif turn_rates is not None:
            cols = []
            for name, rate in turn_rates.rates_rad_s.items():
                if name not in feedback.patterns or turn_rates.scales.get(name, 0.0) <= 0:
                    continue
                self._steer_vecs.append(turn_rates.scales[name]
                                        * self._pattern_vector(feedback.patterns[name], order))
                cols.append((*turn_rates.early_rates_rad_s.get(name, ()), rate))
            if cols:
                n = max(len(c) for c in cols)  # pad each pattern's early rates with its steady
                self._rates = np.array([[c[k] if k < len(c) - 1 else c[-1] for c in cols]
                                        for k in range(n)])
        self.commands = np.zeros(len(self._steer_vecs))  # each pattern's command, in [-1, 1]
        self.turn_rate_rad_s = 0.0  # the turn rate at full command, all patterns together
        # steer if some pattern turns the swimmer fast enough in some cycle
        self._steering = bool(((np.abs(self._rates) >= feedback.min_turn_rate_rad_s)
                               & (self._rates != 0)).any())
        # the heading averaged over one cycle: a ring buffer of unit vectors, one per step
        # (heading unit vector, the head's cross-track distance)
        self._ring = np.zeros((max(1, round(style.cycle_duration_s / world.dt_s)), 3))
        self._ring_sum = np.zeros(3)
        self._ring_n = 0
        self._integral = 0.0
        ux, uy = self.target[0] - self.start[0], self.target[1] - self.start[1]
        norm = math.hypot(ux, uy) or 1.0
        self._line = (ux / norm, uy / norm)
        self._line_heading = math.atan2(uy, ux)

    def set_target(self, target_xy_m: tuple[float, float]) -> None:
        """Steer toward a new target (m, pool frame) from where the head is now: the line to
        follow starts at the head; the heading loop's state (its integral of the style's own
        turning) is kept."""
        head = self.world.data.body("head").xpos
        self.start = (float(head[0]), float(head[1]))
        self.target = (float(target_xy_m[0]), float(target_xy_m[1]))
        ux, uy = self.target[0] - self.start[0], self.target[1] - self.start[1]
        norm = math.hypot(ux, uy) or 1.0
        self._line = (ux / norm, uy / norm)
        self._line_heading = math.atan2(uy, ux)
        self._ring[:, 2] = 0.0  # the head is on the new line
        self._ring_sum = self._ring.sum(axis=0)

    @staticmethod
    def _pattern_vector(pattern: Mapping[str, float], order: list[str]) -> np.ndarray:
        v = np.zeros(len(order))
        for dof, off in pattern.items():
            if dof in order:  # a body without that joint steers with the others
                v[order.index(dof)] = off
        return v

    @property
    def cycle_duration_s(self) -> float:
        """The cycle the swimmer strokes at now (the style's, until :meth:`set_cycle`)."""
        return self._cycle_s

    def set_cycle(self, cycle_s: float) -> None:
        """Stroke at a cycle of ``cycle_s`` from the start of the next cycle on (the key-poses,
        their shares and the breathing keep their places in the cycle)."""
        if not (math.isfinite(cycle_s) and cycle_s > 0):
            raise ValueError(f"a cycle must be a positive duration in seconds (got {cycle_s})")
        now = self._cycles_before + (self.world.data.time - self._t0) / self._cycle_s
        self._next = (math.floor(now) + 1, float(cycle_s))

    def _stroke_time(self, t: float) -> float:
        """Time on the style's own cycle: the stroke's progress (cycles done, and the share of
        this one) times the style's cycle duration; ``t`` itself until the cycle changes."""
        if self._next is None and self._t0 == 0.0:
            return t  # never changed: exactly the swim's own clock
        cycles = self._cycles_before + (t - self._t0) / self._cycle_s
        if self._next is not None and cycles >= self._next[0]:
            at, new = self._next  # the cycle that starts at the new duration, and it
            self._t0 += (at - self._cycles_before) * self._cycle_s
            self._cycles_before, self._cycle_s, self._next = at, new, None
            cycles = self._cycles_before + (t - self._t0) / self._cycle_s
        return cycles * self.style.cycle_duration_s

    def update(self) -> None:
        """Call before each step: key-pose from the clock, feedback from the state."""
        w, d = self.world, self.world.data
        cycle_s = self.style.cycle_duration_s
        t = self._stroke_time(d.time)
        self.cycle_index = int(t // cycle_s)
        ctrl = self._ctrl
        for k, (clock, idx, poses) in enumerate(self._clocks):
            i = clock.pose_index(t, cycle_s)
            ctrl[idx] = poses[i]
            if k == 0:
                self.pose_index = i
        roll, _ = w.roll_pitch_deg()
        # how far over the swimmer is: from its orientation, whatever roll the key-pose holds
        self.roll_off_rad = wrap_angle(math.radians(roll) - self.roll_ref)
        # the key-pose's own roll (left side up: a larger angle prone, a smaller one supine)
        wanted = self.style.body_roll_rad[self.pose_index] if self.style.body_roll_rad else 0.0
        ref = self.roll_ref + (wanted if self.roll_ref == 0.0 else -wanted)
        self.roll_error = wrap_angle(math.radians(roll) - ref)
        if self._roll_dof:
            cap = self.fb.max_roll_offset_rad
            # the waist's axis in the world tells which way a positive angle turns the trunk
            sign = math.copysign(1.0, d.xaxis[self._roll_id][0])
            off = self.fb.roll_gain * self.roll_error * sign
            ctrl[self._roll_act] += max(-cap, min(cap, off))
        self._measure_heading()
        if self._fixed is not None:
            ctrl += self._fixed
        elif self._steering and t >= self.fb.steer_from_s:
            rates = self._rates[min(self.cycle_index, len(self._rates) - 1)].copy()
            rates[np.abs(rates) < self.fb.min_turn_rate_rad_s] = 0.0  # too slow to use
            self.turn_rate_rad_s = float(np.abs(rates).sum())
            remaining = self._steer()
            # the first pattern first, the next for what it cannot give; but a pattern much
            # faster than those ahead of it goes first (two patterns both at full command can
            # cancel: the crawl with hips flexed 30 turns 6.5 deg/s with the waist at -1, 10.7
            # with the arms at +1, and 0 with both)
            lead = self.fb.lead_rad_s
            for i in sorted(range(len(rates)), key=lambda i: lead * i - abs(rates[i])):
                u = max(-1.0, min(1.0, remaining / rates[i])) if rates[i] else 0.0
                self.commands[i] = u
                ctrl += u * self._steer_vecs[i]
                remaining -= u * rates[i]
        w.set_target_vector(np.clip(ctrl, self._lo, self._hi))
        if self._lungs:
            self.density = self.breathing.density(t)
            w.water.set_density(self._lungs, self.density)

    def _measure_heading(self) -> None:
        d = self.world.data
        # heading: the pelvis' long axis on the water (the thesis' head - pelvis would include
        # the waist's own bend, which the steering sets), averaged over the last stroke cycle,
        # which removes the stroke's own yaw (the hips swing with every arm stroke); the ring
        # buffer's running sum is refreshed from scratch once a cycle (no drift of rounding)
        R = d.body(self._pelvis).xmat
        hx, hy = R[2], R[5]  # standing z axis of the pelvis: (R[0,2], R[1,2])
        n = math.hypot(hx, hy) or 1.0
        head = d.body("head").xpos
        rx, ry = head[0] - self.start[0], head[1] - self.start[1]
        k = self._ring_n % len(self._ring)
        self._ring_sum -= self._ring[k]
        self._ring[k] = (hx / n, hy / n, self._line[0] * ry - self._line[1] * rx)
        self._ring_sum += self._ring[k]
        self._ring_n += 1
        if k == len(self._ring) - 1:
            self._ring_sum = self._ring.sum(axis=0)
        self.heading = math.atan2(self._ring_sum[1], self._ring_sum[0])
        # the head sways with every stroke too: its distance from the line, averaged
        self.cross_track_m = self._ring_sum[2] / min(self._ring_n, len(self._ring))

    def _steer(self) -> float:
        """The turn rate (rad/s, > 0 counter-clockwise) asked from the heading and the distance
        from the line, within what the patterns can give."""
        fb = self.fb
        approach = math.atan(fb.line_gain_per_m * self.cross_track_m)
        approach = max(-fb.max_line_angle_rad, min(fb.max_line_angle_rad, approach))
        goal = self._line_heading - approach
        self.yaw_error = wrap_angle(goal - self.heading)
        dt = self.world.dt_s
        # the integral takes out the style's own turning (a feedforward of the one measured
        # before the swim made it worse: that rate changes as the swimmer gets up to speed)
        asked = fb.heading_gain_per_s * self.yaw_error + fb.heading_integral_per_s2 * (
            self._integral + self.yaw_error * dt)
        total = self.turn_rate_rad_s  # none in a cycle where no pattern is fast enough
        command = asked / total if total > 0 else math.copysign(math.inf, asked or 1.0)
        # integrate only while the command is not saturated (no wind-up)
        if abs(command) < 1.0 or command * self.yaw_error < 0:
            self._integral += self.yaw_error * dt
        self.steer_command = max(-1.0, min(1.0, command))
        return self.steer_command * self.turn_rate_rad_s


def pelvis_heading(world: World) -> float:
    """The pelvis' heading on the water (rad, counter-clockwise from +x)."""
    R = world.data.body(world.body.root.name).xmat
    return math.atan2(R[5], R[2])


@dataclass(frozen=True)
class TurnRates:
    """What :func:`identify_turn_rates` measured: the style's own turn rate and, per pattern,
    the rate (rad/s, > 0 counter-clockwise) at full command and the fraction of the pattern's
    offsets that full command means (1, or less where the whole pattern rolls the swimmer too
    far); ``early_rates_rad_s``, per pattern, the rate over each stroke cycle that starts
    before the fit does (the swimmer getting up to speed), as far as measured."""

    own_rad_s: float
    rates_rad_s: Mapping[str, float]
    scales: Mapping[str, float]
    early_rates_rad_s: Mapping[str, tuple[float, ...]] = field(default_factory=dict)


def identify_turn_rates(make_world: Callable[[], World], style: Style,
                        breathing: Breathing, feedback: Feedback,
                        start_xy_m: tuple[float, float], settle_s: float,
                        measure_s: float, max_roll_rad: float,
                        scales: tuple[float, ...], min_measure_s: float) -> TurnRates:
    """How fast each steering pattern turns this style.

    Short open-loop swims from rest (``make_world`` places a fresh swimmer), balance on: one
    without steering (the style's own turn rate), and per pattern two, the pattern held at
    +scale and at -scale; the turn rate is the heading's slope (a line fitted after
    ``settle_s``, over ``measure_s``), the pattern's half the difference of its two. A swim
    that rolls beyond ``max_roll_rad`` gives the slope measured until then if that is at least
    ``min_measure_s`` long (held open-loop, a pattern that turns the swimmer fast spins it until
    it rolls, which full command never does in the swim); a pattern whose swims roll sooner is
    tried at the next of ``scales``; one that rolls so at every scale gets no rate (0). The same
    swims give the pattern's rate over each stroke cycle that starts before ``settle_s`` (the
    heading's change over the cycle, so the stroke's own yaw cancels; half the difference of
    the two swims'): from rest it can have the other sign.
    """

    def run(steer: tuple[str, float] | None) -> tuple[float | None, list[float]]:
        world = make_world()
        c = Controller(world, style, breathing, (start_xy_m[0] + 10.0, start_xy_m[1]),
                       feedback, start_xy_m, steer=steer or ("", 0.0))
        n_settle = round(settle_s / world.dt_s)
        t = np.empty(round(measure_s / world.dt_s))
        h = np.empty_like(t)
        n = 0  # samples measured
        early: list[float] = []  # the rate over each whole cycle that starts before settle_s
        cycle, t0, h0, unwrapped, last = 0, 0.0, 0.0, 0.0, pelvis_heading(world)
        for step in range(n_settle + len(t)):
            c.update()
            if abs(c.roll_off_rad) > max_roll_rad:
                break
            raw = pelvis_heading(world)
            unwrapped += wrap_angle(raw - last)
            last = raw
            if c.cycle_index != cycle:
                if t0 < settle_s:
                    early.append((unwrapped - h0) / (world.data.time - t0))
                cycle, t0, h0 = c.cycle_index, world.data.time, unwrapped
            if step >= n_settle:
                t[n], h[n] = world.data.time, raw
                n += 1
            world.step()
        # rolled over: the rate measured until then, if long enough (an open-loop swim that
        # turns for seconds rolls as it spins, whatever the pattern), else none
        if n * world.dt_s < min(min_measure_s, measure_s):
            return None, early
        return float(np.polyfit(t[:n], np.unwrap(h[:n]), 1)[0]), early

    own, _ = run(None)
    rates: dict[str, float] = {}
    used: dict[str, float] = {}
    early: dict[str, tuple[float, ...]] = {}
    for name in feedback.patterns:
        rates[name], used[name] = 0.0, 0.0
        for scale in scales:
            (up, up_early), (down, down_early) = run((name, scale)), run((name, -scale))
            if up is not None and down is not None:
                rates[name], used[name] = 0.5 * (up - down), scale
                # as many cycles as both swims measured (one may roll over sooner)
                early[name] = tuple(0.5 * (a - b) for a, b in zip(up_early, down_early,
                                                                  strict=False))
                break
    return TurnRates(own or 0.0, rates, used, early)
