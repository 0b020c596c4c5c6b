# Front crawl: six key-poses per arm cycle (thesis 3.4.1), left arm given, the right arm half a
# cycle later; a six-beat flutter kick (legs alternate every key-pose).
orientation: prone
cycle_duration_s: 1.2
alternate: true
breathing: crawl_every_2nd
gain_scale: {}
key_poses:
  - phase: entry
    targets: {l_shoulder_flexion: 175, l_shoulder_abduction: 5, l_elbow_flexion: 10,
              waist_rotation: 0,
              l_hip_flexion: 15, l_knee_flexion: 20, l_ankle_plantarflexion: 70}
  - phase: catch
    targets: {l_shoulder_flexion: 140, l_shoulder_rotation: 40, l_elbow_flexion: 50,
              waist_rotation: -30,
              l_hip_flexion: -5, l_knee_flexion: 5, l_ankle_plantarflexion: 70}
  - phase: pull
    targets: {l_shoulder_flexion: 90, l_shoulder_rotation: 40, l_elbow_flexion: 90,
              waist_rotation: -30,
              l_hip_flexion: 15, l_knee_flexion: 20, l_ankle_plantarflexion: 70}
  - phase: push
    targets: {l_shoulder_flexion: 10, l_elbow_flexion: 20,
              waist_rotation: 0,
              l_hip_flexion: -5, l_knee_flexion: 5, l_ankle_plantarflexion: 70}
  - phase: exit
    targets: {l_shoulder_flexion: -20, l_shoulder_abduction: 88, l_elbow_flexion: 80,
              waist_rotation: 30,
              l_hip_flexion: 15, l_knee_flexion: 20, l_ankle_plantarflexion: 70}
  - phase: recovery
    targets: {l_shoulder_flexion: 175, l_shoulder_abduction: 88, l_elbow_flexion: 60,
              waist_rotation: 30,
              l_hip_flexion: -5, l_knee_flexion: 5, l_ankle_plantarflexion: 70}
