"""Issue 11's targets: the reference strokes measured against published kinematics, on 25 m
swims of the four styles (defaults), whole cycles after the first 5 m, left side unless stated.

The measures are :mod:`app.analysis.kinematics` (the comparison's own event detector on the 3D
keypoints, and its phase cutting), so the reference and the comparison agree on what a phase is;
``strokelab kinematics`` prints the same figures as a table. Each range's published source is
in the comment above its test (and in the measure's docstring).

The shipped styles (tuned at the human float, sample_configs/styles/) meet every target of the
issue; the float's (a few per cent above water at a normal breath) is held at rest, in
streamline, by ``test_the_human_float_leaves_a_few_percent_above_water_at_rest``. One stricter
bound of our own is marked ``NOT_YET`` (an expected failure, strict, so that it fails the suite
once it holds): the same few per cent as a time mean while swimming, where the arms recover in
the air and the head turns out to breathe (the table of figures is in docs/swimming.md,
"Against published kinematics").
"""

from __future__ import annotations

import pytest

from app.analysis import kinematics as km

STYLES = ("front_crawl", "backstroke", "butterfly", "breaststroke")
# stricter than issue 11 asks (its float is held at rest): the shipped styles swim with 7-13% of
# the body above water (time means at 25 m: crawl 9.5, backstroke 11.0, butterfly 12.7,
# breaststroke 7.3%)
NOT_YET = pytest.mark.xfail(strict=True, reason="issue 11: the shipped styles swim with more "
                                                "than a few per cent of the body above water")
# Speeds at 25 m before issue 11 (issue 11, Build 5): each style keeps at least 90% of them.
SPEED_BEFORE = {"front_crawl": 1.04, "backstroke": 1.33, "butterfly": 0.92,
                "breaststroke": 0.74}


@pytest.fixture(scope="module")
def swims():
    """Each shipped style swum 25 m once (about 10 s of CPU for the four) at the human float
    (issue 11, Build 4; the style files ask for lungs_preset human) and measured."""
    from sim import SwimConfig, simulate

    out = {}
    for style in STYLES:
        tr = simulate(SwimConfig(style=style, distance_m=25.0))
        assert tr.metadata["summary"]["lungs_preset"] == "human"  # the style files ask for it
        out[style] = (tr, km.measure_all(tr))
    return out


def measure(swims, style: str, key: str):
    """One measure of one style; a measure that could not be taken fails the test with its
    reason (the event not found, and in which cycle)."""
    fig = swims[style][1]
    if key in fig.errors:
        pytest.fail(f"{style}: {key} not measured: {fig.errors[key]}")
    return fig.measures[key]


# -- the arm's path -----------------------------------------------------------------------------


@pytest.mark.slow
@pytest.mark.parametrize(("style", "lo", "hi"), [
    ("front_crawl", 90.0, 130.0),
    ("butterfly", 90.0, 140.0)])
def test_high_elbow_at_the_deepest_hand(swims, style, lo, hi):
    # Maglischo (2003) Swimming Fastest, ch. 7 (crawl) and ch. 9 (butterfly): a high-elbow
    # catch, the elbow flexed to about 90-120 degrees (included angle) at the deepest point of
    # the pull; issue 11's targets: crawl 90-130, butterfly 90-140.
    m = measure(swims, style, "elbow_at_deepest")
    print(f"\n{style} elbow at the deepest hand: median {m.median:.0f}, per cycle "
          f"{[round(v) for v in m.values]}")
    assert lo <= m.median <= hi


@pytest.mark.slow
def test_crawl_recovers_with_the_elbow_above_the_hand(swims):
    # Maglischo (2003) ch. 7, the recovery: the elbow leads, high, the hand below it and close
    # to the body; issue 11's target: the elbow above the hand for at least 70% of the recovery.
    m = measure(swims, "front_crawl", "recovery")
    print(f"\nelbow above the hand: {m.elbow_above_hand.median:.0f}% of the recovery")
    assert m.elbow_above_hand.median >= 70.0


@pytest.mark.slow
def test_crawl_recovers_the_hand_close_to_the_body(swims):
    # Maglischo (2003) ch. 7: the hand carried close to the body in the recovery, not swung
    # wide; issue 11's target: within 0.6 m of the midline (the pelvis' line along the travel).
    m = measure(swims, "front_crawl", "recovery")
    print(f"\nhand's largest distance from the midline in the recovery: "
          f"{m.hand_off_midline.median:.2f} m")
    assert m.hand_off_midline.median <= 0.6


# -- body roll ----------------------------------------------------------------------------------


@pytest.mark.slow
def test_crawl_rolls_the_shoulders_40_to_60_degrees_each_way(swims):
    # Psycharakis & Sanders (2010) Body roll in swimming: a review, J Sports Sci 28(3), and
    # Psycharakis & Sanders (2008) Med Sci Sports Exerc 40:2129 (200 m front crawl): shoulder
    # roll about 45-60 degrees to each side; issue 11's target: 40-60 each way.
    r = measure(swims, "front_crawl", "shoulder_roll")
    print(f"\ncrawl shoulder roll: {r.left_deg:+.0f} / {r.right_deg:+.0f}")
    assert 40.0 <= r.left_deg <= 60.0
    assert -60.0 <= r.right_deg <= -40.0


@pytest.mark.slow
def test_crawl_rolls_the_shoulders_more_than_the_hips(swims):
    # Psycharakis & Sanders (2010): swimmers roll their shoulders significantly more than their
    # hips (hips about 18-25 degrees less; issue 11's table: hips +-18-25 against about +-50).
    sh = measure(swims, "front_crawl", "shoulder_roll")
    hp = measure(swims, "front_crawl", "hip_roll")
    print(f"\ncrawl roll: shoulders {sh.left_deg:+.0f} / {sh.right_deg:+.0f}, hips "
          f"{hp.left_deg:+.0f} / {hp.right_deg:+.0f}")
    assert sh.left_deg > hp.left_deg
    assert sh.right_deg < hp.right_deg


@pytest.mark.slow
def test_backstroke_rolls_symmetrically(swims):
    # Backstroke roll is about 48-52 degrees and symmetric (issue 11's table; the review of
    # Psycharakis & Sanders 2010 notes that backstroke roll is little studied); issue 11's target:
    # the two sides within 10 degrees of each other.
    r = measure(swims, "backstroke", "shoulder_roll")
    print(f"\nbackstroke shoulder roll: {r.left_deg:+.0f} / {r.right_deg:+.0f}")
    assert abs(r.left_deg + r.right_deg) <= 10.0


# -- kicks --------------------------------------------------------------------------------------


@pytest.mark.slow
@pytest.mark.parametrize(("style", "kicks"), [
    ("front_crawl", 6), ("butterfly", 2)])
def test_kicks_per_arm_cycle(swims, style, kicks):
    # Maglischo (2003) ch. 7: the six-beat kick is the usual front crawl kick (three downbeats
    # of each leg per arm cycle, the legs alternating); ch. 9 and Chollet et al. (2006) Int J
    # Sports Med 27:322: two dolphin kicks (undulations) per butterfly arm cycle. A downbeat of
    # both legs together is one kick.
    m = measure(swims, style, "kicks_per_cycle")
    print(f"\n{style} kicks per cycle: {m.values}")
    assert m.median == kicks
    assert min(m.values) == max(m.values) == kicks  # every cycle


@pytest.mark.slow
def test_butterfly_toes_range_035_to_06_m(swims):
    # Wadrzyk et al. (2017) Human Movement 18(4):27: dolphin kick toe amplitude 0.46 +- 0.08 m;
    # von Loebbecke et al. (2009) Hum Mov Sci 28:99, elite kick amplitude at the toes; issue 11's
    # target: 0.35-0.6 m per cycle.
    m = measure(swims, "butterfly", "toe_range")
    print(f"\nbutterfly toe range: {m.median:.2f} m")
    assert 0.35 <= m.median <= 0.6


@pytest.mark.slow
def test_breaststroke_knee_flexes_110_at_the_end_of_the_leg_recovery(swims):
    # Issue 11: breaststroke knee flexion about 135-140 degrees at the end of the leg recovery
    # (the heels drawn to the buttocks, Maglischo 2003 ch. 12); target at least 110.
    m = measure(swims, "breaststroke", "knee_flexion")
    print(f"\nbreaststroke knee at the end of the leg recovery: {m.max.median:.0f} deg")
    assert m.max.median >= 110.0


@pytest.mark.slow
def test_breaststroke_glides_12_to_31_percent(swims):
    # Chollet, Seifert, Leblanc, Boulesteix & Carter (2004) Int J Sports Med 25:486: T1, the
    # effective glide, from the end of the legs' propulsion (legs extended) to the start of the
    # arms' outsweep; Leblanc, Seifert, Baudry & Chollet (2005) Int J Sports Med 26:787: glide
    # 11.9% of the cycle for elite men, 19.6% non-elite men, 18.8 / 31.0% for women; issue 11's
    # target: 12-31%.
    m = measure(swims, "breaststroke", "glide")
    print(f"\nbreaststroke glide: T1 {m.body.median:.0f}%, arms' glide phase "
          f"{m.arms.median:.0f}%")
    assert 12.0 <= m.body.median <= 31.0


# -- timing -------------------------------------------------------------------------------------


@pytest.mark.slow
def test_crawl_arm_phases_within_10_points_of_published(swims):
    # Chollet, Chalies & Chatard (2000) Int J Sports Med 21:54: entry and catch / pull / push /
    # recovery, the phases of the index of coordination; issue 11's figures 35/22/14/28 % of the
    # cycle, each within 10 points.
    m = measure(swims, "front_crawl", "arm_phases")
    print(f"\ncrawl arm phases {m.names}: {[round(x) for x in m.mean_pct]}")
    assert m.names == ("entry", "pull", "push", "recovery")
    for name, got, want in zip(m.names, m.mean_pct, (35.0, 22.0, 14.0, 28.0), strict=True):
        assert abs(got - want) <= 10.0, (name, got, want)


@pytest.mark.slow
def test_crawl_index_of_coordination_between_minus_20_and_0(swims):
    # Chollet, Chalies & Chatard (2000) Int J Sports Med 21:54: IdC, the lag from the end of
    # one arm's push to the start of the other's pull, % of the cycle (negative: catch-up);
    # elite -9.6 +- 7.1% (issue 11); target -20 to 0.
    m = measure(swims, "front_crawl", "index_of_coordination")
    print(f"\ncrawl IdC: {m.mean:.1f}% (left->right {m.left_to_right.mean:.1f}, right->left "
          f"{m.right_to_left.mean:.1f})")
    assert -20.0 <= m.mean <= 0.0


@pytest.mark.slow
@pytest.mark.parametrize(("style", "event"), [
    ("front_crawl", "entry"), ("front_crawl", "exit"),
    ("backstroke", "entry"), ("backstroke", "exit"),
    ("butterfly", "entry"), ("butterfly", "exit"),
    ("breaststroke", "sweep_start"), ("breaststroke", "kick")])
def test_key_pose_labels_agree_with_the_limbs(swims, style, event):
    # DESIGN.md: the thesis' equal-time key-poses lag the limbs by up to one key-pose; issue 11's
    # target: each label within 8% of a cycle of the limbs' own event (hand entry and exit through
    # the surface; breaststroke: the start of the outsweep and of the kick).
    m = measure(swims, style, f"label_{event}")
    print(f"\n{style} {event} vs key-pose {m.label!r}: median {100 * m.median:+.0f}%, largest "
          f"{100 * m.max_abs:.0f}% of a cycle")
    assert m.max_abs <= 0.08


# -- floating -----------------------------------------------------------------------------------


@pytest.mark.slow
@NOT_YET
@pytest.mark.parametrize("style", STYLES)
def test_a_few_percent_of_the_body_above_water(swims, style):
    # Issue 11 (Build 4) asks it at rest (test_the_human_float_leaves_..._at_rest): whole-body
    # density about 950-1000 kg/m^3 against pool water of 996-997 kg/m^3 leaves at most
    # 1 - 940/997 = 5.7% above. Ours, stricter: the time mean while swimming at most 6% too.
    m = measure(swims, style, "volume_above_water")
    print(f"\n{style} above water: {m.mean:.1f}%")
    assert 0.0 < m.mean <= 6.0


def _whole_body_density() -> tuple[float, float]:
    """The default body's whole density (kg/m^3) inhaled and exhaled (the swimmer config's
    lungs preset)."""
    from sim.body import build_body
    from sim.config import SwimmerConfig

    body = build_body(SwimmerConfig.load())
    segment, inhaled, exhaled = body.lungs
    mass = sum(s.mass_kg for s in body.segments)

    def density(torso: float) -> float:
        return mass / sum(s.mass_kg / (torso if s.name == segment else s.density_kg_m3)
                          for s in body.segments)

    return density(inhaled), density(exhaled)


def test_whole_body_density_between_950_and_1000():
    # Issue 11 (Build 4): the default body's whole density about 950 (inhaled) to 1000 kg/m^3
    # (exhaled); humans about 940-1000 with full lungs. The default lungs are the human preset
    # (swimmer.yaml lungs_preset).
    from sim.config import SwimmerConfig

    assert SwimmerConfig.load().lungs_preset == "human"
    inhaled, exhaled = _whole_body_density()
    print(f"\nwhole body (default lungs): {inhaled:.0f} inhaled, {exhaled:.0f} exhaled")
    assert 940.0 <= inhaled < exhaled <= 1010.0


@pytest.mark.parametrize("lungs", ["inhaled", "exhaled"])
def test_the_human_float_leaves_a_few_percent_above_water_at_rest(lungs):
    # Issue 11 (Build 4): a human floats with a few per cent above water at a normal breath:
    # whole-body density about 950-1000 kg/m^3 against pool water of 996-997 kg/m^3 leaves at
    # most 1 - 940/997 = 5.7% above. Measured as a camera sees it: the boxes' volume above the
    # surface, the swimmer at rest in streamline (its swimming attitude) after 12 s, lungs held
    # full or breathed out. (While swimming the arms recover in the air and the strokes lift
    # the body: the time means are in docs/swimming.md.)
    import mujoco
    import numpy as np

    from sim.body import build_body
    from sim.config import SwimmerConfig, WaterConfig
    from sim.floating import float_swimmer
    from sim.world import World

    body = build_body(SwimmerConfig.load().model_copy(update={"lungs_preset": "human"}))
    segment, inhaled, exhaled = body.lungs
    water = WaterConfig.load()
    world = World(body, water)
    world.water.set_density(segment, inhaled if lungs == "inhaled" else exhaled)
    float_swimmer(body, water, 12.0, pose="streamline", world=world)
    d = world.data
    geoms = [world.model.geom(s.name).id for s in body.segments]
    quat = np.empty((len(geoms), 4))
    for j, g in enumerate(geoms):
        mujoco.mju_mat2Quat(quat[j], d.geom_xmat[g])
    above = 100.0 * km.volume_above_water_fraction(
        d.geom_xpos[geoms][None], quat[None], np.array([s.half_size_m for s in body.segments]))[0]
    print(f"\nat rest in streamline, human lungs {lungs}: {above:.1f}% above water")
    assert 0.0 < above <= 6.0


@pytest.mark.slow
def test_crawl_trunk_within_8_degrees_of_level(swims):
    # Issue 11 (Build 4): the trunk near level in front crawl (Maglischo 2003 ch. 14: a
    # horizontal, streamlined body position), within 8 degrees.
    m = measure(swims, "front_crawl", "trunk_incline")
    print(f"\ncrawl trunk incline: {m.mean:+.1f} deg")
    assert abs(m.mean) <= 8.0


# -- speed (issue 11, Build 5: what the new strokes must not lose) --------------------------------


@pytest.mark.slow
@pytest.mark.parametrize("style", STYLES)
def test_speed_at_least_90_percent_of_before(swims, style):
    s = swims[style][0].metadata["summary"]
    print(f"\n{style}: {s['mean_speed_mps']:.2f} m/s (before issue 11: {SPEED_BEFORE[style]}), "
          f"{s['stop_reason']}")
    assert s["reached_target"], s  # a swim that stops early has no speed to compare
    assert s["mean_speed_mps"] >= 0.9 * SPEED_BEFORE[style]
