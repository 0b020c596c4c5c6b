# NOT the shipped reference (issue 11): the front crawl re-posed on the ball shoulder, kept here
# until the comparison copes with it. It meets every crawl target of tests/sim/test_kinematics.py
# but the trunk incline, and swims 1.14 m/s at 25 m; from the deck camera its rolled stroke breaks
# the analysis (classed as butterfly or breaststroke, the far arm hidden, no faults found) and the
# placement fits (docs/swimming.md, "Against published kinematics"). Try it with
#   strokelab simulate --style sample_configs/styles/candidates/front_crawl.yaml
#   strokelab kinematics --style sample_configs/styles/candidates/front_crawl.yaml
#
# Front crawl (issue 11): seven key-poses per arm cycle, the left arm given, the right arm half
# a cycle behind on its own clock; posed for the ball-joint shoulder (ball_joints below, whatever
# swimmer.yaml says): each key-pose's l_shoulder_flexion / _abduction / _rotation are the Euler
# angles of the upper arm's orientation (sim/ball.py) and the PD turns the arm the short way
# between them, so the recovery no longer swings the straight arm out through the gimbal pole.
# A six-beat kick on the legs' own clock (legs: per_cycle 3, the right leg half a leg cycle
# behind: three downbeats of each leg per arm cycle, the legs in opposition).
#
# Sources for the poses and their timing:
# - Maglischo, E. W. (2003), Swimming Fastest, ch. 7 "Front crawl": entry in front of the
#   shoulder, the arm extending forward, downsweep to the catch, insweep under the chest with the
#   elbow bent (the high-elbow pull), upsweep (push) back past the thigh, release with the elbow
#   first, a recovery with the elbow high and the hand below it and close to the body; the
#   six-beat kick.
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
# the forward kinematics), then CMA-ES (the cma package; sigma 0.2, 0.15, then 0.12 in a space
# normalised per parameter, popsize 12, about 1040 evaluations in all) over every key-pose's
# shoulder, elbow, waist rotation and body_roll targets, the shares, the legs' clock, the waist
# flexion, the cycle and the shoulder and elbow gains; score = speed minus penalties for each
# issue 11 target missed (app/analysis/kinematics.py) and for weak steering (the identified turn
# rates, and a swim to (10, 10) m that must reach it), an unreached or missed swim scoring
# worst; on 25 m swims. The elbow target in pull and push is kept at most 108
# (tests/app/test_analyze.py bends it 40 more).
# Measured at 25 m (surface drag, v = 8, 610/710 kg/m^3 torso; strokelab kinematics): 1.14 m/s,
# reached; elbow at the deepest hand 120.6 deg (target 90-130); recovery with the elbow above
# the hand 94.4% of it (target >= 70), the hand at most 0.41 m from the midline (<= 0.6);
# shoulder roll +41.5 / -44.3 deg, hips +25.9 / -25.5; 6 kicks every cycle; arm phases
# entry+catch / pull / push / recovery 31.1 / 25.8 / 17.2 / 25.9 % (published 35/22/14/28);
# index of coordination -6.9% (target -20 to 0); key-pose labels against the hand: entry -2.3
# (4.0), exit +3.7 (5.7) (% of a cycle, median (largest); target within 8); trunk incline 10.1
# deg head up (target within 8: missed); 16.1% of the body above water.
# What a coach will still see that is not right:
# - the body floats high (about 16% above water, the 610/710 kg/m^3 torso) and the trunk is
#   inclined about 10 degrees head up (target within 8: missed);
# - the elbow bends in the insweep, not at the catch: the catch pose is straight-armed (elbow
#   target 1; the optimiser found the straight downsweep faster), so the forearm is not yet
#   vertical early in the pull as in an elite high-elbow catch;
# - the shoulder roll is at the low end of the published range (about 42 and 44), the hips
#   roll about 26 each way, a little more than the 18-25 published;
# - the push (17% of the cycle) is a little longer than Chollet's 14%, the entry and catch a
#   little shorter (31 against 35);
# - the kick is small (knee 8-33 deg) and is net drag in this fluid model.
# - the cycle is 1.40 s (about 43 cycles/min), slower than the elite 45-55 (Craig & Pendergast
#   1979); the kick-to-arm timing was left to the optimiser, not set to Maglischo's.
#
# Gains: the shoulder's servo at 0.341 of its default, which lowers its damping (kp dt
# of the stable PD, docs/swimming.md "Servo speed") so that the arm can recover fast enough.
# Breathing: every second stroke (Table 4.1 pattern).
ball_joints: [shoulder]
orientation: prone
cycle_duration_s: 1.3996
alternate: true
breathing: crawl_every_2nd
gain_scale: {shoulder: 0.341, elbow: 0.37, waist: 1.0}
# The comparison's phases (app/analysis, docs/analysis.md): each starts at a kinematic event of
# the arm, found on the observed and the reference keypoints alike; Chollet et al. (2000).
analysis_phases:
- {name: entry, starts: entry}
- {name: pull, starts: sweep_start}
- {name: push, starts: under_shoulder}
- {name: recovery, starts: exit}
key_poses:
  # entry: the hand goes in ahead of the shoulder and the arm extends forward (upper arm (0.97,
  # 0.23, 0.09), forearm (0.95, -0.16, -0.25)); the shoulders roll toward this arm; pelvis roll
  # -14, waist rotation -39
  - phase: entry
    share: 0.1715
    body_roll: -13.6
    targets: {l_shoulder_flexion: 5.3, l_shoulder_abduction: 166.8, l_shoulder_rotation: -47.2, l_elbow_flexion: 30.0, waist_rotation: -38.8, waist_flexion: 4.6}
  # catch (downsweep): the straight arm presses down and forward (upper arm (0.88, 0.07, -0.48),
  # forearm (0.87, 0.07, -0.49)); pelvis roll -19, waist rotation -23
  - phase: catch
    share: 0.1576
    body_roll: -18.6
    targets: {l_shoulder_flexion: -28.6, l_shoulder_abduction: 175.9, l_shoulder_rotation: 5.2, l_elbow_flexion: 0.8, waist_rotation: -23.2, waist_flexion: 4.6}
  # pull (insweep): upper arm down and back (-0.40, 0.31, -0.86), forearm in under the chest
  # (0.60, -0.78, -0.20), humeral internal rotation at its limit (70) and the elbow bent (flexion
  # target 108): the elbow bends to its included angle at the deepest hand here; pelvis roll -18,
  # waist rotation -3
  - phase: pull
    share: 0.1539
    body_roll: -18.0
    targets: {l_shoulder_flexion: 65.1, l_shoulder_abduction: 17.8, l_shoulder_rotation: 48.9, l_elbow_flexion: 108.0, waist_rotation: -2.6, waist_flexion: 4.6}
  # push (upsweep): the arm straightens back along the body (-0.96, -0.17, -0.20) and the hand
  # pushes back past the thigh; pelvis roll -21, waist rotation +10
  - phase: push
    share: 0.1429
    body_roll: -21.1
    targets: {l_shoulder_flexion: 12.0, l_shoulder_abduction: -9.7, l_shoulder_rotation: 70.0, l_elbow_flexion: 0.0, waist_rotation: 10.4, waist_flexion: 4.6}
  # exit (release): the elbow leads up and back (upper arm (-0.45, 0.44, 0.78)), the forearm still
  # back (-0.91, -0.28, -0.32), elbow bent; the body rolls the other way, lifting this shoulder;
  # pelvis roll +14, waist rotation +26
  - phase: exit
    share: 0.1165
    body_roll: 13.9
    targets: {l_shoulder_flexion: -60.0, l_shoulder_abduction: 26.0, l_shoulder_rotation: 19.1, l_elbow_flexion: 87.8, waist_rotation: 26.0, waist_flexion: 4.6}
  # recovery: elbow high, the upper arm pointing up (-0.19, 0.00, 0.98), the forearm folded
  # forward (0.93, -0.06, -0.37) (elbow flexion target 123): the hand carried low and close to the
  # body; pelvis roll +39, waist rotation +23
  - phase: recovery
    share: 0.1309
    body_roll: 39.1
    targets: {l_shoulder_flexion: 100.9, l_shoulder_abduction: 180.0, l_shoulder_rotation: -3.9, l_elbow_flexion: 122.7, waist_rotation: 23.2, waist_flexion: 4.6}
  # recovery: the upper arm swings forward and out (0.85, 0.51, 0.09), the forearm down and in
  # toward the entry (0.42, -0.32, -0.85); pelvis roll +22, waist rotation +2
  - phase: recovery
    share: 0.1267
    body_roll: 22.5
    targets: {l_shoulder_flexion: 6.1, l_shoulder_abduction: 149.1, l_shoulder_rotation: -26.3, l_elbow_flexion: 83.2, waist_rotation: 2.4, waist_flexion: 4.6}
legs:
  per_cycle: 3
  key_poses:
    # upbeat: the hip extends, the knee bends, the foot pointed
    - phase: upbeat
      share: 0.4242
      targets: {l_hip_flexion: -10.8, l_knee_flexion: 33.3, l_ankle_plantarflexion: 61.6}
    # kick (downbeat): the hip flexes and the knee straightens; modest amplitude (kicks are net
    # drag in the flat-plate law)
    - phase: kick
      share: 0.5758
      targets: {l_hip_flexion: 10.6, l_knee_flexion: 10.6, l_ankle_plantarflexion: 69.5}
