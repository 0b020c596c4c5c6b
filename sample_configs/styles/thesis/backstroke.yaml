joint_set: thesis
lungs_preset: thesis  # tuned with the thesis lungs (610/710 kg/m^3), its own setting
# Backstroke, the thesis' version (thesis 3.2.2 Table 3.1, 3.4.1-3.4.3, 3.5, 5.1): supine, six
# key-poses of the left arm and the trunk (entry, catch, pull, push, exit, recovery: the shipped
# backstroke's phase names), the right arm half a cycle behind (alternate: true); body_roll per
# key-pose rolls the pulling side down so the straight arm sweeps out at depth and the recovering
# arm passes its side-out position above the water. A flutter kick on the legs' clock (legs:
# per_cycle 3; after tuning its hip swings -7 to 81 degrees: far larger than a flutter kick, and
# the tuned arm key-poses are not yet the textbook ones their phase names say). Cycle 1.91 s, just below the thesis' best 1.95-2.0 s (5.1, Figure 5.5). Breathing
# backstroke_every_2nd, as the shipped backstroke.
# Measured (--joint-set thesis --fluid thesis --lungs thesis): 25 m reached in 94.8 s, 50 m in
# 193.8 s, 100 m in 392.4 s (water_long.yaml): 0.26 m/s net. NOT YET: with the default float
# (human lungs) or the default fluid (surface drag) it rolls over (flipped) within 21 s.
# Posed within the thesis' joint set (joint_set: thesis; swimmer.yaml `joint_sets: thesis`, the
# thesis' Table 3.1, section 3.2.2): shoulder flexion [-90, 90] and abduction [-80, 160] only (no
# humeral rotation, so no ball shoulder: ball_joints is not given), elbow 0-120, hip flexion
# [-20, 120], knee 0-165, ankle [-30, 100], waist flexion [-45, 90], rotation [-50, 50].
# What the thesis gives for its styles: six key-poses per style (3.4.1, "we assume six character
# poses per swimming style"), switched by a time-based finite state machine, each held for
# cycleDuration / 6 (3.4.1), tracked by a PD controller with zero target velocity (3.4.2), a
# waist torque that keeps the pelvis from rolling over and steers (3.4.3), breathing as a
# piecewise-linear torso density between 610 and 710 kg/m^3 (2.2.1, 3.5.1-3.5.2), and its best
# cycle durations (5.1, Figures 5.3-5.5). Its text gives no joint angles for the key-poses, and
# no figure of them is in the text we have: the angles below are ours, six arm key-poses as in
# 3.4.1, found within Table 3.1 by CMA-ES (below).
# Departures from the thesis: the shares of the six key-poses are tuned (the thesis holds each
# for 1/6 of the cycle); the legs kick on their own clock (legs:, docs/swimming.md) instead of
# inside the six poses; gain_scale lowers the servos' kp (in this stable PD a lower kp also means
# less damping, so the limbs move faster; docs/swimming.md "Servo speed").
# Without humeral rotation and with flexion capped at 90, the upper arm's sideways component is
# sin(abduction) whatever the flexion, so every arm path from overhead (abduction 160) to the hip
# (abduction ~0) passes the arm straight out to the side (abduction 90) at shoulder height: the
# pull sweeps out wide, and the recovery crosses the water line there.
# Tuned: a hand-posed start, then CMA-ES (the cma package) over every key-pose's targets, shares
# and body_roll, the legs' targets and shares, the cycle (held near the thesis' optimum) and the
# gain scales; first on 10 s swims scored by net speed, then on 25 m swims scored 25 / time
# (reached) or by the distance made (not reached), all with --joint-set thesis --fluid thesis
# --lungs thesis (strokelab optimize does such a search).
orientation: supine
cycle_duration_s: 1.9123
alternate: true
breathing: backstroke_every_2nd
gain_scale: {shoulder: 0.3637, elbow: 0.6622, waist: 1.334, hip: 0.4925, knee: 0.7495}
analysis_phases:
- {name: entry, starts: entry}
- {name: pull, starts: sweep_start}
- {name: push, starts: under_shoulder}
- {name: recovery, starts: exit}
key_poses:
- phase: entry
  share: 0.2054
  body_roll: -53.8
  targets: {l_shoulder_flexion: 7.4, l_shoulder_abduction: 157.4, l_elbow_flexion: 6.9, waist_rotation: 6.4}
- phase: catch
  share: 0.2133
  body_roll: -3.5
  targets: {l_shoulder_flexion: 90.0, l_shoulder_abduction: 46.4, l_elbow_flexion: 11.3, waist_rotation: 49.2}
- phase: pull
  share: 0.1511
  body_roll: -0.6
  targets: {l_shoulder_flexion: -74.3, l_shoulder_abduction: 72.4, l_elbow_flexion: 100.4, waist_rotation: 50.0}
- phase: push
  share: 0.2142
  body_roll: -52.2
  targets: {l_shoulder_flexion: 7.8, l_shoulder_abduction: -26.1, l_elbow_flexion: 0.0, waist_rotation: 10.0}
- phase: exit
  share: 0.1404
  body_roll: 8.7
  targets: {l_shoulder_flexion: 90.0, l_shoulder_abduction: 68.4, l_elbow_flexion: 0.0, waist_rotation: -13.5}
- phase: recovery
  share: 0.0756
  body_roll: 29.2
  targets: {l_shoulder_flexion: 9.1, l_shoulder_abduction: 128.3, l_elbow_flexion: 104.4, waist_rotation: -50.0}
legs:
  per_cycle: 3
  key_poses:
  - phase: downbeat
    share: 0.4476
    targets: {l_hip_flexion: -6.9, l_knee_flexion: 40.2, l_ankle_plantarflexion: 91.9}
  - phase: upbeat
    share: 0.5524
    targets: {l_hip_flexion: 80.7, l_knee_flexion: 0.0, l_ankle_plantarflexion: 64.8}
