# Butterfly: draft, to be tuned.
orientation: prone
cycle_duration_s: 1.4
alternate: false
breathing: butterfly_every_2nd
gain_scale: {}
key_poses:
  - phase: entry
    targets: {shoulder_flexion: 175}
  - phase: catch
    targets: {shoulder_flexion: 140, elbow_flexion: 40}
  - phase: pull
    targets: {shoulder_flexion: 90, elbow_flexion: 80}
  - phase: push
    targets: {shoulder_flexion: 10}
  - phase: exit
    targets: {shoulder_flexion: -20, shoulder_abduction: 88}
  - phase: recovery
    targets: {shoulder_flexion: 175, shoulder_abduction: 88}
