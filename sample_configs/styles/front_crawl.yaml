lungs_preset: human  # tuned at the human float (swimmer.yaml lungs.presets; --lungs overrides)
#
# Front crawl (issue 11): seven key-poses per arm cycle, the left arm given, the right arm half
# a cycle behind on its own clock; posed for the ball-joint shoulder (ball_joints below, whatever
# swimmer.yaml says): each key-pose's l_shoulder_flexion / _abduction / _rotation are the Euler
# angles of the upper arm's orientation (sim/ball.py) and the PD turns the arm the short way
# between them, so the recovery no longer swings the straight arm out through the gimbal pole.
# A six-beat kick on the legs' own clock (legs: per_cycle 3, the right leg half a leg cycle
# behind: three downbeats of each leg per arm cycle, the legs in opposition).
# The head is held down, looking at the bottom (neck flexion 43 deg in every key-pose), and the
# waist a little flexed (18.6 deg): with the kick they keep the trunk near level at the human
# float, where the dense legs tip it head up (Maglischo 2003 ch. 14, body position).
#
# Sources for the poses and their timing:
# - Maglischo, E. W. (2003), Swimming Fastest, ch. 7 "Front crawl": entry in front of the
#   shoulder, the arm extending forward, downsweep to the catch, insweep under the chest with the
#   elbow bent (the high-elbow pull), upsweep (push) back past the thigh, release with the elbow
#   first, a recovery with the elbow high and the hand below it and close to the body; the
#   six-beat kick; ch. 14, body position: the body near horizontal, the head in line.
# - Chollet, D., Chalies, S., Chatard, J. C. (2000), A new index of coordination for the crawl,
#   Int J Sports Med 21:54-59: the four arm phases (entry and catch, pull, push, recovery) the
#   comparison uses, their shares (elite sprint about 35/22/14/28 % of the cycle) and the index
#   of coordination (catch-up, negative, at middle-distance pace).
# - Psycharakis, S. G., Sanders, R. H. (2010), Body roll in swimming: a review, J Sports Sci
#   28:229-236: shoulder roll about 45-60 degrees each side, the hips rolling less.
# - Deschodt et al. (1999) Eur J Appl Physiol 80:192 (kick amplitude); Craig & Pendergast (1979)
#   (stroke rates).
#
# Directions below are of the upper arm and forearm in the prone trunk frame (x to the head, y out
# to the swimmer's left, z to the back, i.e. up), from the model's forward kinematics, for each
# key-pose's target; the arm lags its targets (the servos), so what the hand does is in the
# measured figures, not in these directions.
# Tuned: a hand-posed start (directions from the sources solved to angles by least squares on
# the forward kinematics), then CMA-ES (the cma package; popsize 12, in a space normalised per
# parameter) at the old float (sigma 0.2, 0.15, 0.12; about 1040 evaluations), then again at the
# human float from that result with the head and waist added (neck flexion and waist flexion
# targets, the same in every key-pose; sigma 0.15, 0.1, then 0.05 with the steering edits scored
# too; 1640 evaluations) over every key-pose's shoulder, elbow, waist rotation and body_roll
# targets, the shares, the legs' clock, the waist and neck flexion, the cycle and the shoulder
# and elbow gains; score = 1.5 x speed minus penalties for each issue 11 target missed
# (app/analysis/kinematics.py), the trunk incline beyond 6 deg among them, and for weak steering
# (the identified turn rates, and a swim to (10, 10) m that must reach it), an unreached or
# missed swim scoring worst; on 25 m swims. The elbow target in pull and push is kept at most
# 108 (tests/app/test_analyze.py bends it 40 more).
# Measured at 25 m (surface drag, v = 8, the human float: torso 810/885 kg/m^3, whole body
# 955/990; strokelab kinematics): 1.26 m/s, reached; elbow at the deepest hand 120.1 deg (target
# 90-130); recovery with the elbow above the hand 81.0% of it (target >= 70), the hand at most
# 0.52 m from the midline (<= 0.6); shoulder roll +45.1 / -46.9 deg, hips +29.3 / -36.3; 6 kicks
# every cycle; arm phases entry+catch / pull / push / recovery 32.9 / 17.0 / 17.0 / 33.1 %
# (published 35/22/14/28); index of coordination -17.7% (target -20 to 0); key-pose labels
# against the hand: entry 0.0 (1.1), exit -0.1 (2.2) (% of a cycle, median (largest); target
# within 8); trunk incline 4.5 deg head up (target within 8); 9.5% of the body above water. At
# the old float (--lungs thesis, 610/710 kg/m^3 torso) the crawl tuned for it swam 1.14 m/s with
# the trunk 10.1 deg head up.
# What a coach will still see that is not right:
# - the trunk is near level (about 5 degrees head up) only with the head held down hard (neck
#   flexion target 42.7, the chin toward the chest, where an elite swimmer keeps the head in line
#   and looks down and a little forward) and the waist flexed (18.6, a slight pike); the body
#   still floats high (about 9.5% above water at the human float, against a few % published);
# - the elbow bends in the insweep, not at the catch: the catch pose is straight-armed (elbow
#   target 0; the optimiser found the straight downsweep faster), so the forearm is not yet
#   vertical early in the pull as in an elite high-elbow catch;
# - the shoulder roll is at the low end of the published range (about 45 and 47), the hips
#   roll about 29 and 36, more than the 18-25 published;
# - the push (about 17% of the cycle) is longer than Chollet's 14%, the pull shorter (about 17
#   against 22); the index of coordination (about -18) is more catch-up than the elite -10;
# - the kick is from the hip with the knee almost still (knee 15-20 deg) and is net drag in this
#   fluid model; its downbeat is the slower half of the leg cycle.
# - the cycle is 1.26 s (about 48 cycles/min, within the elite 45-55 of Craig & Pendergast
#   1979); the kick-to-arm timing was left to the optimiser, not set to Maglischo's.
# Steering: it holds the line at 25 and 45 m (at most 0.44 m off) and reaches (10, 10) m; of
# tests/sim/test_steering.py's five crawl edits applied to this file four (elbow +40, ankle
# -40, shoulder abduction +30, hip +30) reach 25 m (the test asks four): knee +40 strays 1 m
# off the line at 9 s (its own turning grows to ~20 deg/s under way). Hip +30 reaches since
# the steering uses the per-cycle turn rates while getting up to speed and the arms first
# (steering.lead_deg_s in swim.yaml).
#
# Gains: the shoulder's servo at 0.354 of its default, which lowers its damping (kp dt
# of the stable PD, docs/swimming.md "Servo speed") so that the arm can recover fast enough.
# Breathing: every second stroke (Table 4.1 pattern).
ball_joints: [shoulder]
orientation: prone
cycle_duration_s: 1.2587
alternate: true
breathing: crawl_every_2nd
gain_scale: {shoulder: 0.354, elbow: 0.243, waist: 1.0}
# The comparison's phases (app/analysis, docs/analysis.md): each starts at a kinematic event of
# the arm, found on the observed and the reference keypoints alike; Chollet et al. (2000).
analysis_phases:
- {name: entry, starts: entry}
- {name: pull, starts: sweep_start}
- {name: push, starts: under_shoulder}
- {name: recovery, starts: exit}
key_poses:
  # entry: the hand goes in ahead of the shoulder and the arm extends forward (upper arm (0.88,
  # 0.46, 0.08), forearm (0.92, -0.33, -0.20)); the shoulders roll toward this arm; pelvis roll
  # -5, waist rotation -22
  - phase: entry
    share: 0.1815
    body_roll: -4.8
    targets: {l_shoulder_flexion: 5.4, l_shoulder_abduction: 152.7, l_shoulder_rotation: -67.9, l_elbow_flexion: 49.7, waist_rotation: -21.9, waist_flexion: 18.6, neck_flexion: 42.7}
  # catch (downsweep): the arm presses down and forward (upper arm (1.00, 0.00, 0.08), forearm
  # (1.00, 0.00, 0.07), elbow flexion target 0); pelvis roll +1, waist rotation -13
  - phase: catch
    share: 0.1296
    body_roll: 0.7
    targets: {l_shoulder_flexion: 4.6, l_shoulder_abduction: 180.0, l_shoulder_rotation: 32.2, l_elbow_flexion: 0.5, waist_rotation: -13.4, waist_flexion: 18.6, neck_flexion: 42.7}
  # pull (insweep): upper arm down and back (-0.14, 0.63, -0.76), forearm in under the chest
  # (0.91, -0.37, -0.21), humeral internal rotation 19 and the elbow bent (flexion target 101):
  # the elbow bends to its included angle at the deepest hand here; pelvis roll -21, waist
  # rotation +8
  - phase: pull
    share: 0.159
    body_roll: -21.0
    targets: {l_shoulder_flexion: 79.9, l_shoulder_abduction: 39.2, l_shoulder_rotation: 18.7, l_elbow_flexion: 101.3, waist_rotation: 8.1, waist_flexion: 18.6, neck_flexion: 42.7}
  # push (upsweep): the arm straightens back along the body (-0.99, -0.13, 0.02) and the hand
  # pushes back past the thigh; pelvis roll -12, waist rotation +12
  - phase: push
    share: 0.2145
    body_roll: -11.6
    targets: {l_shoulder_flexion: -1.0, l_shoulder_abduction: -7.4, l_shoulder_rotation: 70.0, l_elbow_flexion: 0.0, waist_rotation: 11.6, waist_flexion: 18.6, neck_flexion: 42.7}
  # exit (release): the elbow leads up and back (upper arm (-0.49, 0.28, 0.83)), the forearm
  # still back (-0.44, -0.90, 0.07), elbow bent; the body rolls the other way, lifting this
  # shoulder; pelvis roll +14, waist rotation +29
  - phase: exit
    share: 0.0422
    body_roll: 14.5
    targets: {l_shoulder_flexion: -59.6, l_shoulder_abduction: 16.5, l_shoulder_rotation: 70.0, l_elbow_flexion: 88.9, waist_rotation: 28.6, waist_flexion: 18.6, neck_flexion: 42.7}
  # recovery: elbow high, the upper arm pointing up (-0.65, 0.24, 0.72), the forearm folded
  # forward (0.91, -0.35, 0.22) (elbow flexion target 121): the hand carried low and close to
  # the body; pelvis roll +51, waist rotation +2
  - phase: recovery
    share: 0.0948
    body_roll: 50.6
    targets: {l_shoulder_flexion: 132.0, l_shoulder_abduction: 166.1, l_shoulder_rotation: -15.8, l_elbow_flexion: 121.0, waist_rotation: 2.3, waist_flexion: 18.6, neck_flexion: 42.7}
  # recovery: the upper arm swings forward and out (0.75, 0.57, 0.32), the forearm down and in
  # toward the entry (0.95, 0.24, -0.19); pelvis roll +18, waist rotation +8
  - phase: recovery
    share: 0.1784
    body_roll: 17.5
    targets: {l_shoulder_flexion: 23.0, l_shoulder_abduction: 145.0, l_shoulder_rotation: -25.5, l_elbow_flexion: 37.6, waist_rotation: 7.7, waist_flexion: 18.6, neck_flexion: 42.7}
legs:
  per_cycle: 3
  key_poses:
    # upbeat: the hip extends, the knee bends, the foot pointed
    - phase: upbeat
      share: 0.3296
      targets: {l_hip_flexion: -22.4, l_knee_flexion: 16.9, l_ankle_plantarflexion: 53.7}
    # kick (downbeat): the hip flexes and the knee straightens; modest amplitude (kicks are net
    # drag in the flat-plate law)
    - phase: kick
      share: 0.6704
      targets: {l_hip_flexion: 9.2, l_knee_flexion: 17.1, l_ankle_plantarflexion: 69.3}
