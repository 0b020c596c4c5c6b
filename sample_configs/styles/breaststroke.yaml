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
# with the palms in; the arm turns back to palms-down about its own axis as it reaches the
# streamline (the hand does not move).
# Tuned: hand-posed from the technique (forward kinematics and inverse kinematics of the wrist),
# then CMA-ES (popsize 10, sigma 0.1-0.15 in normalised space, ~600 evaluations) over
# every key-pose's shoulder, elbow and wrist-pronation angles (within ~35 deg of the hand poses
# and the joint limits), the legs' hip, knee and ankle angles, the shares, the cycle and the
# shoulder gain; score = speed at 25 m minus penalties: the wrist higher than 0.12 m above the
# water after the first cycle, any failure of tests/app/test_events.py's checks on a 12 s swim
# (one entry, one hand passing the shoulder and one exit per cycle, in order; the arms together;
# kicks down and up in turn), knee < 114, glide T1 outside 14-29%, labels more than 6% of a
# cycle off; a swim that hit a wall, flipped or failed scored worst.
# Measured at 25 m (surface drag, v = 8): (intermediate: 0.59 m/s, knee 115, glide 13%; see the next commit)
# What a coach will still see: (intermediate)
#
# Cycle 1.4268 s (~42 strokes/min). gain_scale shoulder 0.37: a lower kp lowers the
# stable PD's damping so the arms move faster (docs/swimming.md "Servo speed").
# posed for the ball-joint shoulder (sim/ball.py): this style's body has one whatever
# swimmer.yaml says (the hinge chain's Euler paths swim these key-poses differently)
ball_joints: [shoulder]
orientation: prone
cycle_duration_s: 1.4268
alternate: false
breathing: breaststroke_every_stroke
gain_scale: {shoulder: 0.37}
# The comparison's phases (app/analysis, docs/analysis.md): each starts at a kinematic event of
# the arms: the propulsive sweep (out and in, from the hands' most forward point) and the
# recovery with the glide (from their most backward point; Seifert & Chollet 2005).
analysis_phases:
  - {name: pull, starts: sweep_start}
  - {name: recovery, starts: sweep_end}
key_poses:
  # outsweep: the arms sweep out and a little down from the streamline, palms pitched out-back
  # (pronation), to just wider than the shoulders: upper arm (0.36, 0.88, -0.32), forearm (0.11,
  # 0.87, -0.49), wrist (0.15, 0.51, -0.23) m from the shoulder; legs closed and pointed after the
  # glide
  - phase: outsweep
    share: 0.0933
    targets: {shoulder_flexion: -41.3, shoulder_abduction: 118.6, shoulder_rotation: 11.4, elbow_flexion: 17.3, wrist_pronation: 43.9, hip_abduction: 0, ankle_plantarflexion: 75.4}
  # catch: elbows high but under the water, the elbow bends and the forearm turns down so the palm
  # faces back: upper arm (0.91, 0.40, 0.03), forearm (-0.37, -0.38, -0.85), wrist (0.19, 0.03,
  # -0.22) m from the shoulder
  - phase: catch
    share: 0.0759
    targets: {shoulder_flexion: 1.7, shoulder_abduction: 156.2, shoulder_rotation: -13, elbow_flexion: 120.9, wrist_pronation: 72.3, ankle_plantarflexion: 75}
  # insweep: the hands sweep in and back under the chest, palms in-back, elbows squeezed in: upper
  # arm (-0.82, 0.47, -0.34), forearm (0.02, -0.90, -0.44), wrist (-0.26, -0.09, -0.23) m from the
  # shoulder; the breath
  - phase: insweep
    share: 0.1833
    targets: {shoulder_flexion: 22.5, shoulder_abduction: 27.9, shoulder_rotation: 64.4, elbow_flexion: 106.8, wrist_pronation: 78.6, ankle_plantarflexion: 75}
  # recovery: hands together under the chin, up to the surface, palms in: upper arm (0.44, -0.59,
  # -0.68), forearm (0.09, 0.55, 0.83), wrist (0.17, -0.04, 0.01) m from the shoulder; the legs
  # start to draw up (heels towards the seat, knees apart)
  - phase: recovery
    share: 0.2493
    targets: {shoulder_flexion: 123.1, shoulder_abduction: -36, shoulder_rotation: -6.4, elbow_flexion: 147.8, wrist_pronation: -44.1, knee_flexion: 98.5, hip_flexion: 38.7, hip_abduction: 43.7, ankle_plantarflexion: 30.5}
  # leg_recovery: the hands shoot forward at the surface, palms in: upper arm (0.42, 0.47, 0.77),
  # wrist (0.27, 0.23, 0.47) m from the shoulder; the legs fully recovered: heels up, knees apart,
  # hips turned out, ankles dorsiflexed so the soles face back
  - phase: leg_recovery
    share: 0.0582
    targets: {shoulder_flexion: 61.4, shoulder_abduction: 151.7, shoulder_rotation: -77.1, elbow_flexion: 10.9, wrist_pronation: -15.6, hip_flexion: 30.1, knee_flexion: 114.2, hip_abduction: 37.4, hip_rotation: -24.1, ankle_plantarflexion: -20}
  # kick: the whip kick's drive (hips and knees extend, legs close, feet dorsiflexed) as the arms
  # reach full extension: upper arm (0.95, 0.08, 0.30), wrist (0.56, 0.05, 0.18) m from the shoulder
  - phase: kick
    share: 0.0929
    targets: {shoulder_flexion: 17.5, shoulder_abduction: 175.2, shoulder_rotation: -68.2, elbow_flexion: 0.9, wrist_pronation: -3.6, hip_flexion: 0, knee_flexion: 0, hip_abduction: 2.7, hip_rotation: 0, ankle_plantarflexion: -14.1}
  # glide: streamline, palms down, legs together, feet pointed: upper arm (0.91, 0.00, -0.42), wrist
  # (0.53, 0.00, -0.25) m from the shoulder
  - phase: glide
    share: 0.2471
    targets: {shoulder_flexion: -24.6, shoulder_abduction: 180, shoulder_rotation: 23.7, elbow_flexion: 1.3, wrist_pronation: 3.9, ankle_plantarflexion: 85}
