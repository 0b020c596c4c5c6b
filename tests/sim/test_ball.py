"""The shoulder's ball joint (``ball: true`` in swimmer.yaml): its Euler angles mean what three
hinges' would, and its PD moves the arm the short way, where the hinges swing it through the
gimbal pole."""

from __future__ import annotations

import itertools
import math

import mujoco
import numpy as np
import pytest

from sim import SwimConfig, simulate
from sim.ball import check_axes, euler_to_quat, quat_to_euler
from sim.body import build_body
from sim.config import WaterConfig, sample_configs_dir
from sim.world import PRONE_QUAT, World

SHOULDER = ("l_shoulder_flexion", "l_shoulder_abduction", "l_shoulder_rotation")


def _shoulder(swimmer_cfg, ball: bool):
    """The swimmer with the shoulder as one ball joint, or as three hinges (the Euler chain)."""
    joints = dict(swimmer_cfg.joints)
    joints["shoulder"] = joints["shoulder"].model_copy(update={"ball": ball})
    return build_body(swimmer_cfg.model_copy(update={"joints": joints}))


@pytest.fixture(scope="module")
def ball_body(swimmer_cfg):
    return _shoulder(swimmer_cfg, True)


@pytest.fixture(scope="module")
def hinged(swimmer_cfg):
    return _shoulder(swimmer_cfg, False)


def test_angles_come_back_from_the_orientation(ball_body):
    seg = ball_body.segment("l_upper_arm")
    axes, ranges = [d.axis for d in seg.dofs], [d.range_rad for d in seg.dofs]
    rng = np.random.default_rng(0)
    lo, hi = np.array(ranges).T
    angles = rng.uniform(lo, hi, size=(500, 3))
    angles = angles[np.abs(np.cos(angles[:, 1])) > 0.05]  # away from the pole (abduction 90)
    quats = np.array([euler_to_quat(axes, a) for a in angles])
    back = quat_to_euler(axes, quats, ranges)
    # the same orientation, and within the ranges (the other Euler triple may be the one given
    # where both lie in range)
    again = np.array([euler_to_quat(axes, a) for a in back])
    dots = np.abs(np.einsum("ij,ij->i", quats, again))
    assert dots == pytest.approx(1.0, abs=1e-9)
    assert (back >= lo - 1e-9).all() and (back <= hi + 1e-9).all()
    unique = (back[:, 1] < math.pi / 2) == (angles[:, 1] < math.pi / 2)
    assert back[unique] == pytest.approx(angles[unique], abs=1e-9)


def test_axes_must_be_coordinate_axes():
    with pytest.raises(ValueError, match=r"coordinate axes like \[0, 1, 0\] \(got \[0.6, 0.8"):
        check_axes([(0.6, 0.8, 0.0), (1, 0, 0), (0, 0, 1)])
    with pytest.raises(ValueError, match="three different axes"):
        check_axes([(0, 1, 0), (0, -1, 0), (0, 0, 1)])


def test_ball_and_hinges_put_the_arm_in_the_same_place(water_cfg, ball_body, hinged):
    """The same angles by name give the same sites with a ball joint as with the hinge chain,
    and read back as the same angles."""
    body = ball_body
    ball, hinges = World(body, water_cfg), World(hinged, water_cfg)
    assert ball.ball_joints == ["l_shoulder", "r_shoulder"] and hinges.ball_joints == []
    rng = np.random.default_rng(1)
    for _ in range(20):
        angles = {d.name: rng.uniform(*d.range_rad) for d in body.dofs}
        for w in (ball, hinges):
            w.place((5.0, 0.0, -0.5), PRONE_QUAT, angles)
        for k in body.keypoints:
            assert ball.data.site(k.name).xpos == pytest.approx(
                hinges.data.site(k.name).xpos, abs=1e-9), k.name
        got = ball.joint_angles()
        q = [euler_to_quat([d.axis for d in body.segment("l_upper_arm").dofs],
                           [a[n] for n in SHOULDER]) for a in (got, angles)]
        assert abs(q[0] @ q[1]) == pytest.approx(1.0, abs=1e-9)


def _arm_path_deg(world: World, start: dict, end: dict, seconds: float = 1.5) -> tuple:
    """Swing the left arm from ``start`` to ``end`` (targets stepped at t = 0, swimmer at
    rest in the water): the angle the upper arm's orientation in the torso's frame turns
    through on its way, and the angle between its first and last orientations (degrees)."""
    world.place((5.0, 0.0, -0.3), PRONE_QUAT, start)
    world.set_targets(end)
    d = world.data

    def orientation() -> np.ndarray:
        Rt, Ra = (d.body(n).xmat.reshape(3, 3) for n in ("torso", "l_upper_arm"))
        return Rt.T @ Ra

    Rs = [orientation()]
    for _ in range(round(seconds / world.dt_s)):
        world.step()
        Rs.append(orientation())

    def angle(A: np.ndarray, B: np.ndarray) -> float:
        return math.degrees(math.acos(np.clip((np.trace(A.T @ B) - 1) / 2, -1, 1)))

    path = sum(angle(a, b) for a, b in itertools.pairwise(Rs))
    return path, angle(Rs[0], Rs[-1])


def test_the_ball_takes_the_short_way_where_hinges_swing_through_the_pole(
        water_cfg, ball_body, hinged):
    """From the arm back at the hip, lifted out to the side, to the arm overhead: the Euler
    chain interpolates its angles (flexion -30 -> 170 at abduction 88 turns the arm about its
    own axis and back), the ball rotates the arm the short way."""
    start = {"l_shoulder_flexion": math.radians(-30), "l_shoulder_abduction": math.radians(30)}
    end = {"l_shoulder_flexion": math.radians(170), "l_shoulder_abduction": math.radians(88)}
    ball_path, ball_direct = _arm_path_deg(World(ball_body, water_cfg), start, end)
    hinge_path, hinge_direct = _arm_path_deg(World(hinged, water_cfg), start, end)
    print(f"\nthe upper arm turns {ball_path:.0f} deg (direct {ball_direct:.0f}) with the ball, "
          f"{hinge_path:.0f} (direct {hinge_direct:.0f}) with hinges")
    assert ball_direct == pytest.approx(hinge_direct, abs=5.0)  # both get there
    assert ball_path < 1.1 * ball_direct
    assert hinge_path > 1.2 * ball_path


def test_a_ball_body_swims_and_records_its_angles_by_name(ball_body, tmp_path):
    """A swim with the ball shoulder records flexion, abduction and rotation by name, and those
    angles put the elbow where the swim recorded it, in the torso's frame (the Trajectory's
    contract kept), at the instant the angles were taken."""
    path = tmp_path / "swimmer.yaml"
    text = (sample_configs_dir() / "swimmer.yaml").read_text()
    assert text.count("    ball: false") == 1
    path.write_text(text.replace("    ball: false", "    ball: true"))
    traj = simulate(SwimConfig(style="front_crawl", seconds=3.0, swimmer=path))
    assert set(SHOULDER) <= set(traj.joint_names)
    dt = traj.metadata["timestep_s"]
    # the recorder samples every second step (record_hz 50, dt 0.01 s), the keypoints one step
    # behind the angles (MuJoCo's positions from the start of the last step, sim/swim.py): the
    # angles of sample i are the pose halfway in time between the keypoints of samples i and
    # i + 1
    assert np.diff(traj.t) == pytest.approx(2 * dt)
    world = World(ball_body, WaterConfig.load())
    kp, box = traj.keypoint_names.index, traj.box_names.index("torso")

    def swum(i):
        R = np.empty(9)
        mujoco.mju_quat2Mat(R, traj.box_quat[i, box])
        return R.reshape(3, 3).T @ (traj.keypoints[i, kp("l_elbow")]
                                    - traj.keypoints[i, kp("l_shoulder")])

    for i in range(1, len(traj.t) - 1):
        world.place((0.0, 0.0, 1.0), (1.0, 0.0, 0.0, 0.0),
                    dict(zip(traj.joint_names, traj.joint_angles[i], strict=True)))
        d = world.data
        posed = d.body("torso").xmat.reshape(3, 3).T @ (d.site("l_elbow").xpos
                                                        - d.site("l_shoulder").xpos)
        # the midpoint of the chord, not the arc: the upper arm (r = 0.32 m) turns at up to
        # about 25 rad/s in this crawl's first recoveries (8 cm a step at the elbow), so the
        # chord's midpoint lies r (omega 2 dt)^2 / 8 = 1 cm inside the arc, about as much again
        # where the arm speeds up or slows down within the 0.02 s (measured at most 1.5 cm;
        # the sample itself, one step behind, is up to 7.5 cm off)
        assert posed == pytest.approx((swum(i) + swum(i + 1)) / 2, abs=0.02), i
