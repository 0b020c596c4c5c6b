# Backstroke v1 (work in progress)
orientation: supine
cycle_duration_s: 1.4
alternate: true
breathing: backstroke_every_2nd
gain_scale: {}
key_poses:
  - phase: entry
    targets: {l_shoulder_flexion: 180, l_shoulder_abduction: 10, l_elbow_flexion: 0, l_wrist_pronation: -80,
              waist_rotation: 15,
              l_hip_flexion: 20, l_knee_flexion: 0, l_ankle_plantarflexion: 70}
  - phase: catch
    targets: {l_shoulder_flexion: 180, l_shoulder_abduction: 50, l_elbow_flexion: 40, l_wrist_pronation: -80,
              waist_rotation: 30,
              l_hip_flexion: -5, l_knee_flexion: 30, l_ankle_plantarflexion: 70}
  - phase: pull
    targets: {l_shoulder_flexion: 180, l_shoulder_abduction: 88, l_elbow_flexion: 80, l_wrist_pronation: -80,
              waist_rotation: 15,
              l_hip_flexion: 20, l_knee_flexion: 0, l_ankle_plantarflexion: 70}
  - phase: push
    targets: {l_shoulder_flexion: 0, l_shoulder_abduction: 88, l_elbow_flexion: 0, l_wrist_pronation: 0,
              waist_rotation: -15,
              l_hip_flexion: -5, l_knee_flexion: 30, l_ankle_plantarflexion: 70}
  - phase: exit
    targets: {l_shoulder_flexion: -10, l_shoulder_abduction: 10, l_elbow_flexion: 0, l_wrist_pronation: 0,
              waist_rotation: -30,
              l_hip_flexion: 20, l_knee_flexion: 0, l_ankle_plantarflexion: 70}
  - phase: recovery
    targets: {l_shoulder_flexion: 100, l_shoulder_abduction: 5, l_elbow_flexion: 0, l_wrist_pronation: 0,
              waist_rotation: -15,
              l_hip_flexion: -5, l_knee_flexion: 30, l_ankle_plantarflexion: 70}
