# Kept from before the human float (issue 11): posed and tuned at the thesis' lungs (610/710 kg/m^3,
# the whole body floating 15-20% above water), which this file asks for itself. The shipped
# sample_configs/styles/backstroke.yaml is tuned at the human float; this one reproduces earlier runs.
lungs_preset: thesis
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
# i.e. the sky when supine and level; left; head), from the model's forward kinematics. Labels:
# the key-pose names are where the state machine says an event happens; the entry and exit
# labels are placed where the hand goes in and comes out (a target held over two key-poses
# with different names: the first part of the arm's move to the catch is labelled entry, the
# arm still reaching overhead in the air is labelled recovery; likewise push / exit).
#
# Tuned (CMA-ES over the key-poses' angles within the joint ranges, shares, body_roll, waist
# rotation, the legs' clock, the cycle and the shoulder gain, from a hand-posed start; score =
# speed with penalties from app/analysis/kinematics.py: roll, labels, arm phases, elbow, knee,
# kicks, speed cv, line-holding, and on 25 m how many of test_steering.py's five edited styles
# still reach: 4 of 5, the hips +30 one misses) on 15 and 25 m swims; measured at 25 m
# (surface drag, v = 8, 610/710 kg/m^3 torso): 1.57 m/s (1.33 before), reached;
#   shoulder roll +37 / -39 (hips +31 / -21); key-pose labels entry 0% (largest 1%), exit +1%
#   (1%) of a cycle; the four arm phases found in every cycle (entry 5 / pull 31 / push 49 /
#   recovery 16 %), at the default cycle and at 1.4 s; elbow included angle 132 at the deepest
#   hand (131 at its least under water); 6 kicks a cycle, knee 0 to 31 degrees; speed cv 0.15;
#   steering 25 and 45 m within 0.2 m of the line. The exit and recovery flexions (22, 72) were
#   raised by hand after the search so that the hand clears the water at a 1.4 s cycle too.
# What a coach will still see: the elbow bends only to about 130
#   degrees included (Maglischo: flexed about 90-100 at mid-pull) and the forearm points down,
#   the hand below the elbow, where a swimmer sweeps the hand up near the surface with the elbow
#   down; the push ends deep under the hips; the recovery is quick (about 16% of the cycle
#   against about a third) and the hand leaves the water over the thigh; the shoulders roll
#   about 37-39 each way (published 48-52); the knee bends 30 at most (its target 55 is not reached
#   in the time); the body floats with ~19% above water, head up ~10 degrees.
# Tried and dropped: bent-elbow pulls with the forearm up (hand near the surface) swam
# backwards or at 0.2-0.5 m/s in this drag law (the hand left the water); knees bent 35 on both
# beats cost 0.4 m/s.
#
# gain_scale shoulder ~0.31 (docs/swimming.md "Servo speed"): a lower kp lowers the stable PD's
# damping and lets the arm turn faster. Cycle 1.12 s: ~54 strokes/min (elite 200 m about 50-55).
# Breathing: backstroke_every_2nd.
ball_joints: [shoulder]
orientation: supine
cycle_duration_s: 1.121
alternate: true
breathing: backstroke_every_2nd
gain_scale: {shoulder: 0.314}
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
  # (0, 0.36, 0.93)), the little finger leading (pronation -50): reaching for the entry; the
  # body rolled to this side (left up)
  - phase: recovery
    share: 0.0704
    body_roll: 26.7
    targets: {l_shoulder_flexion: 180, l_shoulder_abduction: 21.1,
              l_shoulder_rotation: -25.8, l_elbow_flexion: 10.5,
              l_wrist_pronation: -49.7, waist_rotation: 17.9}
  # recovery, the last moment in the air: the arm turns toward the catch's pose (its targets from
  # here on) before the hand is in
  - phase: recovery
    share: 0.0236
    body_roll: -18.8
    targets: {l_shoulder_flexion: 163.9, l_shoulder_abduction: 14.9,
              l_shoulder_rotation: -34.1, l_elbow_flexion: 43.8,
              l_wrist_pronation: -62.2, waist_rotation: 40}
  # entry: the hand goes in just outside the shoulder and sinks: the first downsweep to the
  # catch; the upper arm still overhead (0.27, 0.26, 0.93), the elbow bending (44) with humeral
  # rotation -34 so that the forearm points down and out (-0.38, 0.56, 0.73); the trunk rolls
  # toward this arm (waist rotation 40, body_roll -19)
  - phase: entry
    share: 0.2
    body_roll: -18.8
    targets: {l_shoulder_flexion: 163.9, l_shoulder_abduction: 14.9,
              l_shoulder_rotation: -34.1, l_elbow_flexion: 43.8,
              l_wrist_pronation: -62.2, waist_rotation: 40}
  # catch: the same targets held, the hand at its deepest reach ahead of the shoulder
  - phase: catch
    share: 0.0607
    body_roll: -18.8
    targets: {l_shoulder_flexion: 163.9, l_shoulder_abduction: 14.9,
              l_shoulder_rotation: -34.1, l_elbow_flexion: 43.8,
              l_wrist_pronation: -62.2, waist_rotation: 40}
  # pull (upsweep and the sweep back): the upper arm out to the side and down (-0.41, 0.82,
  # -0.40), the elbow bent 64 with the forearm down and back (-0.75, -0.16, -0.64): the hand
  # sweeps back past the shoulder, palm toward the feet
  - phase: pull
    share: 0.0919
    body_roll: -3.4
    targets: {l_shoulder_flexion: 134.4, l_shoulder_abduction: 125.2,
              l_shoulder_rotation: -85.4, l_elbow_flexion: 64,
              l_wrist_pronation: 55, waist_rotation: 11.5}
  # push (second downsweep): the arm straightening (elbow 1) back and down past the hip
  # (-0.58, 0.18, -0.80); the body rolls the other way (body_roll +53) as the other arm catches
  - phase: push
    share: 0.372
    body_roll: 53.4
    targets: {l_shoulder_flexion: -36, l_shoulder_abduction: 10.2,
              l_shoulder_rotation: 69.9, l_elbow_flexion: 1.2,
              l_wrist_pronation: -49, waist_rotation: -31}
  # push, its end: the arm at the thigh, rising toward the surface (the exit's targets: upper
  # arm (0.35, -0.32, -0.88), in over the thigh); labelled push until the hand leaves the water
  - phase: push
    share: 0.1
    body_roll: -28.1
    targets: {l_shoulder_flexion: 22, l_shoulder_abduction: -18.8,
              l_shoulder_rotation: 38.7, l_elbow_flexion: 0.6,
              l_wrist_pronation: -53, waist_rotation: 0.3}
  # exit (release): the hand comes out of the water at the thigh, thumb first
  - phase: exit
    share: 0.0201
    body_roll: -28.1
    targets: {l_shoulder_flexion: 22, l_shoulder_abduction: -18.8,
              l_shoulder_rotation: 38.7, l_elbow_flexion: 0.6,
              l_wrist_pronation: -53, waist_rotation: 0.3}
  # exit, continued: the straight arm starts up out of the water (the recovery's targets from here)
  - phase: exit
    share: 0.0307
    body_roll: -25.2
    targets: {l_shoulder_flexion: 72, l_shoulder_abduction: 23.4,
              l_shoulder_rotation: 31.7, l_elbow_flexion: 1,
              l_wrist_pronation: -4, waist_rotation: 36.3}
  # recovery: the straight arm swings up over the shoulder toward the sky (0.87, 0.40, -0.28)
  - phase: recovery
    share: 0.0306
    body_roll: -25.2
    targets: {l_shoulder_flexion: 72, l_shoulder_abduction: 23.4,
              l_shoulder_rotation: 31.7, l_elbow_flexion: 1,
              l_wrist_pronation: -4, waist_rotation: 36.3}
legs:
  per_cycle: 3
  key_poses:
    # downbeat: the hip extends (-19, the leg sinks) with the knee bending (target 55, reached
    # about 30), the foot pointed
    - phase: downbeat
      share: 0.4617
      targets: {l_hip_flexion: -18.8, l_knee_flexion: 55.4, l_ankle_plantarflexion: 67}
    # upbeat: the hip flexes (16) and the knee straightens: the leg kicks up toward the surface;
    # three of each leg per arm cycle, the legs in opposition (legs: per_cycle 3)
    - phase: upbeat
      share: 0.5383
      targets: {l_hip_flexion: 16.1, l_knee_flexion: 1.3, l_ankle_plantarflexion: 67}
