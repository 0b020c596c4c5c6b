lungs_preset: human  # tuned at the human float (swimmer.yaml lungs.presets; --lungs overrides)
#
# Backstroke (issue 11): supine, left arm given, the right arm half a cycle later (the arms in
# opposition: Chollet, Seifert & Carter 2008, J Sports Sci 26(7):675, "Arm coordination in elite
# backstroke swimmers": index of coordination near -10..-15 %, close to opposition), posed for the
# ball-joint shoulder (ball_joints below, whatever swimmer.yaml says): each key-pose's
# shoulder_flexion / _abduction / _rotation are the Euler angles of the upper arm's orientation
# (sim/ball.py) and the PD turns the arm the short way between them, so the pull no longer has to
# unwind at the gimbal pole under water (the old style's "unwind" key-pose is gone). A six-beat
# flutter kick on the legs' own clock (legs: per_cycle 3, the right leg half a leg cycle behind).
#
# Sources for the poses and their timing:
# - Maglischo, E. W. (2003), Swimming Fastest, ch. 10 "Backstroke": entry little finger first
#   just outside the shoulder, a first downsweep to the catch with the elbow starting to bend,
#   the upsweep with the elbow bent about 90-100 degrees at mid-pull, a second downsweep (push)
#   to below the thigh, release and a straight-arm recovery over the shoulder; the body rolls
#   toward the pulling arm; a six-beat flutter kick, the knee bending on the downbeat and
#   extending through the upbeat.
# - Chollet, Seifert & Carter (2008), above: the four arm phases (entry and catch, pull, push,
#   recovery) used by the comparison (analysis_phases).
# - Psycharakis, S. G. & Sanders, R. H. (2010), Body roll in swimming: a review, J Sports Sci
#   28(3):229-236: shoulders roll more than hips; backstroke roll is about 48-52 degrees each
#   way and symmetric (issue 11's figure: target the two sides within 10 degrees).
# - Craig, A. B. & Pendergast, D. R. (1979), Med Sci Sports 11:278: speed varies within the
#   cycle less in backstroke than in butterfly and breaststroke.
#
# Directions below are of the upper arm and forearm in the trunk frame (up = out of the chest,
# i.e. the sky when supine and level; left; head), from the model's forward kinematics (of the
# targets before the retuning at the human float below, which moved each 10 deg at most). Labels:
# the key-pose names are where the state machine says an event happens; the entry and exit
# labels are placed where the hand goes in and comes out (a target held over two key-poses
# with different names: the first part of the arm's move to the catch is labelled entry, the
# arm still reaching overhead in the air is labelled recovery; likewise push / exit).
#
# Tuned (CMA-ES over the key-poses' angles within the joint ranges, shares, body_roll, waist
# rotation, the legs' clock, the cycle and the shoulder gain, from a hand-posed start; score =
# speed with penalties from app/analysis/kinematics.py: roll, labels, arm phases, elbow, knee,
# kicks, speed cv, line-holding, and on 25 m how many of test_steering.py's five edited styles
# still reach: 4 of 5, the hips +30 one misses) on 15 and 25 m swims at the thesis' float
# (610/710 kg/m^3 torso): 1.57 m/s (1.33 before issue 11). The exit and recovery flexions were
# raised by hand after that search so that the hand clears the water at a 1.4 s cycle too.
# Retuned for the human float (810/885 kg/m^3 torso, whole body 955/990), where that stroke swam
# 1.44 m/s but its hand was out of the water for only ~13-15% of a cycle, too short for the event
# detector's dwell (15% of the period), so one cycle had no exit: 0.04 of the cycle added to the 'exit continued'
# key-pose's (the arm starting up out of the water) share taken from the push, then CMA-ES
# (popsize 10, sigma 0.15, 80 evaluations, each target within 10 deg of that start and the joint
# range) on 25 m swims, score = speed with penalties for errors of the kinematics measures,
# labels more than 6% of a cycle off, the hand out of the water less than 20% of a cycle in any
# cycle, roll asymmetry, kicks other than 6, speed cv over 0.16, elbow at the deepest hand over
# 135, trunk incline over 5 deg, and test_steering.py's elbow +40 and shoulder abduction -30
# edits not reaching. (Searches without the steering edits and the elbow penalty found 1.6-2.0
# m/s with a straight-arm pull, elbow 175-180, and the edited styles missing the target: dropped.)
# Measured at 25 m (surface drag, v = 8, human float): 1.48 m/s, reached; shoulder roll +36 / -35
#   (hips +31 / -15); key-pose labels entry +1% (largest 3%), exit +2% (4%) of a cycle; the hand
#   out of the water at least 23% of every cycle; the four arm phases found in every cycle (entry
#   6 / pull 28 / push 42 / recovery 24 %), at the default cycle and at 1.4 s; elbow included
#   angle 135 at the deepest hand; 6 kicks a cycle, knee 0 to 27 degrees; speed cv 0.12; trunk
#   incline 9 deg head up (13 before the retuning); 11% of the body above water (time mean);
#   steering 25 and 45 m within 0.3 m of the line; test_steering.py's edited styles: 4 of 5
#   reach (the hips +30 one misses, 1.1 m off).
# What a coach will still see: the elbow bends only to about 135
#   degrees included (Maglischo: flexed about 90-100 at mid-pull) and the forearm points down,
#   the hand below the elbow, where a swimmer sweeps the hand up near the surface with the elbow
#   down; the push ends deep under the hips; the recovery is quicker than a swimmer's (about a
#   quarter of the cycle against about a third) and the hand leaves the water over the thigh;
#   the shoulders roll about 35-36 each way (published 48-52); the knee bends 27 at most (its
#   target 53 is not reached in the time); the body floats with ~11% above water, head up ~9
#   degrees.
# Tried and dropped: bent-elbow pulls with the forearm up (hand near the surface) swam
# backwards or at 0.2-0.5 m/s in this drag law (the hand left the water); knees bent 35 on both
# beats cost 0.4 m/s.
#
# gain_scale shoulder ~0.28 (docs/swimming.md "Servo speed"): a lower kp lowers the stable PD's
# damping and lets the arm turn faster. Cycle 1.02 s: ~59 strokes/min (elite 200 m about 50-55).
# Breathing: backstroke_every_2nd.
ball_joints: [shoulder]
orientation: supine
cycle_duration_s: 1.0216
alternate: true
breathing: backstroke_every_2nd
gain_scale: {shoulder: 0.282}
# The comparison's phases (app/analysis, docs/analysis.md): each starts at a kinematic event of
# the arm; the four arm phases of Chollet, Seifert & Carter (2008): entry and catch, pull, push,
# recovery, as in front crawl.
analysis_phases:
  - {name: entry, starts: entry}
  - {name: pull, starts: sweep_start}
  - {name: push, starts: under_shoulder}
  - {name: recovery, starts: exit}
key_poses:
  # recovery, its end: the arm straight overhead in the air, just wide of the head (upper arm
  # (0, 0.36, 0.93)), the little finger leading (pronation -46): reaching for the entry; the
  # body rolled to this side (left up)
  - phase: recovery
    share: 0.0712
    body_roll: 23.4
    targets: {l_shoulder_flexion: 179.3, l_shoulder_abduction: 19.5,
              l_shoulder_rotation: -27.6, l_elbow_flexion: 16.4,
              l_wrist_pronation: -45.9, waist_rotation: 16.5}
  # recovery, the last moment in the air: the arm turns toward the catch's pose (its targets from
  # here on) before the hand is in
  - phase: recovery
    share: 0.0171
    body_roll: -22.3
    targets: {l_shoulder_flexion: 162.6, l_shoulder_abduction: 18.4,
              l_shoulder_rotation: -37.7, l_elbow_flexion: 39.3,
              l_wrist_pronation: -61.4, waist_rotation: 35}
  # entry: the hand goes in just outside the shoulder and sinks: the first downsweep to the
  # catch; the upper arm still overhead (0.27, 0.26, 0.93), the elbow bending (39) with humeral
  # rotation -38 so that the forearm points down and out (-0.38, 0.56, 0.73); the trunk rolls
  # toward this arm (waist rotation 35, body_roll -22)
  - phase: entry
    share: 0.2066
    body_roll: -22.3
    targets: {l_shoulder_flexion: 162.6, l_shoulder_abduction: 18.4,
              l_shoulder_rotation: -37.7, l_elbow_flexion: 39.3,
              l_wrist_pronation: -61.4, waist_rotation: 35}
  # catch: the same targets held, the hand at its deepest reach ahead of the shoulder
  - phase: catch
    share: 0.0541
    body_roll: -22.3
    targets: {l_shoulder_flexion: 162.6, l_shoulder_abduction: 18.4,
              l_shoulder_rotation: -37.7, l_elbow_flexion: 39.3,
              l_wrist_pronation: -61.4, waist_rotation: 35}
  # pull (upsweep and the sweep back): the upper arm out to the side and down (-0.41, 0.82,
  # -0.40), the elbow bent 72 with the forearm down and back (-0.75, -0.16, -0.64): the hand
  # sweeps back past the shoulder, palm toward the feet
  - phase: pull
    share: 0.1055
    body_roll: -6.2
    targets: {l_shoulder_flexion: 134.9, l_shoulder_abduction: 121.6,
              l_shoulder_rotation: -82, l_elbow_flexion: 72.3,
              l_wrist_pronation: 51.6, waist_rotation: 14.7}
  # push (second downsweep): the arm straightening (elbow 0) back and down past the hip
  # (-0.58, 0.18, -0.80); the body rolls the other way (body_roll +48) as the other arm catches
  - phase: push
    share: 0.2948
    body_roll: 48
    targets: {l_shoulder_flexion: -38.8, l_shoulder_abduction: 12.4,
              l_shoulder_rotation: 70, l_elbow_flexion: 0,
              l_wrist_pronation: -49.8, waist_rotation: -25.8}
  # push, its end: the arm at the thigh, rising toward the surface (the exit's targets: upper
  # arm (0.35, -0.32, -0.88), in over the thigh); labelled push until the hand leaves the water
  - phase: push
    share: 0.0717
    body_roll: -28.2
    targets: {l_shoulder_flexion: 27, l_shoulder_abduction: -21.6,
              l_shoulder_rotation: 40.2, l_elbow_flexion: 0,
              l_wrist_pronation: -62.1, waist_rotation: -1.2}
  # exit (release): the hand comes out of the water at the thigh, thumb first
  - phase: exit
    share: 0.023
    body_roll: -28.2
    targets: {l_shoulder_flexion: 27, l_shoulder_abduction: -21.6,
              l_shoulder_rotation: 40.2, l_elbow_flexion: 0,
              l_wrist_pronation: -62.1, waist_rotation: -1.2}
  # exit, continued: the straight arm starts up out of the water (the recovery's targets from here)
  - phase: exit
    share: 0.1172
    body_roll: -23.7
    targets: {l_shoulder_flexion: 62.3, l_shoulder_abduction: 25.8,
              l_shoulder_rotation: 37.2, l_elbow_flexion: 3,
              l_wrist_pronation: -9.4, waist_rotation: 37.9}
  # recovery: the straight arm swings up over the shoulder toward the sky (0.87, 0.40, -0.28)
  - phase: recovery
    share: 0.0388
    body_roll: -23.7
    targets: {l_shoulder_flexion: 62.3, l_shoulder_abduction: 25.8,
              l_shoulder_rotation: 37.2, l_elbow_flexion: 3,
              l_wrist_pronation: -9.4, waist_rotation: 37.9}
legs:
  per_cycle: 3
  key_poses:
    # downbeat: the hip extends (-13.5, the leg sinks) with the knee bending (target 53, reached
    # about 27), the foot pointed
    - phase: downbeat
      share: 0.4693
      targets: {l_hip_flexion: -13.5, l_knee_flexion: 53, l_ankle_plantarflexion: 69.8}
    # upbeat: the hip flexes (10) and the knee straightens: the leg kicks up toward the surface;
    # three of each leg per arm cycle, the legs in opposition (legs: per_cycle 3)
    - phase: upbeat
      share: 0.5307
      targets: {l_hip_flexion: 9.9, l_knee_flexion: 0.8, l_ankle_plantarflexion: 68.6}
