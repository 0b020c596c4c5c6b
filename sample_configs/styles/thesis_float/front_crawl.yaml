# Kept from before the human float (issue 11): posed and tuned at the thesis' lungs (610/710 kg/m^3,
# the whole body floating 15-20% above water), which this file asks for itself. The shipped
# sample_configs/styles/front_crawl.yaml is tuned at the human float; this one reproduces earlier runs.
lungs_preset: thesis
#
# Front crawl: eight key-poses per arm cycle, the left arm given, the right arm half a cycle
# (four poses) later; a flutter kick that changes every key-pose, four kicks a cycle: the right
# leg, four poses (two kicks) behind, kicks with the left, not in opposition (measured by
# strokelab kinematics; a six-beat kick in opposition needs the legs' own clock, `legs:`, see
# docs/swimming.md). Sources: Maglischo (2003) Swimming Fastest, ch. 7 (entry, downsweep/catch,
# insweep/pull, upsweep/push, release, recovery); Psycharakis & Sanders (2010) J Sports Sci
# 28:229, "Body roll in swimming: a review" (shoulder roll 45-60 degrees each side); Deschodt et al. (1999) Eur J Appl Physiol 80:192
# (kick amplitude); elite stroke rates 45-55 cycles/min (Craig & Pendergast 1979).
#
# How the arm moves with this body's hinges (flexion, then abduction, then humeral rotation):
# under water the arm sweeps by flexion alone, 170 (forward) -> 90 (straight down) -> 15 (back at
# the hip), elbow nearly straight: with the arm forward, bending the elbow would lift the hand
# (its flexion plane faces up), so this is a straight-arm pull. Out of the water the arm lifts by
# extension (-45), swings out to the side (abduction 88, the gimbal pole) where flexion can
# unwind from -30 to 170 while only twisting the arm, then comes forward (abduction 30 -> 5).
# The trunk rolls 35 degrees toward the recovering arm (waist_rotation), lifting it clear.
# Gains: the shoulder's servo at 0.4 of its default, which lowers its damping (kp dt of the stable
# PD, see docs/physics.md) so that the arm can recover fast enough; measured best at 1.3 s.
orientation: prone
cycle_duration_s: 1.3
alternate: true
breathing: crawl_every_2nd
gain_scale: {shoulder: 0.4, elbow: 0.5, waist: 1.0}
# The comparison's phases (app/analysis, docs/analysis.md): each starts at a kinematic event of
# the arm, found on the observed and the reference keypoints alike. The four arm phases of
# Chollet, Chalies & Chatard (2000) Int J Sports Med 21:54 (index of coordination): entry and
# catch (entry to the start of the backward sweep), pull (to the hand under the shoulder), push
# (to the hand's exit), recovery (to the next entry).
analysis_phases:
  - {name: entry, starts: entry}
  - {name: pull, starts: sweep_start}
  - {name: push, starts: under_shoulder}
  - {name: recovery, starts: exit}
key_poses:
  - phase: entry
    targets: {l_shoulder_flexion: 170, l_shoulder_abduction: 5, l_elbow_flexion: 5, waist_rotation: -30, l_hip_flexion: 8, l_knee_flexion: 5, l_ankle_plantarflexion: 70}
  - phase: catch
    targets: {l_shoulder_flexion: 145, l_shoulder_abduction: 0, l_elbow_flexion: 5, waist_rotation: -35, l_hip_flexion: -3, l_knee_flexion: 20, l_ankle_plantarflexion: 70}
  - phase: pull
    targets: {l_shoulder_flexion: 90, l_shoulder_abduction: 0, l_elbow_flexion: 5, waist_rotation: -35, l_hip_flexion: 8, l_knee_flexion: 5, l_ankle_plantarflexion: 70}
  - phase: push
    targets: {l_shoulder_flexion: 15, l_shoulder_abduction: 0, l_elbow_flexion: 5, waist_rotation: -20, l_hip_flexion: -3, l_knee_flexion: 20, l_ankle_plantarflexion: 70}
  - phase: exit
    targets: {l_shoulder_flexion: -45, l_shoulder_abduction: 20, l_elbow_flexion: 30, waist_rotation: 30, l_hip_flexion: 8, l_knee_flexion: 5, l_ankle_plantarflexion: 70}
  - phase: recovery
    targets: {l_shoulder_flexion: -30, l_shoulder_abduction: 88, l_elbow_flexion: 40, waist_rotation: 35, l_hip_flexion: -3, l_knee_flexion: 20, l_ankle_plantarflexion: 70}
  - phase: recovery
    targets: {l_shoulder_flexion: 170, l_shoulder_abduction: 88, l_elbow_flexion: 30, waist_rotation: 35, l_hip_flexion: 8, l_knee_flexion: 5, l_ankle_plantarflexion: 70}
  - phase: recovery
    targets: {l_shoulder_flexion: 175, l_shoulder_abduction: 30, l_elbow_flexion: 20, waist_rotation: 20, l_hip_flexion: -3, l_knee_flexion: 20, l_ankle_plantarflexion: 70}
