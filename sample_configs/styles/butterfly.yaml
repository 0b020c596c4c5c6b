lungs_preset: human  # tuned at the human float (swimmer.yaml lungs.presets; --lungs overrides)
#
# Butterfly (issue 11): both arms together (alternate: false, unsided joint names), posed for the
# ball-joint shoulder (ball_joints below, whatever swimmer.yaml says): each key-pose's shoulder_flexion /
# _abduction / _rotation are the Euler angles of the upper arm's orientation (sim/ball.py) and the
# PD turns the arm the short way between them, so the recovery no longer unwinds at the gimbal pole.
# Two dolphin kicks per arm cycle on the legs' own clock (legs: per_cycle 2).
#
# Sources for the poses and their timing:
# - Maglischo, E. W. (2003), Swimming Fastest, ch. 9 "Butterfly": entry just outside shoulder
#   width, outsweep to a catch with the elbows high, insweep under the chest with the elbow bent
#   about 90 degrees, upsweep (push) past the hips, release and a low, lateral recovery over the
#   water with the arms nearly straight; two kicks per cycle.
# - Chollet, D., Seifert, L., Boulesteix, L., Carter, M. (2006), Arm to leg coordination in elite
#   butterfly swimmers, Int J Sports Med 27:322-329: the four arm phases (entry and catch, pull,
#   push, recovery) used by the comparison, and two leg undulations per arm cycle.
# - Sanders, R. H., Cappaert, J. M., Devlin, R. K. (1995), Wave characteristics of butterfly
#   swimming, J Biomech 28:9-16: the body wave from the chest through the hips; the back arches
#   (waist extension) as the arms leave the water.
# - Barbosa, T. M. et al. (2005), Eur J Appl Physiol 93:519-523: the large within-cycle speed
#   variation of butterfly.
# - Wadrzyk, L. et al. (2017), Human Movement 18(4):27; von Loebbecke et al. (2009), Hum Mov Sci
#   28:99: toe amplitude of the dolphin kick about 0.46 m (target 0.35-0.6).
#
# Directions below are of the upper arm and forearm in the prone trunk frame (x to the head, y out
# to the swimmer's left, z to the back, i.e. up), from the model's forward kinematics of the
# targets as first tuned (the retuning at the human float below moved each target 15 deg at most,
# so they are approximate now; the angles quoted are the current targets).
# Labels: the key-pose names are where the state machine says an event happens; the entry and exit
# labels are placed where the hands go in and come out (a target held over two key-poses with
# different names: the entry's targets are labelled recovery until the hands are in and the first
# part of the move to the catch is labelled entry; the exit's targets are labelled push until the
# hands leave the water), as in backstroke.yaml.
# Tuned (CMA-ES over angles, shares, legs, cycle and shoulder gain, from a hand-posed start; score
# = speed with penalties from app/analysis/kinematics.py) on 15 m swims at the thesis' float (610/710
# kg/m^3 torso): 1.63 m/s. Retuned for the human float (810/885 kg/m^3 torso, whole body 955/990),
# where that stroke swam 1.52 m/s, its exit label 8% (largest 10%) of a cycle ahead of the hands,
# and the knee +40 edit of tests/sim/test_steering.py somersaulted: the labels re-placed as above,
# then CMA-ES (popsize 10, sigma 0.15 then 0.12, about 220 evaluations in two runs, each target
# within 15 deg of the run's start and the joint range) on 25 m swims, score = speed with penalties
# for the labels (more than 6% of a cycle off), kicks other than 2, elbow at the deepest hands
# outside 95-135, toe range outside 0.38-0.57 m, speed cv under 0.21, stroke rate over 62/min,
# trunk incline over 5 deg, and the knee +40 edit not reaching.
# Measured at 25 m (surface drag, v = 8, human float): 1.84 m/s, reached; elbow at the deepest
# hands 112 deg; 2 kicks every cycle, toe range 0.45 m; knee 14-31 deg; entry and exit labels
# within 1% and 1% of a cycle of the hands; trunk incline 2 deg head up (17
# before the retuning); 13% of the body above water (time mean); speed cv 0.16; the five
# edited styles of test_steering.py all reach.
# What it does not do yet: the knee only moves 14-31 deg (published about 70 at its greatest):
# the kick is driven from the hips (the flat-plate law makes knee bend cost calf drag); the second
# downbeat starts as the arms recover, later than Maglischo's downbeat during the push; the stroke
# rate (67/min) is above the elite 50-60; the speed varies less within the cycle (cv 0.16)
# than published for butterfly (45-50%).
#
# Cycle 0.8909 s: 67 strokes/min. gain_scale shoulder 0.232: a lower kp lowers the
# stable PD's damping (kp dt), so the arm turns faster (docs/swimming.md "Servo speed").
# Breathing: a breath every stroke (Table 4.1 pattern).
# posed for the ball-joint shoulder (sim/ball.py): this style's body has one whatever
# swimmer.yaml says (the hinge chain's Euler paths swim these key-poses differently)
ball_joints: [shoulder]
orientation: prone
cycle_duration_s: 0.8909
alternate: false
breathing: butterfly_every_stroke
gain_scale: {shoulder: 0.232}
# The comparison's phases (app/analysis, docs/analysis.md): each starts at a kinematic event of
# the arms; the four arm phases of Chollet et al. (2006) butterfly coordination.
analysis_phases:
  - {name: entry, starts: entry}
  - {name: pull, starts: sweep_start}
  - {name: push, starts: under_shoulder}
  - {name: recovery, starts: exit}
key_poses:
  # entry's targets, labelled recovery until the hands go in: arms forward, hands just outside
  # the shoulders (upper arm (0.98, 0.21, 0)), elbows straight; trunk flexed (20.7) as the chest
  # presses down
  - phase: recovery
    share: 0.0289
    targets: {shoulder_flexion: -3, shoulder_abduction: 169.7, shoulder_rotation: -12.3, elbow_flexion: 0, waist_flexion: 20.7}
  # catch (outsweep and catch): upper arm still forward and level (0.95, 0.33, 0), elbow bent 88.8
  # with humeral internal rotation 33.6 so the forearm points down and out (-0.15, 0.51, -0.84): the
  # high-elbow catch; its first moments labelled entry (the hands go in)
  - phase: entry
    share: 0.0207
    targets: {shoulder_flexion: -13.4, shoulder_abduction: 162.2, shoulder_rotation: 33.6, elbow_flexion: 88.8, waist_flexion: -2.9}
  - phase: catch
    share: 0.1579
    targets: {shoulder_flexion: -13.4, shoulder_abduction: 162.2, shoulder_rotation: 33.6, elbow_flexion: 88.8, waist_flexion: -2.9}
  # pull (insweep): upper arm out to the side and back (-0.45, 0.83, -0.34), forearm down and in
  # (0.21, -0.25, -0.95): the hands sweep in under the chest, elbow 84.7; the deepest hands
  - phase: pull
    share: 0.0827
    targets: {shoulder_flexion: 37, shoulder_abduction: 49.6, shoulder_rotation: 33.3, elbow_flexion: 84.7, waist_flexion: 3.6}
  # push (upsweep): arms back along the body, the elbow extending (25.5): the hands push back past
  # the hips
  - phase: push
    share: 0.1638
    targets: {shoulder_flexion: -9.1, shoulder_abduction: 2.5, shoulder_rotation: 2, elbow_flexion: 25.5, waist_flexion: 9.1}
  # exit (release): arms up and back out of the water, out to the side (-0.49, 0.63, 0.60); the
  # back arches (waist extension 30) and lifts the shoulders for the recovery and the breath;
  # labelled push until the hands leave the water
  - phase: push
    share: 0.0516
    targets: {shoulder_flexion: -54.7, shoulder_abduction: 30.3, shoulder_rotation: -2.6, elbow_flexion: 0.4, waist_flexion: -30}
  - phase: exit
    share: 0.0343
    targets: {shoulder_flexion: -54.7, shoulder_abduction: 30.3, shoulder_rotation: -2.6, elbow_flexion: 0.4, waist_flexion: -30}
  # recovery: arms swing forward low and straight over the water, out to the side
  # (0.46, 0.87, 0.17)
  - phase: recovery
    share: 0.1882
    targets: {shoulder_flexion: 35.2, shoulder_abduction: 129.9, shoulder_rotation: -1, elbow_flexion: 5, waist_flexion: -25.8}
  # recovery: arms forward and wide above the water (0.81, 0.42, 0.40), straight, toward the
  # entry; held longest (27% of the cycle) while the body glides
  - phase: recovery
    share: 0.2719
    targets: {shoulder_flexion: 26.3, shoulder_abduction: 156.5, shoulder_rotation: -21.8, elbow_flexion: 5.2, waist_flexion: -18.6}
legs:
  per_cycle: 2
  key_poses:
    # upbeat: hips extend a little (-1.9), knees bend (30.2), feet pointed
    - phase: upbeat
      share: 0.2855
      targets: {hip_flexion: -1.9, knee_flexion: 30.2, ankle_plantarflexion: 61.8}
    # kick (downbeat): hips flex (25.7) and the knees straighten partly (15): the legs beat down
    # together, twice a cycle (per_cycle 2), the first during the catch
    - phase: kick
      share: 0.7145
      targets: {hip_flexion: 25.7, knee_flexion: 15, ankle_plantarflexion: 61}
