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
# then CMA-ES (popsize 10, sigma 0.1-0.15 in normalised space, ~700 evaluations) over
# every key-pose's shoulder, elbow and wrist-pronation angles (within ~35 deg of the hand poses
# and the joint limits), the legs' hip, knee and ankle angles, the shares, the cycle and the
# shoulder gain; score = speed at 25 m minus penalties: the wrist higher than 0.12 m above the
# water after the first cycle, any failure of tests/app/test_events.py's checks on a 12 s swim
# (one entry, one hand passing the shoulder and one exit per cycle, in order; the arms together;
# kicks down and up in turn), knee < 114, glide T1 outside 14-29%, labels more than 6% of a
# cycle off; a swim that hit a wall, flipped or failed scored worst.
# Measured at 25 m (surface drag, v = 8): (checkpoint: 0.69 m/s, knee 122, glide 15%, wrist 0.13 m; see the next commit)
# What a coach will still see: (checkpoint)
#
# Cycle 1.1832 s (~51 strokes/min). gain_scale shoulder 0.369, knee 0.251: a lower kp
# lowers the stable PD's damping so the arms and the knees move faster (docs/swimming.md "Servo
# speed"); the quicker knee ends the kick early enough for the glide.
# posed for the ball-joint shoulder (sim/ball.py): this style's body has one whatever
# swimmer.yaml says (the hinge chain's Euler paths swim these key-poses differently)
ball_joints: [shoulder]
orientation: prone
cycle_duration_s: 1.1832
alternate: false
breathing: breaststroke_every_stroke
gain_scale: {shoulder: 0.369, knee: 0.251}
# The comparison's phases (app/analysis, docs/analysis.md): each starts at a kinematic event of
# the arms: the propulsive sweep (out and in, from the hands' most forward point) and the
# recovery with the glide (from their most backward point; Seifert & Chollet 2005).
analysis_phases:
  - {name: pull, starts: sweep_start}
  - {name: recovery, starts: sweep_end}
key_poses:
  # outsweep: the arms sweep out and a little down from the streamline, palms pitched out-back
  # (pronation), to just wider than the shoulders: upper arm (-0.05, 1.00, 0.03), wrist (-0.08,
  # 0.58, -0.02) m from the shoulder; legs closed and pointed after the glide
  - phase: outsweep
    share: 0.0795
    targets: {shoulder_flexion: -29.7, shoulder_abduction: 86.9, shoulder_rotation: 24.9, elbow_flexion: 14.5, wrist_pronation: 34.7, hip_abduction: 0, ankle_plantarflexion: 76.2}
  # catch: elbows high but under the water, the elbow bends and the forearm turns down so the palm
  # faces back: upper arm (0.82, 0.57, -0.02), forearm (-0.43, -0.56, -0.71), wrist (0.15, 0.03,
  # -0.20) m from the shoulder
  - phase: catch
    share: 0.1196
    targets: {shoulder_flexion: -1.5, shoulder_abduction: 145.5, shoulder_rotation: -17.7, elbow_flexion: 130.8, wrist_pronation: 72.9, ankle_plantarflexion: 75}
  # insweep: the hands sweep in and back under the chest, palms in-back, elbows squeezed in: upper
  # arm (-0.91, 0.19, -0.37), forearm (0.20, -0.89, -0.41), wrist (-0.24, -0.18, -0.23) m from the
  # shoulder; the breath
  - phase: insweep
    share: 0.2521
    targets: {shoulder_flexion: 22.4, shoulder_abduction: 10.7, shoulder_rotation: 62.5, elbow_flexion: 100.9, wrist_pronation: 83, ankle_plantarflexion: 75}
  # recovery: hands together under the chin, up to the surface, palms in: upper arm (0.45, -0.56,
  # -0.70), forearm (0.09, 0.40, 0.91), wrist (0.17, -0.07, 0.02) m from the shoulder; the legs
  # start to draw up (heels towards the seat, knees apart)
  - phase: recovery
    share: 0.2123
    targets: {shoulder_flexion: 122.7, shoulder_abduction: -34, shoulder_rotation: 6.7, elbow_flexion: 145.2, wrist_pronation: -41.4, knee_flexion: 100.2, hip_flexion: 36.5, hip_abduction: 32.9, ankle_plantarflexion: 35.8}
  # leg_recovery: the hands shoot forward at the surface, palms in: upper arm (0.01, 0.62, 0.79),
  # wrist (0.00, 0.36, 0.46) m from the shoulder; the legs fully recovered: heels up, knees apart,
  # hips turned out, ankles dorsiflexed so the soles face back
  - phase: leg_recovery
    share: 0.0748
    targets: {shoulder_flexion: 89.4, shoulder_abduction: 141.8, shoulder_rotation: -83.5, elbow_flexion: 0, wrist_pronation: 1.1, hip_flexion: 39.6, knee_flexion: 125.6, hip_abduction: 16.9, hip_rotation: -7.9, ankle_plantarflexion: 5.9}
  # kick: the whip kick's drive (hips and knees extend, legs close, feet dorsiflexed) as the arms
  # reach full extension: upper arm (0.78, 0.12, 0.62), wrist (0.46, 0.06, 0.36) m from the shoulder
  - phase: kick
    share: 0.1063
    targets: {shoulder_flexion: 38.3, shoulder_abduction: 173.3, shoulder_rotation: -75.2, elbow_flexion: 2.3, wrist_pronation: -3.3, hip_flexion: 0, knee_flexion: 0, hip_abduction: -8, hip_rotation: 0, ankle_plantarflexion: -8.2}
  # glide: streamline, palms down, legs together, feet pointed: upper arm (0.94, 0.08, -0.33), wrist
  # (0.56, 0.05, -0.19) m from the shoulder
  - phase: glide
    share: 0.1554
    targets: {shoulder_flexion: -19.3, shoulder_abduction: 175.5, shoulder_rotation: 22.4, elbow_flexion: 0, wrist_pronation: 0.8, ankle_plantarflexion: 85}
