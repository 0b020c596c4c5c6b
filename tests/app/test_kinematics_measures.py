"""The kinematics measures of issue 11 (app/analysis/kinematics.py) on constructed swimmers with
known answers: a stick figure built here by its own geometry (an arm that windmills at a known
rate with the elbow bent by a known angle under water, shoulders and hips rolled by known
angles, legs kicking a known sine, boxes at known depths), measured by the same code path as the
simulated strokes (the event detector on its 3D keypoints)."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
import pytest

from app.analysis import kinematics as km
from sim.trajectory import Trajectory

NAMES = ("head", "neck", "l_shoulder", "r_shoulder", "l_elbow", "r_elbow", "l_wrist",
         "r_wrist", "l_hand", "r_hand", "l_hip", "r_hip", "l_knee", "r_knee", "l_ankle",
         "r_ankle", "l_toe", "r_toe")
CRAWL = (("entry", "entry"), ("pull", "sweep_start"), ("push", "under_shoulder"),
         ("recovery", "exit"))


@dataclass(frozen=True)
class Figure:
    """A swimmer built by geometry. Lengths m, angles deg, times s."""

    period: float = 1.2
    seconds: float = 12.0
    rate_hz: float = 50.0
    speed: float = 1.5
    heading: float = 1.0  # +1: toward +x, -1: toward -x
    supine: bool = False
    shoulder_z: float = -0.10  # the shoulders' midpoint
    trunk: float = 0.55  # hips' midpoint to shoulders' midpoint
    incline: float = 0.0  # trunk incline, head up
    half_width: float = 0.2  # shoulder and hip half width
    roll_left: float = 0.0  # shoulder roll amplitude, left side up (deg)
    roll_right: float = 0.0  # ... right side up (deg, positive number)
    hip_roll: float = 0.0
    bend_water: float = 0.0  # elbow bend (180 - included angle) while the hand is below
    bend_air: float = 0.0  # ... and in the air (above the shoulder)
    upper: float = 0.32
    fore: float = 0.28
    palm: float = 0.08
    kicks_per_leg: int = 3  # downbeats per cycle of each leg
    legs_together: bool = False
    kick_amp: float = 0.12
    knee_lo: float = 5.0
    knee_hi: float = 40.0

    def times(self) -> np.ndarray:
        return np.arange(0.0, self.seconds, 1.0 / self.rate_hz)

    def arm_angle(self, t: np.ndarray, side: str) -> np.ndarray:
        """The arm's angle in the sagittal plane: 0 forward, -90 down, windmilling back; the
        right arm half a cycle later."""
        th = -2 * np.pi * np.asarray(t) / self.period
        return th + (np.pi if side == "r" else 0.0)

    def points(self, t: np.ndarray) -> np.ndarray:
        """[T,K,3] keypoints at times ``t`` (any times: also used to find events by hand)."""
        t = np.asarray(t, dtype=float)
        T = len(t)
        u = np.array([self.heading, 0.0, 0.0])
        z = np.array([0.0, 0.0, 1.0])
        left = np.array([0.0, self.heading, 0.0]) * (-1.0 if self.supine else 1.0)
        inc = math.radians(self.incline)
        sh_mid = (self.speed * t)[:, None] * u + np.array([0, 0, self.shoulder_z])
        hip_mid = sh_mid - self.trunk * (math.cos(inc) * u + math.sin(inc) * z)
        w = 2 * np.pi * t / self.period
        s = np.sin(w)
        phi = np.radians(np.where(s > 0, self.roll_left, self.roll_right) * s)
        psi = np.radians(self.hip_roll * s)
        out = {}

        def across(mid, ang, sign):
            return mid + sign * self.half_width * (np.cos(ang)[:, None] * left
                                                   + np.sin(ang)[:, None] * z)

        out["l_shoulder"], out["r_shoulder"] = across(sh_mid, phi, 1), across(sh_mid, phi, -1)
        out["l_hip"], out["r_hip"] = across(hip_mid, psi, 1), across(hip_mid, psi, -1)
        out["neck"] = sh_mid + 0.1 * u
        out["head"] = sh_mid + 0.25 * u
        for side in "lr":
            th = self.arm_angle(t, side)
            sin = np.sin(th)
            frac = np.clip(sin / 0.3, 0.0, 1.0)  # the bend eases to its air value
            bend = np.radians(np.where(sin <= 0, self.bend_water,
                                       self.bend_water + (self.bend_air - self.bend_water)
                                       * frac))

            def d(a):
                return np.cos(a)[:, None] * u + np.sin(a)[:, None] * z

            sh = out[f"{side}_shoulder"]
            out[f"{side}_elbow"] = sh + self.upper * d(th)
            out[f"{side}_wrist"] = out[f"{side}_elbow"] + self.fore * d(th - bend)
            out[f"{side}_hand"] = out[f"{side}_wrist"] + self.palm * d(th - bend)
            beat = w * self.kicks_per_leg + (0.0 if side == "l" or self.legs_together
                                             else np.pi)
            hip = out[f"{side}_hip"]
            out[f"{side}_knee"] = hip - 0.45 * u + 0.5 * self.kick_amp * np.sin(beat)[:, None] * z
            out[f"{side}_ankle"] = hip - 0.9 * u + self.kick_amp * np.sin(beat)[:, None] * z
            out[f"{side}_toe"] = out[f"{side}_ankle"] - 0.15 * u
        return np.stack([out[n] for n in NAMES], axis=1).reshape(T, len(NAMES), 3)

    def knee(self, t: np.ndarray) -> np.ndarray:
        """[T] knee flexion (rad): between knee_lo and knee_hi at the kick's rate."""
        beat = 2 * np.pi * t / self.period * self.kicks_per_leg
        return np.radians(self.knee_lo + (self.knee_hi - self.knee_lo) * 0.5
                          * (1 + np.sin(beat)))

    def trajectory(self, boxes=None, key_pose=None, phase_names=("stroke",)) -> Trajectory:
        t = self.times()
        kp = self.points(t)
        if boxes is None:  # one box half out of the water, one under it, of equal size
            hip_x = kp[:, NAMES.index("l_hip"), 0]
            pos = np.stack([np.c_[hip_x, np.zeros_like(t), np.zeros_like(t)],
                            np.c_[hip_x, np.zeros_like(t), np.full_like(t, -1.0)]], axis=1)
            quat = np.tile([1.0, 0, 0, 0], (len(t), 2, 1))
            boxes = (["torso", "pelvis"], pos, quat, np.array([[0.5, 0.2, 0.1]] * 2))
        names, pos, quat, half = boxes
        knee = self.knee(t)
        return Trajectory(
            t=t, box_names=list(names), box_pos=pos, box_quat=quat, box_half_size=half,
            keypoint_names=list(NAMES), keypoints=kp,
            joint_names=["l_knee_flexion", "r_knee_flexion"],
            joint_angles=np.c_[knee, knee],
            key_pose=np.zeros(len(t), int) if key_pose is None else key_pose,
            cycle=(t // self.period).astype(int), phase_names=list(phase_names),
            torso_density=np.full(len(t), 900.0), metadata={"style": "test"})


def stroke(fig: Figure, **kw) -> km.Stroke:
    return km.prepare(fig.trajectory(**kw), CRAWL, "supine" if fig.supine else "prone",
                      start_m=1.0)


def crossing_times(fig: Figure, f, rising: bool) -> np.ndarray:
    """Times (s) where the scalar function ``f`` of the keypoints [T,K,3] crosses zero, found
    on a fine grid (0.2 ms) by linear interpolation: the construction's own events."""
    t = np.arange(0.0, fig.seconds, 2e-4)
    x = f(fig.points(t))
    a, b = x[:-1], x[1:]
    hit = (a < 0) & (b >= 0) if rising else (a >= 0) & (b < 0)
    i = np.flatnonzero(hit)
    return t[i] + 2e-4 * a[i] / (a[i] - b[i])


def k(name: str) -> int:
    return NAMES.index(name)


# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("bend", [0.0, 40.0, 75.0])
def test_the_elbow_angle_at_the_deepest_hand(bend):
    """Bent by ``bend`` under water, nearly straight (10) in the air: the included angle at the
    lowest hand is 180 - bend in every cycle, whatever the air's."""
    s = stroke(Figure(bend_water=bend, bend_air=10.0))
    m = km.elbow_at_deepest(s)
    assert len(m.values) >= 5
    np.testing.assert_allclose(m.values, 180.0 - bend, atol=1e-6)
    assert m.unit == "deg"


def test_included_angle_of_a_right_angle_and_a_straight_line():
    a, b = np.array([[1.0, 0, 0]] * 2), np.zeros((2, 3))
    c = np.array([[0, 2.0, 0], [-3.0, 0, 0]])
    np.testing.assert_allclose(km.included_angle_deg(a, b, c), [90.0, 180.0])


@pytest.mark.parametrize(("heading", "supine"), [(1.0, False), (-1.0, False), (1.0, True),
                                                 (-1.0, True)])
def test_roll_per_side_is_signed_left_up_positive(heading, supine):
    """Shoulders rolled 45 deg toward the left side and 30 toward the right, hips 20 either
    way: +45 / -30 and +20 / -20 per cycle, prone or supine, swimming either way."""
    s = stroke(Figure(heading=heading, supine=supine, roll_left=45.0, roll_right=30.0,
                      hip_roll=20.0))
    sh, hp = km.roll(s, "shoulder"), km.roll(s, "hip")
    np.testing.assert_allclose(sh.left_up.values, 45.0, atol=0.1)
    np.testing.assert_allclose(sh.right_up.values, -30.0, atol=0.1)
    np.testing.assert_allclose(hp.left_up.values, 20.0, atol=0.1)
    np.testing.assert_allclose(hp.right_up.values, -20.0, atol=0.1)
    assert sh.left_deg == pytest.approx(45.0, abs=0.1)
    assert sh.right_deg == pytest.approx(-30.0, abs=0.1)
    with pytest.raises(ValueError, match="shoulder"):
        km.roll(s, "knee")


@pytest.mark.parametrize(("per_leg", "together", "want"), [(3, False, 6), (2, True, 2),
                                                          (1, False, 2), (2, False, 4)])
def test_kicks_per_cycle_count_both_legs_and_a_dolphin_kick_once(per_leg, together, want):
    """Alternating legs with ``per_leg`` downbeats each per cycle: twice that many kicks; legs
    beating together (a dolphin kick): each downbeat once."""
    s = stroke(Figure(kicks_per_leg=per_leg, legs_together=together))
    m = km.kicks_per_cycle(s)
    assert set(m.values) == {want}


def test_knee_flexion_range_per_cycle():
    s = stroke(Figure(knee_lo=-2.0, knee_hi=110.0))
    m = km.knee_flexion(s)
    np.testing.assert_allclose(m.min.values, -2.0, atol=0.1)
    np.testing.assert_allclose(m.max.values, 110.0, atol=0.1)
    assert m.range_deg == pytest.approx(112.0, abs=0.2)


def test_volume_above_water_of_boxes_at_known_depths():
    """An axis-aligned box with its centre c below the surface has (h - c) / 2h of itself
    above; a box with its centre on the surface has half above whatever its rotation; the
    whole body weights each box by its volume."""
    half = np.array([[0.5, 0.2, 0.1], [0.3, 0.3, 0.3], [0.2, 0.1, 0.05]])
    rng = np.random.default_rng(3)
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    pos = np.array([[[0, 0, -0.04], [1, 1, 0.0], [2, 0, -1.0]]])
    quat = np.array([[[1.0, 0, 0, 0], q, [1.0, 0, 0, 0]]])
    vol = 8 * half.prod(axis=1)
    above = np.array([(0.1 - 0.04) / 0.2, 0.5, 0.0])
    want = (above * vol).sum() / vol.sum()
    got = km.volume_above_water_fraction(pos, quat, half)
    assert got[0] == pytest.approx(want, abs=1e-9)
    # the same box turned 90 degrees about x stands on its 0.2 half size
    q90 = [math.cos(math.pi / 4), math.sin(math.pi / 4), 0, 0]
    got = km.volume_above_water_fraction(np.array([[[0, 0, 0.1]]]), np.array([[q90]]),
                                         half[:1])
    assert got[0] == pytest.approx((0.2 + 0.1) / 0.4, abs=1e-9)


def test_volume_above_water_of_a_swim_is_its_time_mean():
    """The figure's default boxes: one half out, one under, equal: 25% all swim."""
    m = km.volume_above_water(stroke(Figure()))
    assert m.mean == pytest.approx(25.0, abs=1e-9)
    np.testing.assert_allclose(m.per_cycle.values, 25.0, atol=1e-9)


@pytest.mark.parametrize(("incline", "supine"), [(8.0, False), (-5.0, False), (12.0, True)])
def test_trunk_incline_head_up_positive(incline, supine):
    m = km.trunk_incline(stroke(Figure(incline=incline, supine=supine)))
    assert m.mean == pytest.approx(incline, abs=1e-9)


def _arm_events(fig: Figure, side: str) -> dict[str, np.ndarray]:
    """The construction's own events of one arm: the hand through the water (entry, exit),
    leaving its most forward point by the detector's 8% of the trunk length (sweep start),
    passing its shoulder (under the shoulder)."""
    h, sh = k(f"{side}_hand"), k(f"{side}_shoulder")
    ahead = lambda p: (p[:, h, 0] - p[:, sh, 0]) * fig.heading  # noqa: E731
    trunk = np.hypot(fig.trunk * math.cos(math.radians(fig.incline)),
                     fig.trunk * math.sin(math.radians(fig.incline)))
    t = np.arange(0.0, fig.seconds, 2e-4)
    top = ahead(fig.points(t)).max()
    return {
        "entry": crossing_times(fig, lambda p: -p[:, h, 2], True),
        "exit": crossing_times(fig, lambda p: p[:, h, 2], True),
        "sweep_start": crossing_times(fig, lambda p: top - 0.08 * trunk - ahead(p), True),
        "under_shoulder": crossing_times(fig, ahead, False),
    }


def _after(times: np.ndarray, x: float) -> float:
    return float(times[times > x][0])


def test_arm_phases_and_the_index_of_coordination_from_the_arms_own_events():
    """The windmill's phases as shares of the cycle, and IdC = (left exit - right pull start)
    and the reverse over the cycle, found from the construction's own events."""
    fig = Figure(bend_water=30.0, bend_air=30.0)
    s = stroke(fig)
    ev = {side: _arm_events(fig, side) for side in "lr"}
    e = ev["l"]
    a = float(e["entry"][e["entry"] > 4.0][0])
    ss = _after(e["sweep_start"], a)
    us = _after(e["under_shoulder"], ss)
    ex = _after(e["exit"], us)
    b = _after(e["entry"], ex)
    want = 100 * np.diff([a, ss, us, ex, b]) / (b - a)
    m = km.arm_phase_shares(s)
    assert m.names == ("entry", "pull", "push", "recovery")
    np.testing.assert_allclose(m.mean_pct, want, atol=1.5)
    p_r = ev["r"]["sweep_start"][np.argmin(np.abs(ev["r"]["sweep_start"] - ex))]
    lr = 100 * (ex - p_r) / (b - a)
    idc = km.index_of_coordination(s)
    # the two arms are the same half a cycle apart: both lags are the same
    np.testing.assert_allclose(idc.left_to_right.values, lr, atol=1.5)
    np.testing.assert_allclose(idc.right_to_left.values, lr, atol=1.5)
    assert idc.mean == pytest.approx(lr, abs=1.5)


def test_crawl_recovery_elbow_above_hand_and_distance_from_the_midline():
    """A straight arm windmilling over the top: the elbow, nearer the shoulder, is above the
    hand only while the arm points down; the share of the recovery where it is, against the
    construction's own (on a fine grid). The hand moves in its shoulder's plane, the half width
    from the midline."""
    fig = Figure(bend_water=20.0, bend_air=0.0)
    s = stroke(fig)
    m = km.crawl_recovery(s)
    e = _arm_events(fig, "l")
    ex = float(e["exit"][e["exit"] > 4.0][0])
    en = _after(e["entry"], ex)
    t = np.linspace(ex, en, 20001)[:-1]
    p = fig.points(t)
    want = 100 * np.mean(p[:, k("l_elbow"), 2] > p[:, k("l_hand"), 2])
    np.testing.assert_allclose(m.elbow_above_hand.values, want, atol=3.0)
    np.testing.assert_allclose(m.hand_off_midline.values, fig.half_width, atol=1e-6)


def test_key_pose_labels_against_the_events():
    """A state machine whose 'entry' pose begins 5% of a cycle before each hand entry and whose
    'exit' pose begins 10% after each exit: offsets +0.05 and -0.10."""
    fig = Figure()
    e = _arm_events(fig, "l")
    t = fig.times()
    lab = np.zeros(len(t), int)  # 0 'pull'
    for x in e["entry"]:
        lab[(t >= x - 0.05 * fig.period) & (t < x + 0.2 * fig.period)] = 1  # 'entry'
    for x in e["exit"]:
        lab[(t >= x + 0.10 * fig.period) & (t < x + 0.3 * fig.period)] = 2  # 'exit'
    s = stroke(fig, key_pose=lab, phase_names=("pull", "entry", "exit"))
    entry, exit_ = km.label_agreement(s, "entry"), km.label_agreement(s, "exit")
    step = 1 / (fig.rate_hz * fig.period)  # a sample, as a share of the cycle
    np.testing.assert_allclose(entry.offsets.values, 0.05, atol=step)
    np.testing.assert_allclose(exit_.offsets.values, -0.10, atol=step)
    assert exit_.max_abs == pytest.approx(0.10, abs=step)
    assert (entry.label, exit_.label) == ("entry", "exit")
    with pytest.raises(km.MeasureError, match="outsweep"):
        km.label_agreement(s, "sweep_start")


def test_a_missing_event_is_an_error_naming_it_and_the_cycle():
    """Shoulders 0.8 m under: the hands never leave the water. No exit, no entry: the measures
    that need them say so; those that do not still measure."""
    fig = Figure(shoulder_z=-0.8)
    tr = fig.trajectory()
    with pytest.raises(km.MeasureError, match=r"l_entry"):
        km.prepare(tr, CRAWL, "prone", start_m=1.0)
    s = km.prepare(tr, (("pull", "sweep_start"), ("push", "under_shoulder"),
                        ("recovery", "exit")), "prone", start_m=1.0)
    with pytest.raises(km.MeasureError, match=r"no left hand exit \(l_exit\) in cycle 0"):
        km.crawl_recovery(s)
    with pytest.raises(km.MeasureError, match=r"l_exit.*cycle 0"):
        km.arm_phase_shares(s)
    assert isinstance(km.MeasureError("x"), ValueError)
    assert len(km.kicks_per_cycle(s).values) >= 5
    fig_all = km.measure_all(tr, (("pull", "sweep_start"), ("recovery", "exit")), "prone",
                             start_m=1.0)
    assert "recovery" not in fig_all.measures  # a style other than the crawl
    assert "l_exit" in fig_all.errors["label_exit"] or "exit" in fig_all.errors["label_exit"]


def test_cycles_start_once_the_head_is_past_the_start_distance():
    fig = Figure()
    tr = fig.trajectory()
    s = km.prepare(tr, CRAWL, "prone", start_m=5.0)
    head = tr.keypoints[:, k("head"), 0]
    first = s.bounds(s.cycles[0])[0]
    assert np.interp(first, tr.t, head) - head[0] >= 5.0
    earlier = [c for c in range(s.cut.count) if c < s.cycles[0]]
    assert earlier and np.interp(s.cut.starts[earlier[-1], 0], tr.t, head) - head[0] < 5.0
    with pytest.raises(km.MeasureError, match=r"head 50 m from its start"):
        km.prepare(replace(fig, speed=0.2).trajectory(), CRAWL, "prone", start_m=50.0)


def _breast(fig: Figure, glide: float, kick_len: float = 0.3) -> Trajectory:
    """A breaststroke-like figure: the knee bends to 110 and straightens linearly (the kick
    ends at a known time); the hands rest forward ("glide") for ``glide`` of the cycle after
    the kick has ended, then sweep back and return."""
    tr = fig.trajectory()
    t = tr.t
    P = fig.period
    ph = (t / P) % 1.0
    # hands: at rest forward on [0, g), then a cosine sweep back and forward over the rest
    g = glide
    reach = 0.6
    sweep = np.where(ph < g, 0.0, 0.5 * (1 - np.cos(2 * np.pi * (ph - g) / (1 - g))))
    kp = tr.keypoints.copy()
    for side in "lr":
        sh = kp[:, k(f"{side}_shoulder")]
        x = sh[:, 0] + reach - 0.9 * sweep
        for j, name in enumerate(("elbow", "wrist", "hand")):
            kp[:, k(f"{side}_{name}"), 0] = sh[:, 0] + (x - sh[:, 0]) * (j + 1) / 3
            kp[:, k(f"{side}_{name}"), 1] = sh[:, 1]
            kp[:, k(f"{side}_{name}"), 2] = sh[:, 2] - 0.2 * sweep * (j + 1) / 3
    # knee: 0 until the recovery, up to 110 at ph = 1 - kick_len, straight again at ph = 0 (the
    # kick ends as the cycle's glide begins)
    rec0 = 0.55
    top = 1 - kick_len
    knee = np.where(ph < rec0, 0.0, np.where(ph < top, 110 * (ph - rec0) / (top - rec0),
                                               110 * (1 - ph) / kick_len))
    return replace(tr, keypoints=kp, joint_angles=np.radians(np.c_[knee, knee]))


def test_breaststroke_glide_from_the_kick_end_to_the_outsweep():
    """The kick ends (knee back within 10% of its range) 10% of kick_len before the cycle's
    turn; the hands leave their rest (by 8% of the trunk) a known time after ph = g: T1 is
    their difference. The arms' glide runs from when the hands reach forward to then."""
    fig = Figure(period=1.5, seconds=15.0)
    P, g, kick_len = fig.period, 0.2, 0.3
    tr = _breast(fig, g, kick_len)
    s = km.prepare(tr, (("pull", "sweep_start"), ("recovery", "sweep_end")), "prone",
                   start_m=1.0)
    m = km.breaststroke_glide(s)
    # the construction: kick end at ph = -0.1 kick_len (knee = 11 of 110 on its way down);
    # outsweep at the ph where 0.9 * sweep = 0.08 * trunk, i.e. sweep = 0.08 * 0.55 / 0.9
    target = 0.08 * fig.trunk / 0.9
    ph_out = g + (1 - g) * math.acos(1 - 2 * target) / (2 * math.pi)
    want_body = 100 * (ph_out + 0.1 * kick_len)
    np.testing.assert_allclose(m.body.values, want_body, atol=1.5)
    # the hands are forward (within the 8% of the trunk) from the end of the previous sweep's
    # return: by symmetry of the cosine, (1 - g) * acos(...)/(2 pi) before the cycle's turn
    want_arms = 100 * (ph_out + (1 - g) * math.acos(1 - 2 * target) / (2 * math.pi))
    np.testing.assert_allclose(m.arms.values, want_arms, atol=1.5)
    starts, ends = km.breast_kick_events(s)
    np.testing.assert_allclose(((starts / P) % 1.0)[2:-1], 1 - kick_len, atol=0.01)
    np.testing.assert_allclose(((ends / P) % 1.0)[2:-1], 1 - 0.1 * kick_len, atol=0.01)


def test_toe_vertical_range_of_a_known_kick():
    fig = Figure(kicks_per_leg=2, legs_together=True, kick_amp=0.2)
    m = km.toe_vertical_range(stroke(fig))
    # sampled: a peak can fall half a sample from the sine's top (and the trough likewise)
    samples_per_kick = fig.rate_hz * fig.period / fig.kicks_per_leg
    slack = 2 * fig.kick_amp * (1 - math.cos(math.pi / samples_per_kick))
    assert all(0.4 - slack - 1e-9 <= v <= 0.4 for v in m.values)


def test_the_cli_prints_the_table_and_writes_every_figure(tmp_path):
    """``strokelab kinematics --trajectory T.npz``: the markdown table, every figure (per
    cycle) in the JSON file, and a measure that failed shown as n/a with its reason."""
    import json

    from sim import SwimConfig, simulate
    from tests.app.cli_runner import run_cli

    path = simulate(SwimConfig(style="butterfly", distance_m=12.0)).save(tmp_path / "fly.npz")
    out = tmp_path / "k.json"
    r = run_cli("kinematics", "--trajectory", path, "--out", out)
    assert r.exit_code == 0, r.output
    assert r.stdout.startswith("| measure | fly | published |")
    assert "| kicks per arm cycle |" in r.stdout
    data = json.loads(out.read_text())
    fly = data["styles"]["butterfly"]
    assert fly["cycles_measured"] >= 2
    kicks = fly["measures"]["kicks_per_cycle"]
    assert len(kicks["values"]) == fly["cycles_measured"] and "median" in kicks
    assert data["table"] == r.stdout.rstrip("\n")
    for key, why in fly["errors"].items():
        assert "cycle" in why or "found" in why, (key, why)
    r = run_cli("kinematics", "--style", "butterfly", "--trajectory", path)
    assert r.exit_code == 2 and "not both" in r.output


def test_a_style_named_by_its_folder_gets_its_strokes_rows(tmp_path):
    """``--style thesis_float/butterfly``: the butterfly's own rows (toe range) are filled, as
    for ``butterfly``."""
    from app.pipeline.stroke_table import markdown
    from sim import SwimConfig, simulate

    fig = km.measure_all(simulate(SwimConfig(style="butterfly", distance_m=12.0)))
    row = next(line for line in markdown({"thesis_float/butterfly": fig}).splitlines()
               if line.startswith("| butterfly toe vertical range"))
    assert row.split("|")[2].strip() not in ("", "n/a"), row
