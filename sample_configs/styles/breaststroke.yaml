lungs_preset: human  # tuned at the human float (swimmer.yaml lungs.presets; --lungs overrides)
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
# the model's forward kinematics (the targets; the PD lags them), of the targets before the
# retuning at the human float below (which moved each 10 deg at most: the directions are
# approximate now).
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
# That stroke swam 0.84 m/s at the thesis' float (610/710 kg/m^3 torso) and 0.71 at the human float
# (810/885 kg/m^3 torso, whole body 955/990), head up 16 deg. Retuned for the human float: CMA-ES
# (popsize 10, 80 swims of 25 m, sigma 0.12, each target within 10 deg of the start and the
# joint range, then 60 more from one of its best, sigma 0.1, within 8 deg), score = speed with
# penalties for errors of the kinematics measures, labels more than 6% of a cycle off, knee < 113,
# glide T1 outside 13.5-29%, trunk incline over 5 deg, the line, and (second run) the wrist higher
# than 0.12 m above the water after the first cycle; the candidates then checked against
# tests/app/test_events.py (several faster ones, 0.84-0.90 m/s, had a cycle without a hand exit
# or wrists rising 0.2 m over the water: dropped).
# Measured at 25 m (surface drag, v = 8, human float): 0.84 m/s (the floor 0.67: 90% of the 0.74
# before issue 11), reached, roll 0; knee flexion at the end of the leg recovery 120 deg; glide (T1)
# 17% of the cycle; 'outsweep' and 'kick' labels within 3% and 0.4% of a cycle of the limbs; the
# wrist at most 0.13 m above the water after the first cycle (the hand keypoint 0.24 m), out of the
# water once a cycle (one entry, one exit); trunk incline 10 deg head up; 7% of the body above
# water (time mean); tests/app/test_events.py passes; the five edited styles of test_steering.py
# all reach.
# What a coach will still see (the distances measured before the retuning): the outsweep goes
# far wider than the shoulders (hands ~0.75 m from the midline) and the catch sculls the hands forward-in before the insweep; the insweep
# pulls the hands deep (0.54 m) and back past the shoulders, crossing under the chest; the
# glide's arms slope down (hands ~0.3 m deep) rather than level; the hands break the surface in
# front of the face and are shot forward just over it (the wrist up to 0.13 m, the hand keypoint
# up to 0.24 m), not under it; the knee bends only 120 (published 135-140), and the glide is
# between the elite and non-elite figures (17%). Some key-pose targets (leg_recovery, kick) are aim points the PD
# never reaches: read the swum positions, not the targets. Speed 0.84 m/s is half an elite
# breaststroker's (~1.7): with the flat-plate drag law the underwater recovery of the arms and
# legs costs most of what the sweeps and the kick gain.
#
# Cycle 1.2804 s (~47 strokes/min). gain_scale shoulder 0.258, knee 0.328: a lower kp
# lowers the stable PD's damping so the arms and the knees move faster (docs/swimming.md "Servo
# speed"); the quicker knee ends the kick early enough for the glide.
# posed for the ball-joint shoulder (sim/ball.py): this style's body has one whatever
# swimmer.yaml says (the hinge chain's Euler paths swim these key-poses differently)
ball_joints: [shoulder]
orientation: prone
cycle_duration_s: 1.2804
alternate: false
breathing: breaststroke_every_stroke
gain_scale: {shoulder: 0.258, knee: 0.328}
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
    share: 0.0845
    targets: {shoulder_flexion: -32.4, shoulder_abduction: 87.6, shoulder_rotation: 21.6, elbow_flexion: 33.9, wrist_pronation: 38.8, hip_abduction: 1.7, ankle_plantarflexion: 76.2}
  # catch: the elbows bend and the forearms turn down and in, palms back, the upper arm near the
  # surface: target upper arm (0.63, 0.73, 0.24), forearm (0.32, -0.50, -0.80), wrist (0.29, 0.10,
  # -0.14) m from the shoulder; swum: elbows and hands stay under the water (hands ~0.1 m deep)
  # while the hands scull forward-in
  - phase: catch
    share: 0.0843
    targets: {shoulder_flexion: 16.4, shoulder_abduction: 137.7, shoulder_rotation: -25.4, elbow_flexion: 109.2, wrist_pronation: 66.3, ankle_plantarflexion: 69.9}
  # insweep: the hands sweep down, in and back under the chest, palms in-back: target upper arm
  # (-0.90, 0.37, -0.22), forearm (0.13, -0.91, -0.40), wrist (-0.25, -0.13, -0.18) m from the
  # shoulder; swum: the deepest hands 0.54 m down, then under the chest just behind the shoulders,
  # crossing the midline; the breath
  - phase: insweep
    share: 0.3547
    targets: {shoulder_flexion: 10.8, shoulder_abduction: 24.7, shoulder_rotation: 65.2, elbow_flexion: 115.2, wrist_pronation: 80.6, ankle_plantarflexion: 72.8}
  # recovery: the elbows squeeze in and the hands come up together under the chin to the surface,
  # palms in: target upper arm (0.50, -0.55, -0.67), forearm (0.11, 0.44, 0.89), wrist (0.19, -0.06,
  # 0.03) m from the shoulder; the legs start to draw up (heels towards the seat, knees apart)
  - phase: recovery
    share: 0.127
    targets: {shoulder_flexion: 120.2, shoulder_abduction: -30.9, shoulder_rotation: -2.9, elbow_flexion: 137.9, wrist_pronation: -8.4, knee_flexion: 85.5, hip_flexion: 27.9, hip_abduction: 21.3, ankle_plantarflexion: 26.9}
  # leg_recovery: a short aim point (the PD does not reach it) that lifts the hands as they start
  # forward: target upper arm (-0.03, 0.37, 0.93), wrist (-0.01, 0.19, 0.56) m from the shoulder;
  # swum: the wrists at the surface, the hands just over it; the legs recovered: heels up (knee
  # 120 measured), knees a little apart (hips abducted 13), hips turned out 12, ankles near neutral
  - phase: leg_recovery
    share: 0.0589
    targets: {shoulder_flexion: 87.5, shoulder_abduction: 159.8, shoulder_rotation: -77.9, elbow_flexion: 10.8, wrist_pronation: 7.3, hip_flexion: 43.3, knee_flexion: 119.3, hip_abduction: 12.6, hip_rotation: -12.4, ankle_plantarflexion: 7.1}
  # kick: the kick's drive (hips and knees extend, the legs squeeze together: adduction 4, feet
  # near neutral rather than dorsiflexed, no tibial rotation in this body for the whip) as the hands
  # shoot forward just over the surface: target upper arm (0.86, 0.18, 0.48), wrist (0.51, 0.11,
  # 0.28) m from the shoulder (an aim point: the wrists rise to 0.12 m at most)
  - phase: kick
    share: 0.0631
    targets: {shoulder_flexion: 25.9, shoulder_abduction: 167.7, shoulder_rotation: -77.4, elbow_flexion: 1.6, wrist_pronation: -3, hip_flexion: 2.9, knee_flexion: 0.7, hip_abduction: -4.2, hip_rotation: 2.3, ankle_plantarflexion: 6}
  # glide: streamline, palms down, legs together, feet pointed: target upper arm (0.91, 0.09,
  # -0.41), wrist (0.54, 0.06, -0.24) m from the shoulder; swum: the arms slope down, the hands ~0.3
  # m deep
  - phase: glide
    share: 0.2275
    targets: {shoulder_flexion: -24.6, shoulder_abduction: 174.2, shoulder_rotation: 11.2, elbow_flexion: 1.1, wrist_pronation: -0.8, ankle_plantarflexion: 84.4}
