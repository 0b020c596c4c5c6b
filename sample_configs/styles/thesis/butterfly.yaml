joint_set: thesis
lungs_preset: thesis  # tuned with the thesis lungs (610/710 kg/m^3), its own setting
# Butterfly, the thesis' version (thesis 3.2.2 Table 3.1, 3.4.1-3.4.3, 3.5, 5.1): both arms
# together (alternate: false, unsided names), six arm key-poses (entry, catch, pull, push, exit,
# recovery: the shipped butterfly's phase names) and two dolphin kicks per arm cycle on the legs'
# clock (legs: per_cycle 2). Cycle 1.45 s, within the thesis' best 1.45-1.55 s (5.1, Figure 5.3).
# Breathing: every stroke (butterfly_every_stroke, as the shipped butterfly).
# STATUS (not yet good enough): with --joint-set thesis --fluid thesis --lungs thesis it swims
# ~0.23 m/s net and does NOT reach 25 m within the 100 s limit (0.25 m/s, swim.yaml
# min_speed_mps): 22.9 m at 100 s in tuning. With the thesis' isotropic voxel drag (3.3.3) every
# limb moving forward through the water costs as much as the pull gains; the recovery crosses the
# water line with the arms out to the side (below). With the default float (human lungs) it rolls
# over at 33 s; with the default fluid (surface drag) it stops at the wall (stop_reason wall) at 2.8 s.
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
orientation: prone
cycle_duration_s: 1.4465
alternate: false
breathing: butterfly_every_stroke
gain_scale: {shoulder: 0.1631, elbow: 0.2039, waist: 0.5942, hip: 0.3353, knee: 0.8649}
analysis_phases:
- {name: entry, starts: entry}
- {name: pull, starts: sweep_start}
- {name: push, starts: under_shoulder}
- {name: recovery, starts: exit}
key_poses:
- phase: entry
  share: 0.2511
  targets: {shoulder_flexion: 3.0, shoulder_abduction: 160.0, elbow_flexion: 13.0, waist_flexion: -0.5}
- phase: catch
  share: 0.0559
  targets: {shoulder_flexion: -26.4, shoulder_abduction: 160.0, elbow_flexion: 14.0, waist_flexion: 19.2}
- phase: pull
  share: 0.2021
  targets: {shoulder_flexion: 90.0, shoulder_abduction: 90.0, elbow_flexion: 108.5, waist_flexion: -39.4}
- phase: push
  share: 0.2564
  targets: {shoulder_flexion: -42.2, shoulder_abduction: -10.9, elbow_flexion: 71.5, waist_flexion: 24.3}
- phase: exit
  share: 0.1538
  targets: {shoulder_flexion: -69.5, shoulder_abduction: -19.8, elbow_flexion: 26.9, waist_flexion: 2.9}
- phase: recovery
  share: 0.0807
  targets: {shoulder_flexion: -90.0, shoulder_abduction: 45.6, elbow_flexion: 11.0, waist_flexion: -45.0}
legs:
  per_cycle: 2
  key_poses:
  - phase: upbeat
    share: 0.1736
    targets: {hip_flexion: -15.5, knee_flexion: 46.5, ankle_plantarflexion: 36.5}
  - phase: kick
    share: 0.8264
    targets: {hip_flexion: 10.1, knee_flexion: 35.2, ankle_plantarflexion: 77.7}
