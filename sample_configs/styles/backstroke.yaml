# Backstroke: six key-poses per arm cycle (thesis 3.4.1), supine, left arm given, the right arm
# half a cycle later (the arms stay in opposition: Chollet, Seifert & Carter 2008, J. Sports Sci.
# 26(7), "Arm coordination in elite backstroke swimmers": an index of coordination near -10..-15 %,
# i.e. close to opposition, no overlap of the propulsive phases), a six-beat flutter kick
# (the legs alternate every key-pose; 6 poses, the right leg 3 poses later = opposite).
#
# The stroke (phases after Maglischo 2003, Swimming Fastest, ch. on backstroke, and Counsilman
# 1968, The Science of Swimming: entry little finger first just wide of the head, downsweep to
# the catch, a bent-arm pull with the elbow bent at mid-pull, a push to below the thigh, a
# straight-arm recovery over the shoulder; shoulder roll toward the pulling arm):
#   entry     the arm arrives overhead (flexion 180), slightly wide (abduction 10), palm out
#   catch     still overhead; the elbow bends (40) and the hand sinks (supine, at flexion 180 the
#             elbow bends the forearm DOWN into the water), roll toward this arm
#   pull      the arm sweeps out to the side in the frontal plane (abduction 88, flexion 180)
#             with the elbow bent 30, forearm and palm (pronation -80) facing the feet
#   unwind    with the arm out to the side (the gimbal pole) the flexion unwinds 180 -> -40: there
#             it only turns the arm about itself. This is the only place where the loop can unwind
#             (an arm that goes overhead -> side -> hip under water and hip -> up -> overhead in the
#             air encircles the pole), so it happens under water at mid-pull, the trunk rolled
#             toward the arm keeping it deep. It costs drag: ~-40 N on the arm in this phase.
#   push      extension (-30) and adduction to the thigh, below the water, palm turned to face the
#             sweep (pronation 60); the second half of the pull
#   recovery  straight arm up over the shoulder (flexion 100 target, then 180 at the entry)
# Roll: the waist rotation (supine: positive lowers the LEFT shoulder) leads the left shoulder down
# into the catch and pull and up for the recovery (+-30, Maglischo: ~40-45 deg shoulder roll; the
# balance feedback keeps the pelvis level).
# Kick: hip flexion 25 / -10 with straight knees and the feet pointed (plantarflexion 85): in this
# pressure-drag model knee bend on the downbeat only added calf drag (measured -3 N per calf).
#
# gain_scale shoulder 0.4 (as the front crawl, docs/swimming.md "Servo speed"): at the default
# gains the shoulder turns at most ~7 rad/s and the arm needs ~420 deg of flexion travel per cycle
# (recovery -30 -> 180, unwind 180 -> -40); at 1.0 this same stroke swims 0.26 m/s, the best
# 1.0-gain variant found (pull to the side, unwind, push; 1.4 s) 0.85 m/s.
# Cycle 1.3 s: ~46 strokes/min, in the range of 100-200 m backstroke.
orientation: supine
cycle_duration_s: 1.3
alternate: true
breathing: backstroke_every_2nd
gain_scale: {shoulder: 0.4}
# The comparison's phases (app/analysis, docs/analysis.md): each starts at a kinematic event of
# the arm; the four arm phases of Chollet, Seifert & Carter (2008): entry and catch, pull, push,
# recovery, as in front crawl.
analysis_phases:
  - {name: entry, starts: entry}
  - {name: pull, starts: sweep_start}
  - {name: push, starts: under_shoulder}
  - {name: recovery, starts: exit}
key_poses:
  - phase: entry
    targets: {l_shoulder_flexion: 180, l_shoulder_abduction: 10, l_elbow_flexion: 0,
              l_wrist_pronation: -80,
              waist_rotation: 15,
              l_hip_flexion: 25, l_knee_flexion: 0, l_ankle_plantarflexion: 85}
  - phase: catch
    targets: {l_shoulder_flexion: 180, l_shoulder_abduction: 15, l_elbow_flexion: 40,
              l_wrist_pronation: -80,
              waist_rotation: 30,
              l_hip_flexion: -10, l_knee_flexion: 0, l_ankle_plantarflexion: 85}
  - phase: pull
    targets: {l_shoulder_flexion: 180, l_shoulder_abduction: 88, l_elbow_flexion: 30,
              l_wrist_pronation: -80,
              waist_rotation: 15,
              l_hip_flexion: 25, l_knee_flexion: 0, l_ankle_plantarflexion: 85}
  - phase: unwind
    targets: {l_shoulder_flexion: -40, l_shoulder_abduction: 88, l_elbow_flexion: 0,
              l_wrist_pronation: 0,
              waist_rotation: -15,
              l_hip_flexion: -10, l_knee_flexion: 0, l_ankle_plantarflexion: 85}
  - phase: push
    targets: {l_shoulder_flexion: -30, l_shoulder_abduction: 5, l_elbow_flexion: 0,
              l_wrist_pronation: 60,
              waist_rotation: -30,
              l_hip_flexion: 25, l_knee_flexion: 0, l_ankle_plantarflexion: 85}
  - phase: recovery
    targets: {l_shoulder_flexion: 100, l_shoulder_abduction: 5, l_elbow_flexion: 0,
              l_wrist_pronation: 0,
              waist_rotation: -15,
              l_hip_flexion: -10, l_knee_flexion: 0, l_ankle_plantarflexion: 85}
