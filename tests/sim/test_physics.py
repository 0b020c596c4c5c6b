"""The swimmer in water against physical laws: Archimedes, terminal velocity, passive drag,
joint limits, determinism, stability."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest
from scipy.optimize import brentq

from sim.body import build_body
from sim.config import PoolConfig
from sim.errors import SimulationDiverged
from sim.floating import float_swimmer
from sim.pose import load_pose
from sim.world import PRONE_QUAT, World
from tests.sim.boxes import lone_box
from tests.sim.reference import box_corners, submerged_volume


def _water(water_cfg, **kw):
    return water_cfg.model_copy(update=kw)


def _drop_box(water_cfg, density, size=(0.4, 0.4, 0.2), **kw):
    """A box released 0.3 m above the water, tilted 17 degrees."""
    world = World(lone_box(size, density), _water(water_cfg, **kw))
    tilt = np.empty(4)
    mujoco.mju_axisAngle2Quat(tilt, np.array([1.0, 0.3, 0.0]), 0.3)
    world.place((5.0, 0.0, 0.3), tilt)
    return world


@pytest.mark.parametrize("model", ["surface", "thesis"])
def test_half_density_box_floats_half_submerged(water_cfg, model):
    """Dropped, it bobs about Archimedes' draft; quadratic drag damps small motions only slowly
    (no wave radiation is modelled), so the draft is averaged over 20-60 s."""
    world = _drop_box(water_cfg, 500.0, fluid_model=model)
    world.step(round(20.0 / world.dt_s))
    drafts, speeds = [], []
    for _ in range(round(40.0 / world.dt_s)):
        world.step()
        drafts.append(-world.lowest_point_m())
        speeds.append(np.abs(world.data.qvel).max())
    expected = 0.2 * 500.0 / water_cfg.water_density_kg_m3  # Archimedes
    print(f"\n{model}: mean draft {np.mean(drafts):.5f} m, Archimedes {expected:.5f} m")
    assert np.mean(drafts) == pytest.approx(expected, rel=0.02)
    assert np.mean(speeds[-500:]) < 0.05  # coming to rest


def test_denser_box_sinks(water_cfg):
    world = _drop_box(water_cfg, 1100.0)
    world.step(round(8.0 / world.dt_s))
    floor = -water_cfg.pool.depth_m
    assert world.lowest_point_m() == pytest.approx(floor, abs=0.01)  # resting on the floor


@pytest.mark.parametrize("model", ["surface", "thesis"])
def test_sinking_box_reaches_terminal_velocity(water_cfg, model):
    """Weight - buoyancy = drag at the analytic terminal speed of the drag law."""
    side, density = 0.2, 1500.0
    water = _water(water_cfg, fluid_model=model, pool=PoolConfig(length_m=50, width_m=25,
                                                                 depth_m=30.0))
    world = World(lone_box((side,) * 3, density, drag_coefficient=1.0), water)
    world.place((5.0, 0.0, -0.5), (1, 0, 0, 0))
    world.step(round(6.0 / world.dt_s))
    assert world.water.drag_scale[0] == 1.0  # the explicit-step limit is not acting
    speed = -world.data.qvel[2]
    rho, g, v = water.water_density_kg_m3, water.gravity_m_s2, water.voxels_per_axis
    net_weight = (density - rho) * side**3 * g
    if model == "surface":
        # pressure on the bottom face (C_d = 1) and friction on the four sides
        area = side**2 * (1.0 + 4 * water.surface_drag.skin_friction_coefficient)
    else:
        # v^3 voxels of area (side / v)^2 each: a total of v side^2
        area = water.thesis_drag.drag_coefficient * v * side**2
    terminal = math.sqrt(2 * net_weight / (rho * area))
    print(f"\n{model}: terminal speed {speed:.4f} m/s, analytic {terminal:.4f} m/s")
    assert speed == pytest.approx(terminal, rel=0.05)
    assert world.data.qvel[:2] == pytest.approx([0, 0], abs=1e-6)  # fell straight


def _analytic_waterline_shift(world: World) -> float:
    """How far (m) the body, frozen in its current pose, must rise for Archimedes to hold
    exactly: sum of rho_f g V_seg * (exact submerged fraction of its box) = m g."""
    rho = world.water_cfg.water_density_kg_m3
    boxes = []
    for seg in world.body.segments:
        b = world.data.body(seg.name)
        R = b.xmat.reshape(3, 3)
        corners = box_corners(b.xpos + R @ np.asarray(seg.center_m), R,
                              np.asarray(seg.half_size_m))
        boxes.append((corners, seg.volume_m3 / seg.box_volume_m3))

    def excess(dz):
        shifted = sum(scale * submerged_volume(c + np.array([0.0, 0.0, dz])) for c, scale in boxes)
        return rho * shifted - world.body.mass_kg

    return brentq(excess, -1.0, 1.0, xtol=1e-6)


def test_relaxed_swimmer_waterline_is_archimedes(water_cfg, body):
    world = World(body, water_cfg)
    result = float_swimmer(body, water_cfg, 20.0, world=world)
    shifts = []
    for _ in range(10):  # sample the (slowly decaying) bobbing
        world.step(10)
        shifts.append(_analytic_waterline_shift(world))
    shift = float(np.mean(shifts))
    print(f"\nrelaxed swimmer: draft {result.draft_m:.4f} m, analytic waterline "
          f"{shift * 1000:+.1f} mm away, pitch {result.pitch_deg:.1f} deg")
    assert abs(shift) <= 0.03 * result.draft_m


@pytest.mark.parametrize("lungs, pose", [("human", "streamline"), ("thesis", "relaxed")])
def test_rolled_swimmer_rights_itself(water_cfg, swimmer_cfg, lungs, pose):
    """Released rolled 20 degrees, the prone swimmer's buoyancy rolls it back level: in
    streamline, its swimming attitude, at the human float (4% above water); the thesis' more
    buoyant body (16% above) also with its arms hanging relaxed. (Relaxed, the human float turns
    over and back: with so little above water its waterplane gives little righting moment.)"""
    body = build_body(swimmer_cfg.model_copy(update={"lungs_preset": lungs}))
    world = World(body, water_cfg)
    roll = np.empty(4)
    mujoco.mju_axisAngle2Quat(roll, np.array([1.0, 0.0, 0.0]), math.radians(20))
    quat = np.empty(4)
    mujoco.mju_mulQuat(quat, roll, np.array(PRONE_QUAT))
    world.place((10.0, 0.0, 0.0), quat, load_pose(body, pose))
    assert world.roll_pitch_deg()[0] == pytest.approx(20.0, abs=1e-6)
    world.step(round(20.0 / world.dt_s))
    rolls = []
    for _ in range(round(10.0 / world.dt_s)):
        world.step()
        rolls.append(world.roll_pitch_deg()[0])
    print(f"\nrolled 20 deg: after 20-30 s roll {np.mean(rolls):+.2f} deg on average, "
          f"at most {np.abs(rolls).max():.2f}")
    assert abs(np.mean(rolls)) < 1.0
    assert np.abs(rolls).max() < 5.0


def test_towed_streamlined_swimmer_feels_passive_drag(water_cfg, body):
    """Narita et al. 2017 (J Biomech 54:123): passive drag ~ 23.5 v^2 N. The swimmer, held in
    streamline at its floating height and attitude, is moved at v along the lane."""
    streamline = load_pose(body, "streamline")
    world = World(body, water_cfg)
    world.place((10.0, 0.0, 0.0), PRONE_QUAT, streamline)
    world.step(round(15.0 / world.dt_s))  # settle at the floating height
    m, d = world.model, world.data
    qpos = d.qpos.copy()
    drags = {}
    for v in (1.0, 1.5, 2.0):
        d.qpos[:] = qpos
        d.qvel[:] = 0.0
        d.qvel[m.joint("root").dofadr[0]] = v  # towed: every segment moves at v along x
        mujoco.mj_forward(m, d)
        world.water.apply(d)
        assert np.all(world.water.drag_scale == 1.0)  # the explicit-step limit is not acting
        b = world.water.breakdown()
        drags[v] = -(b.force(term="pressure")[0] + b.force(term="friction")[0])
    print("\ntowed streamline: " + ", ".join(
        f"{v} m/s: {f:.1f} N ({f / (23.5 * v * v):.2f} x 23.5 v^2)" for v, f in drags.items()))
    for v, f in drags.items():
        assert 23.5 * v * v / 1.5 <= f <= 23.5 * v * v * 1.5


def _random_actuation(world: World, seconds: float, seed: int) -> np.ndarray:
    """PD targets drawn uniformly within each joint's range, new ones every 0.25 s."""
    rng = np.random.default_rng(seed)
    d = world.data
    world.place((10.0, 0.0, 0.0), PRONE_QUAT, load_pose(world.body, "relaxed"))
    lo, hi = world.target_ranges()
    every = round(0.25 / world.dt_s)
    qpos = []
    for _ in range(round(seconds / world.dt_s / every)):
        world.set_target_vector(rng.uniform(lo, hi))
        for _ in range(every):
            world.step()
            qpos.append(d.qpos.copy())
    return np.array(qpos)


def test_joint_limits_hold_and_no_warnings_under_random_targets(water_cfg, body):
    """10 s of random PD targets, new every 0.25 s. MuJoCo's joint limits are soft constraints
    (time constant 2 dt): an arm slamming into its limit at full speed goes a little past it,
    under 3 degrees, and comes back. (The shoulders' ball joints have no MuJoCo limit: their
    targets are held within the ranges instead.)"""
    world = World(body, water_cfg)
    qpos = _random_actuation(world, 10.0, seed=7)
    m = world.model
    worst = 0.0
    for dof in (d for s in body.segments if not s.ball for d in s.dofs):
        j = m.joint(dof.name)
        q = qpos[:, j.qposadr[0]]
        lo, hi = dof.range_rad
        worst = max(worst, lo - q.min(), q.max() - hi)
    print(f"\nworst joint-limit overshoot: {math.degrees(worst):.2f} deg")
    assert math.degrees(worst) < 3.0
    assert world.warnings() == {}


def test_same_config_gives_bit_identical_trajectories(water_cfg, body):
    a = _random_actuation(World(body, water_cfg), 2.0, seed=3)
    b = _random_actuation(World(body, water_cfg), 2.0, seed=3)
    assert np.array_equal(a, b)
    c = _random_actuation(World(body, water_cfg), 2.0, seed=4)
    assert not np.array_equal(a, c)


def test_joint_set_does_not_change_the_float(water_cfg, swimmer_cfg, body):
    """The joint sets differ in hinges, not in masses or shapes: the relaxed swimmer floats the
    same with either (the extra hinges of `human` rest at 0)."""
    human = float_swimmer(body, water_cfg, 5.0)
    thesis = float_swimmer(build_body(swimmer_cfg, "thesis"), water_cfg, 5.0)
    assert thesis.draft_m == pytest.approx(human.draft_m, rel=1e-6)
    assert thesis.pitch_deg == pytest.approx(human.pitch_deg, abs=1e-4)


def test_non_finite_water_force_raises(water_cfg, body):
    world = World(body, water_cfg)
    world.place((10.0, 0.0, 0.0))
    world.step(3)
    world.water.volume[world.water.tables.names.index("l_calf")] = math.nan
    with pytest.raises(SimulationDiverged, match=r"at step 3 \(t = 0\.030 s\) in body 'l_calf': "
                                                 r"the water force on it is not finite"):
        world.step()


def test_divergence_raises_with_step_and_body(water_cfg, body):
    world = World(body, water_cfg)
    world.place((10.0, 0.0, 0.0))
    world.step(5)
    world.data.qvel[world.model.joint("l_elbow_flexion").dofadr[0]] = math.inf
    with pytest.raises(SimulationDiverged, match=r"at step 5 \(t = 0\.050 s\) in body "
                                                 r"'l_forearm'"):
        world.step(10)
