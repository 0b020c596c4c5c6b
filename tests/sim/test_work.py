"""The servos' work (``World.servo_power_w``, the ``servo_work_j`` of a swim, issue 13's
efficiency): the power is the stable PD's torque times the joint speed, computed here from the
model's gains, targets and state another way; it is never negative and it is zero at rest."""

from __future__ import annotations

import numpy as np
import pytest

from sim.body import build_body
from sim.config import SwimmerConfig, WaterConfig
from sim.world import PRONE_QUAT, World


@pytest.fixture(scope="module")
def world():
    w = World(build_body(SwimmerConfig.load()), WaterConfig.load())
    w.place((5.0, 5.0, 0.0), PRONE_QUAT)
    return w


def pd_power_w(w: World) -> float:
    """|tau qdot| summed over the hinges, tau = kp (target - q) clipped to the force range, minus
    the joint damping times qdot (the PD's kv + kp dt), from the model's own numbers."""
    m, d = w.model, w.data
    total = 0.0
    for i in range(m.nu):
        j = m.actuator_trnid[i, 0]
        qa, va = m.jnt_qposadr[j], m.jnt_dofadr[j]
        spring = m.actuator_gainprm[i, 0] * (d.ctrl[i] - d.qpos[qa])
        if m.actuator_forcelimited[i]:
            spring = np.clip(spring, *m.actuator_forcerange[i])
        tau = spring - m.dof_damping[va] * d.qvel[va]
        total += abs(tau * d.qvel[va])
    return total


def test_at_rest_the_servos_do_no_work(world):
    world.data.qvel[:] = 0.0
    world.step(1)  # a step from rest: torques, but no joint speed yet
    assert world.servo_power_w() == 0.0


def test_the_power_is_the_pd_torque_times_the_joint_speed(world):
    rng = np.random.default_rng(0)
    lo, hi = world.target_ranges()
    for _ in range(20):
        world.set_target_vector(lo + (hi - lo) * rng.random(len(lo)))
        world.step(4)
        want = pd_power_w(world)  # this state is the next step's start
        world.step(1)
        p = world.servo_power_w()
        assert p >= 0.0
        assert p == pytest.approx(want, rel=1e-9, abs=1e-12)
    assert p > 0.0


def test_a_swim_reports_its_work_and_distance_per_kilojoule():
    from sim import SwimConfig, simulate

    s = simulate(SwimConfig(style="butterfly", seconds=4.0)).metadata["summary"]
    assert s["servo_work_j"] > 0
    assert s["distance_per_kj"] == pytest.approx(s["distance_m"] / (s["servo_work_j"] / 1000))
