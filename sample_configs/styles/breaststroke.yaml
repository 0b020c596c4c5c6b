# Breaststroke (issue 11; prone, symmetric: unsided joint names set both sides), posed for the
# ball-joint shoulder (ball_joints below, whatever swimmer.yaml says: each key-pose's shoulder_flexion /
# _abduction / _rotation are the Euler angles of the upper arm's orientation, sim/ball.py, and the
# PD turns the arm the short way between them). Seven key-poses with their own shares of the
# cycle: the arms' sweeps are quick, the glide long.
#
# Sources for the poses and their order:
# - Maglischo, E.W. (2003) Swimming Fastest, ch. 12 (breaststroke): outsweep with the palms
#   pitched outward-backward, catch with high elbows, insweep of the hands under the chest, arm
#   recovery forward, legs recovered while the arms recover, kick as the arms extend, glide.
# - Schleihauf, R.E. (1979) A hydrodynamic analysis of swimming propulsion (Swimming III): the
#   hand works as a pitched foil in the sculling sweeps (outsweep, insweep), palm leading.
# - Chollet, D., Seifert, L., Leblanc, H., Boulesteix, L., Carter, M. (2004) Int J Sports Med
#   25:486 (arm-leg coordination; the glide T1 from the end of the kick to the outsweep) and
#   Leblanc, Seifert, Baudry & Chollet (2005) Int J Sports Med 26:787: glide 12% of the cycle in
#   elite men, 20% non-elite (31% non-elite women); target 12-31.
# - Knee flexed about 135-140 deg at the end of the leg recovery (issue 11; target >= 110).
# - Vilas-Boas, J.P. (1996): large intra-cycle speed variation.
#
# Directions below are of the upper arm and forearm in the prone trunk frame (x to the head, y out
# to the swimmer's left, z to the back, i.e. up), from the model's forward kinematics.
# Tuned (CMA-ES over angles, shares, legs, cycle and shoulder gain, from the shipped poses with a
# glide key-pose added; score = speed with penalties from app/analysis/kinematics.py) on 15 m swims,
# checked on 25 m (surface drag, v = 8, 610/710 kg/m^3 torso): 1.29 m/s, reached, roll 0; knee
# flexion at the end of the leg recovery 114 deg; glide (T1) 18% of the cycle; outsweep and kick
# labels within 1% of the limbs.
# What a coach will still see: the arm recovery is not the textbook one. The optimiser's fastest
# recovery brings the elbows forward first with the forearms folded back above them (the hands
# pass over the head, above the water, before they shoot forward): with the flat-plate drag law,
# hands recovered under the chin (Maglischo's recovery, posed by IK and tuned the same way) swam
# only 0.45 m/s. Hip abduction 45 in the leg recovery keeps the feet from passing through each
# other (no self-contact); no tibial rotation in this body for the whip.
#
# Cycle 1.5718 s (~38 strokes/min). gain_scale shoulder
# 0.414: a lower kp lowers the stable PD's damping so the arms move faster
# (docs/swimming.md "Servo speed").
# posed for the ball-joint shoulder (sim/ball.py): this style's body has one whatever
# swimmer.yaml says (the hinge chain's Euler paths swim these key-poses differently)
ball_joints: [shoulder]
orientation: prone
cycle_duration_s: 1.5718
alternate: false
breathing: breaststroke_every_stroke
gain_scale: {shoulder: 0.414}
# The comparison's phases (app/analysis, docs/analysis.md): each starts at a kinematic event of
# the arms: the propulsive sweep (out and in, from the hands' most forward point) and the
# recovery with the glide (from their most backward point; Seifert & Chollet 2005).
analysis_phases:
  - {name: pull, starts: sweep_start}
  - {name: recovery, starts: sweep_end}
key_poses:
  # outsweep: arms straight out to the sides at the surface (0.01, 1.0, -0.07), humerus
  # externally rotated (-90) and forearm supinated (wrist -66): palms face out-back and lead;
  # legs closed and pointed after the glide
  - phase: outsweep
    share: 0.1364
    targets: {shoulder_flexion: 96, shoulder_abduction: 86, shoulder_rotation: -90, wrist_pronation: -66, hip_abduction: 0, ankle_plantarflexion: 75}
  # catch: elbows high: the upper arm is driven forward-up (0.75, 0.17, 0.63) with the elbow bent
  # 85 so the forearm hangs down (0.67, 0.19, -0.72); the hands reach their deepest here (elbow
  # 105 measured)
  - phase: catch
    share: 0.1502
    targets: {shoulder_flexion: 40, shoulder_abduction: 170, shoulder_rotation: 10, elbow_flexion: 85, wrist_pronation: 70, ankle_plantarflexion: 75}
  # insweep: the hands sweep in and back under the chest: upper arm back and out
  # (-0.67, 0.72, 0.17), elbow 143, forearm inward (0.10, -0.93, -0.35); the breath
  - phase: insweep
    share: 0.0954
    targets: {shoulder_flexion: -14, shoulder_abduction: 46, shoulder_rotation: 59, elbow_flexion: 143, wrist_pronation: 60, ankle_plantarflexion: 75}
  # recovery: the elbows come forward first (upper arm forward, (0.99, -0.02, -0.12)) with the
  # forearm folded back (elbow 148); the legs start to draw up (hips 19, knees 108, apart 30)
  - phase: recovery
    share: 0.1432
    targets: {shoulder_flexion: 173, shoulder_abduction: -1, shoulder_rotation: -51, elbow_flexion: 148, wrist_pronation: 40, knee_flexion: 108, hip_flexion: 19, hip_abduction: 30, ankle_plantarflexion: 40}
  # leg_recovery: the arms extend forward into the streamline; the legs are fully recovered:
  # heels up (knee 112; measured 114), hips flexed 12, knees apart (abduction 45), hips
  # externally rotated (-30), ankles dorsiflexed (-19) so the soles face back
  - phase: leg_recovery
    share: 0.1346
    targets: {shoulder_flexion: 180, wrist_pronation: -10, hip_flexion: 12, knee_flexion: 112, hip_abduction: 45, hip_rotation: -30, ankle_plantarflexion: -19}
  # kick: the whip kick's drive: hips and knees extend, legs close (abduction 4), feet
  # dorsiflexed (-20), arms in streamline
  - phase: kick
    share: 0.1189
    targets: {shoulder_flexion: 180, wrist_pronation: -10, hip_flexion: 0, knee_flexion: 0, hip_abduction: 4, hip_rotation: 0, ankle_plantarflexion: -20}
  # glide: streamline, legs together, feet pointed (75): the glide (T1 18% of the cycle)
  - phase: glide
    share: 0.2213
    targets: {shoulder_flexion: 180, wrist_pronation: -10, ankle_plantarflexion: 75}
