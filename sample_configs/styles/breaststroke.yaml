# Breaststroke (prone, symmetric), tuned against the 25 m swim (surface drag law,
# default water and body): mean 0.74 m/s, reached, roll <= 2 deg. Six key-poses of 0.25 s.
#
# Sources for the poses and their order:
# - Maglischo, E.W. (2003) Swimming Fastest, ch. 12 (breaststroke): outsweep with the palms
#   pitched outward-backward, downsweep/catch with high elbows, insweep of the hands under the
#   chest, arm recovery forward in streamline, legs recovered while the arms recover, kick into
#   the glide.
# - Schleihauf, R.E. (1979) A hydrodynamic analysis of swimming propulsion (Swimming III): the
#   hand works as a pitched foil in the sculling sweeps (outsweep, insweep), palm leading.
# - Chollet, D., Seifert, L. et al. (2004, 2005; J Sports Sci / Int J Sports Med): arm-leg
#   coordination of breaststroke; the legs recover during the arm recovery and kick as the arms
#   extend (continuous/"superposition" timing at race pace).
# - Vilas-Boas, J.P. (1996) Speed fluctuations and energy cost of different breaststroke
#   techniques: large intra-cycle speed variation (speed_cv ~0.3-0.4 here).
#
# Kinematics (prone: shoulder flexion 180 = streamline forward; abduction > 90 lifts the arm
# over the gimbal pole; world frame x forward, z up):
# - outsweep: arms spread forward-out-down (flexion 120, abduction 70), humerus externally
#   rotated (-90) and forearm supinated (wrist_pronation -80) so the PALM faces out-back and
#   leads the sweep (measured: cos(palm normal, hand velocity) = +0.5).
# - catch/insweep: high elbow (internal rotation 70, elbow 80), then the hands sweep down-back-in
#   under the chest (flexion 0, abduction 45, elbow 150), palm leading (cos +0.7..+0.8); the
#   breath is taken here (breathing preset).
# - recovery: hands shoot forward under the head, fingertips first (forearm long axis along the
#   velocity, |cos| 0.94; palm edge-on, cos -0.07); legs start to draw up.
# - leg_recovery: heels up (hip 40, knee 100), knees apart (abduction 40), hip externally
#   rotated (-35) and ankles dorsiflexed (-10) so the soles face back (sole normal ~(-0.8, -0.4,
#   +0.4) in the static pose); abduction 40 keeps the feet from crossing (no self-contact).
# - kick: hips and knees extend, legs close (abduction 20 -> 0), feet dorsiflexed (-20) during
#   the drive; then plantarflexed (75) and streamlined in the following poses.
# Note (measured, see docs/swimming.md): in this model the kick is net drag at these speeds; the same
# arm stroke without any kick swims 0.86 m/s.
orientation: prone
cycle_duration_s: 1.5
alternate: false
breathing: breaststroke_every_stroke
gain_scale: {}
# The comparison's phases (app/analysis, docs/analysis.md): each starts at a kinematic event of
# the arms: the propulsive sweep (out and in, from the hands' most forward point) and the
# recovery with the glide (from their most backward point; Seifert & Chollet 2005).
analysis_phases:
  - {name: pull, starts: sweep_start}
  - {name: recovery, starts: sweep_end}
key_poses:
  - phase: outsweep  # arms: palm-led outsweep; legs: closing/streamlining after the kick
    targets: {shoulder_flexion: 120, shoulder_abduction: 70, shoulder_rotation: -90, wrist_pronation: -80, hip_flexion: 0, knee_flexion: 0, hip_abduction: 20, hip_rotation: 0, ankle_plantarflexion: -20}
  - phase: catch  # high-elbow catch; legs together, pointed
    targets: {shoulder_flexion: 40, shoulder_abduction: 135, shoulder_rotation: 70, elbow_flexion: 80, wrist_pronation: 70, ankle_plantarflexion: 75}
  - phase: insweep  # hands sweep in under the chest; breath
    targets: {shoulder_flexion: 0, shoulder_abduction: 45, shoulder_rotation: 50, elbow_flexion: 150, wrist_pronation: 60, ankle_plantarflexion: 75}
  - phase: recovery  # arms forward fingertips first; heels begin to rise
    targets: {shoulder_flexion: 125, shoulder_abduction: -10, shoulder_rotation: -70, elbow_flexion: 110, wrist_pronation: 40, hip_flexion: 0, knee_flexion: 70, ankle_plantarflexion: 75}
  - phase: leg_recovery  # arms in streamline (glide); legs fully recovered, soles back
    targets: {shoulder_flexion: 180, wrist_pronation: -10, hip_flexion: 40, knee_flexion: 100, hip_abduction: 40, hip_rotation: -35, ankle_plantarflexion: -10}
  - phase: kick  # whip kick drive and leg closing while the arms glide
    targets: {shoulder_flexion: 180, wrist_pronation: -10, hip_flexion: 0, knee_flexion: 0, hip_abduction: 20, hip_rotation: 0, ankle_plantarflexion: -20}
