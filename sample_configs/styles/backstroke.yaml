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
# kicks, speed cv, line-holding) on 15 and 25 m swims; measured at 25 m (surface drag, v = 8,
# 610/710 kg/m^3 torso): 1.57 m/s (1.33 before), reached;
#   shoulder roll +45 / -47 (hips +36 / -26); labels entry +1% (largest 2%), exit 0% (3%) of a
#   cycle; the four arm phases found every cycle; elbow included angle 135 at the deepest hand
#   (132 at its least under water); 6 kicks a cycle, knee 3 to 30 degrees; speed cv 0.15.
# What a coach will still see: the elbow bends only to about 130-135 degrees
#   included (Maglischo: about 90-100 at mid-pull) and the forearm points down, the hand below
#   the elbow, rather than the hand sweeping up near the surface; the push ends deep under the
#   hips; the recovery is short (about a fifth of the cycle) and the arm leaves the water across
#   the thigh; the knee bends 30 at most; the body floats with ~19% above water, head up ~12 deg.
#
# gain_scale shoulder ~0.3 (docs/swimming.md "Servo speed"): a lower kp lowers the stable PD's
# damping and lets the arm turn faster. Cycle ~1.12 s: ~53 strokes/min (elite 200 m about 50-55).
# Breathing: backstroke_every_2nd.
ball_joints: [shoulder]
orientation: supine
cycle_duration_s: 1.1247
alternate: true
breathing: backstroke_every_2nd
gain_scale: {shoulder: 0.325}
# The comparison's phases (app/analysis, docs/analysis.md): each starts at a kinematic event of
# the arm; the four arm phases of Chollet, Seifert & Carter (2008): entry and catch, pull, push,
# recovery, as in front crawl.
analysis_phases:
  - {name: entry, starts: entry}
  - {name: pull, starts: sweep_start}
  - {name: push, starts: under_shoulder}
  - {name: recovery, starts: exit}
key_poses:
  # recovery: the arm straight, reaching overhead in the air toward the entry
  - phase: recovery
    share: 0.051
    body_roll: 32.9
    targets: {l_shoulder_flexion: 180, l_shoulder_abduction: 23, l_shoulder_rotation: -31.9, l_elbow_flexion: 10.5,
              l_wrist_pronation: -57.1, waist_rotation: 9.4}
  # entry: hand in just outside the shoulder, the arm sinking to the catch (target held
  # into the catch below)
  - phase: entry
    share: 0.08
    body_roll: -8.8
    targets: {l_shoulder_flexion: 161.7, l_shoulder_abduction: 15.3, l_shoulder_rotation: -32.5, l_elbow_flexion: 42.5,
              l_wrist_pronation: -66.6, waist_rotation: 39.8}
  # catch (first downsweep): the arm overhead, elbow bending, forearm down and out: the hand
  # sinks deep; the body rolls toward this arm
  - phase: catch
    share: 0.2019
    body_roll: -8.8
    targets: {l_shoulder_flexion: 161.7, l_shoulder_abduction: 15.3, l_shoulder_rotation: -32.5, l_elbow_flexion: 42.5,
              l_wrist_pronation: -66.6, waist_rotation: 39.8}
  # pull (upsweep): the upper arm out to the side and down, elbow bent, the hand sweeping
  # back toward the feet
  - phase: pull
    share: 0.0879
    body_roll: -12.5
    targets: {l_shoulder_flexion: 133.8, l_shoulder_abduction: 132.1, l_shoulder_rotation: -84, l_elbow_flexion: 66.8,
              l_wrist_pronation: 56.3, waist_rotation: 15.3}
  # push (second downsweep): the arm straightening back and down past the hip
  - phase: push
    share: 0.3613
    body_roll: 54.8
    targets: {l_shoulder_flexion: -39.5, l_shoulder_abduction: 4.8, l_shoulder_rotation: 64.7, l_elbow_flexion: 3.3,
              l_wrist_pronation: -38.5, waist_rotation: -30.9}
  # push, its end: the arm straight at the thigh, the hand rising toward the surface (the exit's
  # targets; labelled push until the hand leaves the water)
  - phase: push
    share: 0.078
    body_roll: -17.7
    targets: {l_shoulder_flexion: 9.3, l_shoulder_abduction: -16.1, l_shoulder_rotation: 41.7, l_elbow_flexion: 0,
              l_wrist_pronation: -36.3, waist_rotation: 6.1}
  # exit (release): the hand rises out of the water at the thigh
  - phase: exit
    share: 0.0291
    body_roll: -17.7
    targets: {l_shoulder_flexion: 9.3, l_shoulder_abduction: -16.1, l_shoulder_rotation: 41.7, l_elbow_flexion: 0,
              l_wrist_pronation: -36.3, waist_rotation: 6.1}
  # recovery: the straight arm swings up over the shoulder toward the sky
  - phase: recovery
    share: 0.1108
    body_roll: -22.3
    targets: {l_shoulder_flexion: 62.3, l_shoulder_abduction: 24.9, l_shoulder_rotation: 19.5, l_elbow_flexion: 2.4,
              l_wrist_pronation: -16.6, waist_rotation: 33.1}
legs:
  per_cycle: 3
  key_poses:
    # downbeat: the hip extends (the leg sinks) with the knee bending, the foot pointed
    - phase: downbeat
      share: 0.4167
      targets: {l_hip_flexion: -20.9, l_knee_flexion: 57.5, l_ankle_plantarflexion: 67.2}
    # upbeat: the hip flexes and the knee straightens: the leg kicks up toward the surface
    - phase: upbeat
      share: 0.5833
      targets: {l_hip_flexion: 17.4, l_knee_flexion: 4.2, l_ankle_plantarflexion: 67.2}
