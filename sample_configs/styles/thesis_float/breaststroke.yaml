# Kept from before the human float (issue 11): posed and tuned at the thesis' lungs (610/710 kg/m^3,
# the whole body floating 15-20% above water), which this file asks for itself. The shipped
# sample_configs/styles/breaststroke.yaml is tuned at the human float; this one reproduces earlier runs.
lungs_preset: thesis
#
# Breaststroke (issue 11; prone, symmetric: unsided joint names set both sides), posed for the
# ball-joint shoulder (ball_joints below, whatever swimmer.yaml says: each key-pose's shoulder_flexion /
# _abduction / _rotation are the Euler angles of the upper arm's orientation, sim/ball.py, and the
# PD turns the arm the short way between them). Seven key-poses with their own shares of the
# cycle.
#
# Sources for the poses and their order:
# - Maglischo, E.W. (2003) Swimming Fastest, ch. 12 (breaststroke): outsweep with the palms
#   pitched outward-backward to just wider than the shoulders, catch with the elbows high (under
#   water), insweep of the hands under the chest, hands together under the chin and shot forward
#   at or just over the surface, legs recovered while the arms recover, kick as the arms extend,
#   glide in streamline.
# - Schleihauf, R.E. (1979) A hydrodynamic analysis of swimming propulsion (Swimming III): the
#   hand works as a pitched foil in the sculling sweeps (outsweep, insweep), palm leading.
# - Chollet, D., Seifert, L., Leblanc, H., Boulesteix, L., Carter, M. (2004) Int J Sports Med
#   25:486 (arm-leg coordination; the glide T1 from the end of the kick to the outsweep) and
#   Leblanc, Seifert, Baudry & Chollet (2005) Int J Sports Med 26:787: glide 12% of the cycle in
#   elite men, 20% non-elite (31% non-elite women); target 12-31.
# - Knee flexed about 135-140 deg at the end of the leg recovery (issue 11; target >= 110).
# - Vilas-Boas, J.P. (1996): large intra-cycle speed variation.
#
# Directions below are of the upper arm and forearm in the prone trunk frame (x to the head, y out
# to the swimmer's left, z to the back, i.e. up), and the wrist's offset from the shoulder, from
# the model's forward kinematics (the targets; the PD lags them).
#
# Why re-posed (after the first CMA-ES tuning on the ball, 1.29 m/s): that stroke's hands left the
# water twice a cycle (the arms flicked up out of the water at the start of the outsweep, the
# catch drove the upper arm forward-up, the recovery carried the hands ~0.3 m over the head with
# the forearms folded back), which a coach rejects and which broke tests/app/test_events.py.
# Here the arms keep the elbow-down twist of "arm forward by abduction" (abduction ~170) from the
# glide through the outsweep and catch, so the short way between those poses stays in the water;
# the recovery brings the hands in under the chin and up to the surface, and they shoot forward
# with the palms in; the arms turn back to the glide's palms-down twist as they reach forward.
# Tuned: hand-posed from the technique (forward kinematics and inverse kinematics of the wrist),
# then CMA-ES (popsize 10, sigma 0.08-0.15 in normalised space, ~850 evaluations in four runs,
# each from the best of the one before) over every key-pose's shoulder, elbow and
# wrist-pronation angles (within ~35 deg of the start poses and the joint limits), the legs'
# hip, knee and ankle angles, the shares, the cycle, the shoulder gain and (last run) the knee
# gain; score = speed at 25 m minus penalties: the wrist higher than 0.12 m above the
# water after the first cycle, any failure of tests/app/test_events.py's checks on a 12 s swim
# (one entry, one hand passing the shoulder and one exit per cycle, in order; the arms together;
# kicks down and up in turn), knee < 114, glide T1 outside 14-29%, labels more than 6% of a
# cycle off; a swim that hit a wall, flipped or failed scored worst.
# Measured at 25 m (surface drag, v = 8): 0.84 m/s (the floor 0.67: 90% of the 0.74 before issue
# 11), reached, roll 0; knee flexion at the end of the leg recovery 113 deg; glide (T1) 13% of
# the cycle; 'outsweep' and 'kick' labels within 3.4% and 0.5% of a cycle of the limbs; the wrist
# at most 0.12 m above the water after the first cycle (the hand keypoint 0.26 m), out of the
# water once a cycle (one entry, one exit); tests/app/test_events.py passes.
# What a coach will still see: the outsweep goes far wider than the shoulders (hands ~0.75 m
# from the midline) and the catch sculls the hands forward-in before the insweep; the insweep
# pulls the hands deep (0.54 m) and back past the shoulders, crossing under the chest; the
# glide's arms slope down (hands ~0.3 m deep) rather than level; the hands break the surface in
# front of the face and are shot forward just over it (the wrist up to 0.12 m, the fingertips
# up to 0.26 m), not under it; the knee bends only 113 (published 135-140), and the glide is
# at the short, elite end (13%). Some key-pose targets (leg_recovery, kick) are aim points the PD
# never reaches: read the swum positions, not the targets. Speed 0.84 m/s is half an elite
# breaststroker's (~1.7): with the flat-plate drag law the underwater recovery of the arms and
# legs costs most of what the sweeps and the kick gain.
#
# Cycle 1.2881 s (~47 strokes/min). gain_scale shoulder 0.288, knee 0.367: a lower kp
# lowers the stable PD's damping so the arms and the knees move faster (docs/swimming.md "Servo
# speed"); the quicker knee ends the kick early enough for the glide.
# posed for the ball-joint shoulder (sim/ball.py): this style's body has one whatever
# swimmer.yaml says (the hinge chain's Euler paths swim these key-poses differently)
ball_joints: [shoulder]
orientation: prone
cycle_duration_s: 1.2881
alternate: false
breathing: breaststroke_every_stroke
gain_scale: {shoulder: 0.288, knee: 0.367}
# The comparison's phases (app/analysis, docs/analysis.md): each starts at a kinematic event of
# the arms: the propulsive sweep (out and in, from the hands' most forward point) and the
# recovery with the glide (from their most backward point; Seifert & Chollet 2005).
analysis_phases:
  - {name: pull, starts: sweep_start}
  - {name: recovery, starts: sweep_end}
key_poses:
  # outsweep: from the streamline the arms sweep out, elbows nearly straight, palms pitched out-back
  # (pronation): target upper arm (-0.04, 1.00, 0.03), forearm (-0.43, 0.87, -0.26), wrist (-0.13,
  # 0.55, -0.06) m from the shoulder; swum: the hands reach ~0.7 m out from the shoulders, 0.1-0.2 m
  # deep (wider than Maglischo's); legs closed and pointed after the glide
  - phase: outsweep
    share: 0.0848
    targets: {shoulder_flexion: -37, shoulder_abduction: 87.1, shoulder_rotation: 16.3, elbow_flexion: 29.1, wrist_pronation: 32.6, hip_abduction: 0, ankle_plantarflexion: 74.6}
  # catch: the elbows bend and the forearms turn down and in, palms back, the upper arm near the
  # surface: target upper arm (0.63, 0.73, 0.24), forearm (0.32, -0.50, -0.80), wrist (0.29, 0.10,
  # -0.14) m from the shoulder; swum: elbows and hands stay under the water (hands ~0.1 m deep)
  # while the hands scull forward-in
  - phase: catch
    share: 0.1161
    targets: {shoulder_flexion: 21.1, shoulder_abduction: 132.8, shoulder_rotation: -21.8, elbow_flexion: 111, wrist_pronation: 75, ankle_plantarflexion: 75}
  # insweep: the hands sweep down, in and back under the chest, palms in-back: target upper arm
  # (-0.90, 0.37, -0.22), forearm (0.13, -0.91, -0.40), wrist (-0.25, -0.13, -0.18) m from the
  # shoulder; swum: the deepest hands 0.54 m down, then under the chest just behind the shoulders,
  # crossing the midline; the breath
  - phase: insweep
    share: 0.2501
    targets: {shoulder_flexion: 13.9, shoulder_abduction: 21.7, shoulder_rotation: 63.2, elbow_flexion: 111.6, wrist_pronation: 83.6, ankle_plantarflexion: 75}
  # recovery: the elbows squeeze in and the hands come up together under the chin to the surface,
  # palms in: target upper arm (0.50, -0.55, -0.67), forearm (0.11, 0.44, 0.89), wrist (0.19, -0.06,
  # 0.03) m from the shoulder; the legs start to draw up (heels towards the seat, knees apart)
  - phase: recovery
    share: 0.2448
    targets: {shoulder_flexion: 126.4, shoulder_abduction: -33.3, shoulder_rotation: -1, elbow_flexion: 142, wrist_pronation: -10, knee_flexion: 90.3, hip_flexion: 23.8, hip_abduction: 29.1, ankle_plantarflexion: 30.5}
  # leg_recovery: a short aim point (the PD does not reach it) that lifts the hands as they start
  # forward: target upper arm (-0.03, 0.37, 0.93), wrist (-0.01, 0.19, 0.56) m from the shoulder;
  # swum: the wrists at the surface, the hands just over it; the legs recovered: heels up (knee
  # 113 measured), knees a little apart (hips abducted 15), hips turned out 20, ankles near neutral
  - phase: leg_recovery
    share: 0.0574
    targets: {shoulder_flexion: 91.9, shoulder_abduction: 158.2, shoulder_rotation: -83.2, elbow_flexion: 6.8, wrist_pronation: 6.6, hip_flexion: 46.4, knee_flexion: 119, hip_abduction: 14.8, hip_rotation: -20.2, ankle_plantarflexion: -2.2}
  # kick: the kick's drive (hips and knees extend, the legs squeeze together: adduction 10, feet
  # near neutral rather than dorsiflexed, no tibial rotation in this body for the whip) as the hands
  # shoot forward just over the surface: target upper arm (0.86, 0.18, 0.48), wrist (0.51, 0.11,
  # 0.28) m from the shoulder (an aim point: the wrists rise to 0.12 m at most)
  - phase: kick
    share: 0.0774
    targets: {shoulder_flexion: 29.4, shoulder_abduction: 169.5, shoulder_rotation: -77.7, elbow_flexion: 0.2, wrist_pronation: -6.2, hip_flexion: 0, knee_flexion: 0, hip_abduction: -10.5, hip_rotation: 0, ankle_plantarflexion: 3.6}
  # glide: streamline, palms down, legs together, feet pointed: target upper arm (0.91, 0.09,
  # -0.41), wrist (0.54, 0.06, -0.24) m from the shoulder; swum: the arms slope down, the hands ~0.3
  # m deep
  - phase: glide
    share: 0.1694
    targets: {shoulder_flexion: -24.2, shoulder_abduction: 174.6, shoulder_rotation: 15.6, elbow_flexion: 0.3, wrist_pronation: -0.5, ankle_plantarflexion: 85}
