"""The water kernels held to physical invariants and to references computed another way."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from sim import fluid
from sim.config import WaterConfig
from sim.world import World
from tests.sim.boxes import lone_box
from tests.sim.reference import box_corners, submerged_volume, surface_drag_brute_force

RHO = 996.6
G = 9.81


def _water(water_cfg: WaterConfig, **kw) -> WaterConfig:
    return water_cfg.model_copy(update=kw)


def _random_rotation(rng) -> np.ndarray:
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    R = np.empty(9)
    mujoco.mju_quat2Mat(R, q)
    return R.reshape(3, 3)


def _set_state(world: World, rng, depth=(-0.3, 0.3), speed=2.0, spin=3.0) -> None:
    """Random pose and velocity of every joint and of the root (seeded)."""
    m, d = world.model, world.data
    mujoco.mj_resetData(m, d)
    root = m.joint("root")
    q = root.qposadr[0]
    d.qpos[q:q + 3] = (5.0, 0.0, rng.uniform(*depth))
    quat = rng.normal(size=4)
    d.qpos[q + 3:q + 7] = quat / np.linalg.norm(quat)
    for i in range(m.njnt):
        if m.jnt_type[i] == mujoco.mjtJoint.mjJNT_HINGE:
            lo, hi = m.jnt_range[i]
            d.qpos[m.jnt_qposadr[i]] = rng.uniform(lo, hi)
    dof = root.dofadr[0]
    d.qvel[:] = rng.normal(scale=spin, size=m.nv)
    d.qvel[dof:dof + 3] = rng.normal(scale=speed, size=3)
    mujoco.mj_forward(m, d)


@pytest.mark.parametrize("n", [1, 2, 5, 8, 32])
def test_column_sums_match_brute_force(n):
    rng = np.random.default_rng(n)
    for _ in range(300):
        q0, q1 = rng.normal(scale=2.0), rng.normal(scale=1.0) * rng.choice([1e-13, 0.1, 1, 5])
        m = np.arange(n)
        k = np.clip(q0 + q1 * m, 0, 1)
        got = fluid.column_fraction_sums(q0, q1, n)
        assert got == pytest.approx((k.sum(), (m * k).sum()), rel=1e-10, abs=1e-9)


def test_buoyancy_matches_per_voxel_brute_force(water_cfg):
    """Closed-form column sums = summing every voxel's rho g V_vox k, force and torque."""
    box = lone_box((0.3, 0.5, 0.2), 700.0)
    v = 7
    world = World(box, _water(water_cfg, voxels_per_axis=v))
    rng = np.random.default_rng(1)
    seg = box.segments[0]
    half = np.asarray(seg.half_size_m)
    for _ in range(20):
        _set_state(world, rng, depth=(-0.2, 0.2), speed=0, spin=0)
        world.water.apply(world.data)
        b = world.data.body(seg.name)
        R = b.xmat.reshape(3, 3)
        # every voxel centre, its vertical half extent and submerged fraction
        g = (2 * np.arange(v) + 1) / v - 1
        local = np.stack(np.meshgrid(g, g, g, indexing="ij"), -1).reshape(-1, 3) * half
        world_p = b.xpos + local @ R.T
        hz = np.abs(R[2]) @ (half / v)
        k = np.clip(0.5 - world_p[:, 2] / (2 * hz), 0, 1)
        f = RHO * G * seg.volume_m3 / v**3 * k
        force = np.array([0, 0, f.sum()])
        torque = np.cross(world_p - b.xipos, np.outer(f, [0, 0, 1])).sum(axis=0)
        w = world.water.breakdown()
        assert w.force(seg.name, "buoyancy") == pytest.approx(force, abs=1e-9)
        assert w.torque(seg.name, "buoyancy") == pytest.approx(torque, abs=1e-9)


def test_archimedes_submerged_and_partly(water_cfg):
    """Buoyancy = weight of displaced water: exact when submerged; for an axis-aligned box
    partly in water exact too (voxel slabs), and close to exact clipping when tilted."""
    box = lone_box((0.4, 0.3, 0.2), 500.0)
    seg = box.segments[0]
    world = World(box, _water(water_cfg, voxels_per_axis=16))
    m, d = world.model, world.data
    rng = np.random.default_rng(2)
    for z, tilt in [(-1.0, False), (-0.03, False), (0.05, False), (0.0, True), (-0.05, True)]:
        mujoco.mj_resetData(m, d)
        d.qpos[:3] = (5, 0, z)
        if tilt:
            mujoco.mju_mat2Quat(quat := np.empty(4), _random_rotation(rng).ravel())
            d.qpos[3:7] = quat
        mujoco.mj_forward(m, d)
        world.water.apply(d)
        b = d.body(seg.name)
        corners = box_corners(b.xpos, b.xmat.reshape(3, 3), np.asarray(seg.half_size_m))
        exact = RHO * G * submerged_volume(corners)
        got = world.water.breakdown().force(seg.name, "buoyancy")[2]
        assert got == pytest.approx(exact, rel=0.02 if tilt else 1e-9, abs=1e-9)


@pytest.mark.parametrize("model", ["surface", "thesis"])
def test_zero_velocity_gives_zero_drag(water_cfg, body, model):
    world = World(body, _water(water_cfg, fluid_model=model))
    rng = np.random.default_rng(3)
    _set_state(world, rng, speed=0.0, spin=0.0)
    world.water.apply(world.data)
    w = world.water.wrench
    assert np.abs(w[:, fluid.PRESSURE:]).max() == 0.0
    assert np.abs(w[:, fluid.BUOYANCY]).max() > 0.0


@pytest.mark.parametrize("model", ["surface", "thesis"])
def test_drag_never_adds_energy(water_cfg, body, model):
    """Drag power sum(F . v_com + tau . w) <= 0 over the segments, for random states."""
    world = World(body, _water(water_cfg, fluid_model=model))
    m, d = world.model, world.data
    rng = np.random.default_rng(4)
    vel = np.empty(6)
    for _ in range(50):
        _set_state(world, rng)
        world.water.apply(d)
        power = 0.0
        for i, name in enumerate(world.water.tables.names):
            mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_BODY, m.body(name).id, vel, 0)
            wrench = world.water.wrench[i, fluid.PRESSURE:].sum(axis=0)
            p = wrench[:3] @ vel[3:] + wrench[3:] @ vel[:3]
            assert p <= 1e-9, (name, p)
            power += p
        if np.abs(world.water.wrench[:, fluid.BUOYANCY]).max() > 0:  # some of it in the water
            assert power < 0


def _box_drag(water_cfg, model, v, vel_local, spin_local, quat=(1, 0, 0, 0)):
    box = lone_box((0.5, 0.2, 0.1), 1000.0, drag_coefficient=1.0)
    world = World(box, _water(water_cfg, fluid_model=model, voxels_per_axis=v))
    world.water.limit_dt_s = 0.0  # the drag law alone, without the explicit-step limit
    d = world.data
    d.qpos[:7] = (5, 0, -1.0, *quat)
    d.qvel[:3] = vel_local  # free joint: linear velocity in world, angular in local frame
    d.qvel[3:6] = spin_local
    mujoco.mj_forward(world.model, d)
    world.water.apply(d)
    w = world.water.wrench[0, fluid.PRESSURE:].sum(axis=0)
    return w[:3], w[3:]


def test_surface_drag_is_resolution_independent(water_cfg):
    """A tumbling box: the drag force agrees within 5% from 2 to 16 patches per edge. The
    torque of a spinning box needs finer patches (midpoint rule over a quadratic): within 5%
    from 8 on (at 2 it is ~25% low, at 4 ~7%)."""
    quat = np.array([0.9, 0.2, -0.3, 0.25])
    quat /= np.linalg.norm(quat)
    got = {v: _box_drag(water_cfg, "surface", v, (1.2, -0.4, 0.3), (0.8, -1.5, 2.0), quat)
           for v in (2, 4, 8, 16)}
    f16, t16 = got[16]
    for v, (f, t) in got.items():
        assert np.linalg.norm(f - f16) <= 0.05 * np.linalg.norm(f16), v
        if v >= 8:
            assert np.linalg.norm(t - t16) <= 0.05 * np.linalg.norm(t16), v


def test_surface_drag_matches_patch_by_patch_numpy(water_cfg, body):
    """The kernel (segment frame, rows, closed-form torques) against a plain world-frame numpy
    loop over every patch, on the articulated swimmer in random, partly submerged states."""
    world = World(body, _water(water_cfg, voxels_per_axis=3))
    world.water.limit_dt_s = 0.0
    m, d = world.model, world.data
    t = world.water.tables
    rng = np.random.default_rng(5)
    vel = np.empty(6)
    for _ in range(4):
        _set_state(world, rng, depth=(-0.4, 0.2))
        world.water.apply(d)
        for i, name in enumerate(t.names):
            b = d.body(name)
            mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_BODY, b.id, vel, 0)
            R = b.xmat.reshape(3, 3)
            # vel is at the COM: shift it to the frame origin for the reference
            v_origin = vel[3:] + np.cross(vel[:3], b.xpos - b.xipos)
            ref = surface_drag_brute_force(
                b.xpos + R @ t.center[i], R, t.half[i], 3, v_origin, vel[:3], b.xpos, b.xipos,
                t.open_[i], RHO, t.cd[i], water_cfg.surface_drag.skin_friction_coefficient)
            got = world.water.wrench[i, fluid.PRESSURE:]
            assert got == pytest.approx(ref, rel=1e-9, abs=1e-9), name


def test_surface_drag_in_translation_is_the_flat_plate_law(water_cfg):
    """Translating box: sum over faces of 1/2 rho C_d A (n.u)^2 on leading faces plus friction
    1/2 rho C_f A |u_t| u_t on every face, computed face by face here."""
    u = np.array([1.1, -0.5, 0.7])
    f, t = _box_drag(water_cfg, "surface", 3, u, (0, 0, 0))
    size = np.array([0.5, 0.2, 0.1])
    cf = water_cfg.surface_drag.skin_friction_coefficient
    want = np.zeros(3)
    for a in range(3):
        area = np.prod(size) / size[a]
        for s in (1, -1):
            n = np.zeros(3)
            n[a] = s
            un = n @ u
            if un > 0:
                want -= n * 0.5 * RHO * 1.0 * area * un**2
            ut = u - un * n
            want -= 0.5 * RHO * cf * area * np.linalg.norm(ut) * ut
    assert f == pytest.approx(want, rel=1e-9)
    assert t == pytest.approx(np.zeros(3), abs=1e-9)  # symmetric box: no torque about its COM


def test_thesis_drag_grows_linearly_with_voxels(water_cfg):
    """As published, the summed voxel area grows as v (v^3 voxels of area ~1/v^2)."""
    u = (1.0, 0.3, -0.2)
    f2 = np.linalg.norm(_box_drag(water_cfg, "thesis", 2, u, (0, 0, 0))[0])
    for v in (4, 8, 16):
        fv = np.linalg.norm(_box_drag(water_cfg, "thesis", v, u, (0, 0, 0))[0])
        assert fv / f2 == pytest.approx(v / 2, rel=1e-9)


def test_thesis_drag_is_the_published_formula(water_cfg):
    u = np.array([0.6, 0.0, 0.0])
    f, _ = _box_drag(water_cfg, "thesis", 4, u, (0, 0, 0))
    edges = np.array([0.5, 0.2, 0.1]) / 4
    area = edges[0] * edges[1]
    cd = water_cfg.thesis_drag.drag_coefficient
    assert f == pytest.approx(-0.5 * RHO * cd * area * 0.6 * u * 4**3, rel=1e-9)


def test_covered_patches_at_joints(body, water_cfg):
    """The pelvis top lies under the torso, the torso bottom over the pelvis only where they
    meet; a hanging arm does not cover the torso's side."""
    world = World(body, water_cfg)
    t = world.water.tables
    v = water_cfg.voxels_per_axis
    cov = dict(zip(t.names, t.covered, strict=True))
    assert cov["pelvis"][4].all()  # face +z: pelvis top
    assert 0 < cov["torso"][5].mean() < 1  # face -z: torso bottom, partly
    assert not cov["torso"][2].any() and not cov["torso"][3].any()  # sides: +y, -y
    assert cov["l_calf"][4].mean() > 0.5 and cov["l_thigh"][5].mean() > 0.5  # knee
    assert not cov["l_hand"][5].any()  # fingertips
    assert t.covered.shape == (15, 6, v, v)


def test_kernel_flags_non_finite_state(water_cfg, body):
    world = World(body, water_cfg)
    world.place((5, 0, 0))
    world.data.cvel[world.model.body("l_forearm").id, 3] = math.nan
    bad = world.water.apply(world.data)
    assert world.water.tables.names[bad] == "l_forearm"


def test_drag_limit_takes_no_more_than_the_kinetic_energy(water_cfg):
    """The thesis law at v = 16 on a fast light box: unlimited, one explicit step would remove
    more kinetic energy than the box has; the limit scales drag to exactly that energy."""
    box = lone_box((0.2, 0.1, 0.05), 1000.0)
    world = World(box, _water(water_cfg, fluid_model="thesis", voxels_per_axis=16))
    d = world.data
    d.qpos[:7] = (5, 0, -1.0, 1, 0, 0, 0)
    d.qvel[:3] = (3.0, 0.0, 0.0)
    mujoco.mj_forward(world.model, d)
    world.water.limit_dt_s = 0.0
    world.water.apply(d)
    free = world.water.wrench[0, fluid.PRESSURE, 0]
    world.water.limit_dt_s = dt = world.dt_s
    world.water.apply(d)
    limited = world.water.wrench[0, fluid.PRESSURE, 0]
    kinetic = 0.5 * world.water.mass_eff[0] * 3.0**2
    assert -free * 3.0 * dt > kinetic  # would overshoot
    assert -limited * 3.0 * dt == pytest.approx(kinetic)
    assert world.water.drag_scale[0] == pytest.approx(limited / free)
