"""The generated MuJoCo model: names, gains, and left-right symmetry of its kinematics."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from sim.body import build_body
from sim.mjcf import build_model


@pytest.mark.parametrize("joint_set", ["human", "thesis"])
def test_mirrored_joint_angles_give_mirrored_bodies(swimmer_cfg, water_cfg, joint_set):
    """Equal angles on both sides (central joints bent only in flexion) put every right site and
    segment at the mirror image (y -> -y) of its left twin, with mirrored orientation."""
    body = build_body(swimmer_cfg, joint_set)
    m, _ = build_model(body, water_cfg)
    d = mujoco.MjData(m)
    rng = np.random.default_rng(0)
    for _ in range(5):
        d.qpos[:] = m.qpos0
        for dof in body.dofs:
            if dof.name.startswith("r_"):
                continue
            lo, hi = dof.range_rad
            q = rng.uniform(lo, hi) if dof.name.startswith("l_") or "flexion" in dof.name \
                else 0.0
            for name in (dof.name, "r_" + dof.name[2:]) if dof.name.startswith("l_") \
                    else (dof.name,):
                d.qpos[m.joint(name).qposadr[0]] = q
        mujoco.mj_kinematics(m, d)
        M = np.diag([1.0, -1.0, 1.0])
        for kp in body.keypoints:
            if kp.name.startswith("l_"):
                left, right = d.site(kp.name).xpos, d.site("r_" + kp.name[2:]).xpos
                assert right == pytest.approx(M @ left, abs=1e-12), kp.name
        for seg in body.segments:
            if seg.name.startswith("l_"):
                Rl = d.body(seg.name).xmat.reshape(3, 3)
                Rr = d.body("r_" + seg.name[2:]).xmat.reshape(3, 3)
                assert Rr == pytest.approx(M @ Rl @ M, abs=1e-12), seg.name


def test_servo_gains_scale_with_distal_mass(body, water_cfg):
    m, _ = build_model(body, water_cfg)
    distal = sum(body.segment(s).mass_kg for s in ("l_upper_arm", "l_forearm", "l_hand"))
    assert m.actuator("l_shoulder_flexion").gainprm[0] == pytest.approx(body.kp_per_kg * distal)
    hand = body.segment("l_hand").mass_kg
    assert m.actuator("l_wrist_flexion").gainprm[0] == pytest.approx(body.kp_per_kg * hand)
    # stable PD: the joint's damping is kv + kp dt
    dt = water_cfg.timestep_s
    assert m.joint("l_wrist_flexion").damping[0] == pytest.approx(
        (body.kv_per_kg + body.kp_per_kg * dt) * hand)
    assert m.actuator("l_knee_flexion").forcerange[1] == 150.0


def test_everything_is_named(body, water_cfg):
    m, _ = build_model(body, water_cfg)
    assert {m.body(i).name for i in range(1, m.nbody)} == {s.name for s in body.segments}
    assert {m.site(i).name for i in range(m.nsite)} == {k.name for k in body.keypoints}
    assert {m.actuator(i).name for i in range(m.nu)} == {d.name for d in body.dofs}
