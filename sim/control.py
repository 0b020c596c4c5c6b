"""The swimmer's controller (thesis 3.4): a time-based key-pose state machine driving the PD
servos, the balance (rollErr) and steering (yawErr) feedback at the waist, and breathing.

No "hand of god": the pelvis is free; the controller acts only through the joint servos and the
torso's density.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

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
    max_offset_rad: float


class Controller:
    """Sets the PD targets and the torso density of ``world`` from time, style and state."""

    def __init__(self, world: World, style: Style, breathing: Breathing,
                 target_xy_m: tuple[float, float], gains: FeedbackGains):
        self.world, self.style, self.breathing = world, style, breathing
        self.target = target_xy_m
        self.gains = gains
        self.roll_ref = 0.0 if style.orientation == "prone" else math.pi
        m = world.model
        self._roll_dof = WAIST_ROLL_DOF if WAIST_ROLL_DOF in world.joint_names else None
        self._yaw_dof = WAIST_YAW_DOF if WAIST_YAW_DOF in world.joint_names else None
        self._ids = {n: m.joint(n).id for n in (self._roll_dof, self._yaw_dof) if n}
        self._pelvis = world.body.root.name
        self._head = "head"
        self._lungs = world.body.lungs[0] if world.body.lungs else None
        self.pose_index = -1
        self.cycle_index = 0
        self.roll_error = 0.0
        self.yaw_error = 0.0
        self.density = breathing.inhaled_kg_m3
        world.scale_gains(style.gain_scale)

    def update(self) -> None:
        """Call before each step: key-pose from the clock, feedback from the state."""
        w, d = self.world, self.world.data
        t = d.time
        states = t / self.style.pose_duration_s
        self.cycle_index = int(states // self.style.n_poses)
        self.pose_index = int(states) % self.style.n_poses
        targets = dict(self.style.targets[self.pose_index])
        roll, _ = w.roll_pitch_deg()
        self.roll_error = wrap_angle(math.radians(roll) - self.roll_ref)
        head = d.body(self._head).xpos
        pelvis = d.body(self._pelvis).xpos
        heading = math.atan2(head[1] - pelvis[1], head[0] - pelvis[0])
        goal = math.atan2(self.target[1] - pelvis[1], self.target[0] - pelvis[0])
        self.yaw_error = wrap_angle(goal - heading)
        cap = self.gains.max_offset_rad
        if self._roll_dof:
            # the waist's axis in the world tells which way a positive angle turns the trunk
            sign = math.copysign(1.0, d.xaxis[self._ids[self._roll_dof]][0])
            off = self.gains.roll_gain * self.roll_error * sign
            targets[self._roll_dof] += max(-cap, min(cap, off))
        if self._yaw_dof:
            sign = math.copysign(1.0, d.xaxis[self._ids[self._yaw_dof]][2])
            off = self.gains.yaw_gain * self.yaw_error * sign
            targets[self._yaw_dof] += max(-cap, min(cap, off))
        w.set_targets(targets)
        if self._lungs:
            self.density = self.breathing.density(t)
            w.water.set_density(self._lungs, self.density)

