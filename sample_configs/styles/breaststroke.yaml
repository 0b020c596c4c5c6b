# Breaststroke: draft, to be tuned.
orientation: prone
cycle_duration_s: 1.5
alternate: false
breathing: breaststroke_every_stroke
gain_scale: {}
key_poses:
  - phase: glide
    targets: {shoulder_flexion: 175, ankle_plantarflexion: 70}
  - phase: outsweep
    targets: {shoulder_flexion: 170, shoulder_abduction: 30}
  - phase: insweep
    targets: {shoulder_flexion: 100, elbow_flexion: 90}
  - phase: recovery
    targets: {shoulder_flexion: 175, hip_flexion: 60, knee_flexion: 110}
  - phase: kick
    targets: {shoulder_flexion: 175, hip_abduction: 30, knee_flexion: 10}
  - phase: glide
    targets: {shoulder_flexion: 175, ankle_plantarflexion: 70}
