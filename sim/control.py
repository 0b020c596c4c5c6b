"""The swimmer's controller (thesis 3.4): a time-based key-pose state machine driving the PD
servos, the balance (rollErr) and steering (yawErr) feedback at the waist, and breathing.

No "hand of god": the pelvis is free; the controller acts only through the joint servos and the
torso's density.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sim.breathing import Breathing
from sim.style import Style
from sim.world import World

WAIST_ROLL_DOF = "waist_rotation"  # about the trunk's long axis
WAIST_YAW_DOF = "waist_lateral"  # sideways bending: turns the trunk on the water


def wrap_angle(a: float) -> float:
    """An angle in radians brought into [-pi, pi)."""
    return (a + math.pi) % (2 * math.pi) - math.pi


@dataclass(frozen=True)
class FeedbackGains:
    roll_gain: float  # rad of waist rotation per rad of roll error
    yaw_gain: float  # rad of waist lateral bending per rad of heading error
    line_gain_per_m: float  # how hard the goal heading turns back toward the line
    max_roll_offset_rad: float
    max_yaw_offset_rad: float


class Controller:
    """Sets the PD targets and the torso density of ``world`` from time, style and state."""

    def __init__(self, world: World, style: Style, breathing: Breathing,
                 target_xy_m: tuple[float, float], gains: FeedbackGains,
                 start_xy_m: tuple[float, float] | None = None):
        self.world, self.style, self.breathing = world, style, breathing
        self.target = target_xy_m
        self.start = start_xy_m or tuple(world.data.body(world.body.root.name).xpos[:2])
        self.gains = gains
        self.roll_ref = 0.0 if style.orientation == "prone" else math.pi
        m = world.model
        self._roll_dof = WAIST_ROLL_DOF if WAIST_ROLL_DOF in world.joint_names else None
        self._yaw_dof = WAIST_YAW_DOF if WAIST_YAW_DOF in world.joint_names else None
        self._ids = {n: m.joint(n).id for n in (self._roll_dof, self._yaw_dof) if n}
        self._pelvis = world.body.root.name
        self._lungs = world.body.lungs[0] if world.body.lungs else None
        self.pose_index = -1
        self.cycle_index = 0
        self.roll_error = 0.0
        self.yaw_error = 0.0
        self.density = breathing.inhaled_kg_m3
        world.scale_gains(style.gain_scale)
        # each key-pose as a control vector in actuator order; feedback adds to two entries
        order = world.actuator_names
        self._pose_ctrl = [np.array([p[n] for n in order]) for p in style.targets]
        self._act = {n: order.index(n) for n in (self._roll_dof, self._yaw_dof) if n}


    def update(self) -> None:
        """Call before each step: key-pose from the clock, feedback from the state."""
        w, d = self.world, self.world.data
        t = d.time
        states = t / self.style.pose_duration_s
        self.cycle_index = int(states // self.style.n_poses)
        self.pose_index = int(states) % self.style.n_poses
        ctrl = d.ctrl
        ctrl[:] = self._pose_ctrl[self.pose_index]
        roll, _ = w.roll_pitch_deg()
        self.roll_error = wrap_angle(math.radians(roll) - self.roll_ref)
        # heading: the pelvis' long axis on the water (the thesis' head - pelvis would include
        # the waist's own bend, which the steering itself sets, and so hide a drift)
        R = d.body(self._pelvis).xmat
        heading = math.atan2(R[5], R[2])  # standing z axis of the pelvis: (R[0,2], R[1,2])
        # the goal heading follows the line from the start to the target: the line's own
        # heading, turned back toward it by atan(line_gain * the head's distance from it)
        head = d.body("head").xpos
        sx, sy = self.start
        lx, ly = self.target[0] - sx, self.target[1] - sy
        cross = ((head[0] - sx) * ly - (head[1] - sy) * lx) / math.hypot(lx, ly)  # > 0: right
        goal = math.atan2(ly, lx) + math.atan(self.gains.line_gain_per_m * cross)
        self.yaw_error = wrap_angle(goal - heading)
        if self._roll_dof:
            cap = self.gains.max_roll_offset_rad
            # the waist's axis in the world tells which way a positive angle turns the trunk
            sign = math.copysign(1.0, d.xaxis[self._ids[self._roll_dof]][0])
            off = self.gains.roll_gain * self.roll_error * sign
            ctrl[self._act[self._roll_dof]] += max(-cap, min(cap, off))
        if self._yaw_dof:
            # Measured, not derived: a positive waist_lateral angle turns the pelvis' heading
            # clockwise seen from above, prone and supine alike (held +10 degrees: front crawl
            # -1.6 deg/s, backstroke -3.1 deg/s), while the heading vector the thesis used would
            # swing with the bend itself. So a heading error to the left (positive) asks for a
            # negative angle, in joint terms, whatever the orientation.
            cap = self.gains.max_yaw_offset_rad
            off = -self.gains.yaw_gain * self.yaw_error
            ctrl[self._act[self._yaw_dof]] += max(-cap, min(cap, off))
        if self._lungs:
            self.density = self.breathing.density(t)
            w.water.set_density(self._lungs, self.density)
