joint_set: thesis
lungs_preset: thesis  # tuned with the thesis lungs (610/710 kg/m^3), its own setting
# Front crawl, the thesis' version (thesis 3.2.2 Table 3.1, 3.4.1-3.4.3, 3.5, 5.1): six key-poses
# of the left arm and the trunk (entry, catch, pull, push, exit, recovery: the shipped crawl's
# phase names), the right arm half a cycle behind (alternate: true); body_roll per key-pose rolls
# the recovering side up so that the arm, which must pass straight out to the side (below), is
# above the water on the way forward and below it on the way back. A flutter kick on the legs'
# clock (legs: per_cycle 3, nearly flat after tuning: kicks are net drag in this drag law).
# Cycle 2.015 s, just below the thesis' best 2.05-2.15 s (5.1, Figure 5.4). Breathing every 2nd stroke
# (crawl_every_2nd, as the shipped crawl; Figure 3.7 inhales in the recovery).
# Measured (--joint-set thesis --fluid thesis --lungs thesis): 25 m reached in 92.5 s, 50 m in
# 188.8 s, 100 m in 381.2 s (water_long.yaml): 0.27 m/s net. NOT YET: with the default float
# (human lungs) or the default fluid (surface drag) it rolls over (flipped) within 16 s.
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
cycle_duration_s: 2.015
alternate: true
breathing: crawl_every_2nd
gain_scale: {shoulder: 0.2541, elbow: 0.4581, waist: 1.1649, hip: 0.5448, knee: 0.4828}
analysis_phases:
- {name: entry, starts: entry}
- {name: pull, starts: sweep_start}
- {name: push, starts: under_shoulder}
- {name: recovery, starts: exit}
key_poses:
- phase: entry
  share: 0.0327
  body_roll: -17.7
  targets: {l_shoulder_flexion: 44.3, l_shoulder_abduction: 135.6, l_elbow_flexion: 0.0, waist_rotation: -48.6}
- phase: catch
  share: 0.0302
  body_roll: -31.6
  targets: {l_shoulder_flexion: -83.4, l_shoulder_abduction: 156.9, l_elbow_flexion: 118.6, waist_rotation: -26.8}
- phase: pull
  share: 0.2106
  body_roll: -21.8
  targets: {l_shoulder_flexion: 20.2, l_shoulder_abduction: 55.4, l_elbow_flexion: 120.0, waist_rotation: -12.2}
- phase: push
  share: 0.2035
  body_roll: 12.1
  targets: {l_shoulder_flexion: -57.3, l_shoulder_abduction: -1.3, l_elbow_flexion: 21.6, waist_rotation: 15.4}
- phase: exit
  share: 0.3426
  body_roll: 14.4
  targets: {l_shoulder_flexion: -34.4, l_shoulder_abduction: 136.8, l_elbow_flexion: 0.0, waist_rotation: 33.9}
- phase: recovery
  share: 0.1804
  body_roll: 49.2
  targets: {l_shoulder_flexion: 82.5, l_shoulder_abduction: 105.7, l_elbow_flexion: 4.1, waist_rotation: 25.5}
legs:
  per_cycle: 3
  key_poses:
  - phase: upbeat
    share: 0.3935
    targets: {l_hip_flexion: -20.0, l_knee_flexion: 0.0, l_ankle_plantarflexion: 77.3}
  - phase: kick
    share: 0.6065
    targets: {l_hip_flexion: -19.4, l_knee_flexion: 0.0, l_ankle_plantarflexion: 75.6}
