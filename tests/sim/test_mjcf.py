"""The generated MuJoCo model: names, gains, and left-right symmetry of its kinematics."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from sim.body import build_body
from sim.mjcf import build_model
from sim.world import World


@pytest.mark.parametrize("joint_set", ["human", "thesis"])
def test_mirrored_joint_angles_give_mirrored_bodies(swimmer_cfg, water_cfg, joint_set):
    """Equal angles on both sides (central joints bent only in flexion) put every right site and
    segment at the mirror image (y -> -y) of its left twin, with mirrored orientation."""
    body = build_body(swimmer_cfg, joint_set)
    world = World(body, water_cfg)
    d = world.data
    rng = np.random.default_rng(0)
    for _ in range(5):
        angles = {}
        for dof in body.dofs:
            if dof.name.startswith("r_"):
                continue
            lo, hi = dof.range_rad
            q = rng.uniform(lo, hi) if dof.name.startswith("l_") or "flexion" in dof.name \
                else 0.0
            for name in (dof.name, "r_" + dof.name[2:]) if dof.name.startswith("l_") \
                    else (dof.name,):
                angles[name] = q
        world.place((0.0, 0.0, 1.0), (1.0, 0.0, 0.0, 0.0), angles)
        M = np.diag([1.0, -1.0, 1.0])
        for kp in body.keypoints:
            if kp.name.startswith("l_"):
                left, right = d.site(kp.name).xpos - (0, 0, 1), d.site("r_" + kp.name[2:]).xpos
                assert right - (0, 0, 1) == pytest.approx(M @ left, abs=1e-12), kp.name
        for seg in body.segments:
            if seg.name.startswith("l_"):
                Rl = d.body(seg.name).xmat.reshape(3, 3)
                Rr = d.body("r_" + seg.name[2:]).xmat.reshape(3, 3)
                assert Rr == pytest.approx(M @ Rl @ M, abs=1e-12), seg.name


@pytest.mark.parametrize("ball", [False, True])
def test_servo_gains_scale_with_distal_mass(swimmer_cfg, water_cfg, ball):
    body = _with_ball(swimmer_cfg, ball)
    m, _ = build_model(body, water_cfg)
    distal = sum(body.segment(s).mass_kg for s in ("l_upper_arm", "l_forearm", "l_hand"))
    forearm = distal - body.segment("l_upper_arm").mass_kg
    assert m.actuator("l_elbow_flexion").gainprm[0] == pytest.approx(body.kp_per_kg * forearm)
    dt = water_cfg.timestep_s
    if ball:  # the same stable PD's damping on each of the ball's three DOFs
        shoulder = m.joint("l_shoulder")
        assert m.dof_damping[shoulder.dofadr[0]:shoulder.dofadr[0] + 3] == pytest.approx(
            [(body.kv_per_kg + body.kp_per_kg * dt) * distal] * 3)
    else:
        assert m.actuator("l_shoulder_flexion").gainprm[0] == pytest.approx(
            body.kp_per_kg * distal)
    hand = body.segment("l_hand").mass_kg
    assert m.actuator("l_wrist_flexion").gainprm[0] == pytest.approx(body.kp_per_kg * hand)
    # stable PD: the joint's damping is kv + kp dt
    assert m.joint("l_wrist_flexion").damping[0] == pytest.approx(
        (body.kv_per_kg + body.kp_per_kg * dt) * hand)
    assert m.actuator("l_knee_flexion").forcerange[1] == 150.0


def _with_ball(swimmer_cfg, ball: bool):
    joints = dict(swimmer_cfg.joints)
    joints["shoulder"] = joints["shoulder"].model_copy(update={"ball": ball})
    return build_body(swimmer_cfg.model_copy(update={"joints": joints}))


@pytest.mark.parametrize("ball", [False, True])
def test_everything_is_named(swimmer_cfg, water_cfg, ball):
    body = _with_ball(swimmer_cfg, ball)
    m, _ = build_model(body, water_cfg)
    assert {m.body(i).name for i in range(1, m.nbody)} == {s.name for s in body.segments}
    assert {m.site(i).name for i in range(m.nsite)} == {k.name for k in body.keypoints}
    balls = {s.joint_name: s for s in body.segments if s.ball}
    assert set(balls) == ({"l_shoulder", "r_shoulder"} if ball else set())
    hinges = {d.name for d in body.dofs} - {d.name for s in balls.values() for d in s.dofs}
    assert {m.actuator(i).name for i in range(m.nu)} == hinges
    assert all(m.jnt_type[m.joint(n).id] == mujoco.mjtJoint.mjJNT_BALL for n in balls)
