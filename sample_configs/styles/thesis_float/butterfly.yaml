# Kept from before the human float (issue 11): posed and tuned at the thesis' lungs (610/710 kg/m^3,
# the whole body floating 15-20% above water), which this file asks for itself. The shipped
# sample_configs/styles/butterfly.yaml is tuned at the human float; this one reproduces earlier runs.
lungs_preset: thesis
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
# to the swimmer's left, z to the back, i.e. up), from the model's forward kinematics.
# Tuned (CMA-ES over angles, shares, legs, cycle and shoulder gain, from a hand-posed start; score
# = speed with penalties from app/analysis/kinematics.py) on 15 m swims, checked on 25 m (surface
# drag, v = 8, 610/710 kg/m^3 torso): 1.63 m/s, reached, elbow at the deepest hands 117 deg (111-121),
# 2 kicks every cycle, toe range 0.46 m, entry and exit labels within 6% and 4% of the hands.
# What it does not do yet: the knee only moves 24-37 deg (published about 70 at its greatest):
# the kick is driven from the hips (the flat-plate law makes knee bend cost calf drag); the second
# downbeat starts as the arms recover, later than Maglischo's downbeat during the push; the body
# still floats with ~20% above water.
#
# Cycle ~1.0 s: 60 strokes/min (elite 50-60). gain_scale shoulder 0.35: a lower kp lowers the
# stable PD's damping (kp dt), so the arm turns faster (docs/swimming.md "Servo speed").
# Breathing: a breath every stroke (Table 4.1 pattern).
# posed for the ball-joint shoulder (sim/ball.py): this style's body has one whatever
# swimmer.yaml says (the hinge chain's Euler paths swim these key-poses differently)
ball_joints: [shoulder]
orientation: prone
cycle_duration_s: 1.0073
alternate: false
breathing: butterfly_every_stroke
gain_scale: {shoulder: 0.347}
# The comparison's phases (app/analysis, docs/analysis.md): each starts at a kinematic event of
# the arms; the four arm phases of Chollet et al. (2006) butterfly coordination.
analysis_phases:
  - {name: entry, starts: entry}
  - {name: pull, starts: sweep_start}
  - {name: push, starts: under_shoulder}
  - {name: recovery, starts: exit}
key_poses:
  # entry: arms forward, hands just outside the shoulders (upper arm (0.98, 0.21, 0)), elbows
  # straight; trunk slightly flexed as the chest presses down
  - phase: entry
    share: 0.0605
    targets: {shoulder_flexion: 0, shoulder_abduction: 168, shoulder_rotation: 0, elbow_flexion: 0, waist_flexion: 12}
  # catch (outsweep and catch): upper arm still forward and level (0.95, 0.33, 0), elbow bent 88
  # with humeral internal rotation 32 so the forearm points down and out (-0.15, 0.51, -0.84): the
  # high-elbow catch
  - phase: catch
    share: 0.168
    targets: {shoulder_flexion: -1, shoulder_abduction: 161, shoulder_rotation: 32, elbow_flexion: 88, waist_flexion: 1}
  # pull (insweep): upper arm out to the side and back (-0.45, 0.83, -0.34), forearm down and in
  # (0.21, -0.25, -0.95): the hands sweep in under the chest, elbow about 90; the deepest hands
  - phase: pull
    share: 0.0635
    targets: {shoulder_flexion: 37, shoulder_abduction: 56, shoulder_rotation: 28, elbow_flexion: 89, waist_flexion: -4}
  # push (upsweep): arms back along the body, the elbow extending (26): the hands push back past
  # the hips
  - phase: push
    share: 0.1307
    targets: {shoulder_flexion: 2, shoulder_abduction: 1, shoulder_rotation: 0, elbow_flexion: 26, waist_flexion: 6}
  # exit (release): arms up and back out of the water, out to the side (-0.49, 0.63, 0.60); the
  # back arches (waist extension 26) and lifts the shoulders for the recovery and the breath
  - phase: exit
    share: 0.1339
    targets: {shoulder_flexion: -51, shoulder_abduction: 39, shoulder_rotation: 0, elbow_flexion: 10, waist_flexion: -26}
  # recovery: arms swing forward low and straight over the water, out to the side
  # (0.46, 0.87, 0.17)
  - phase: recovery
    share: 0.1132
    targets: {shoulder_flexion: 20, shoulder_abduction: 119, shoulder_rotation: 0, elbow_flexion: 2, waist_flexion: -29}
  # recovery: arms forward and wide above the water (0.81, 0.42, 0.40), straight, toward the
  # entry; held longest (a third of the cycle) while the body glides
  - phase: recovery
    share: 0.3302
    targets: {shoulder_flexion: 26, shoulder_abduction: 155, shoulder_rotation: 0, elbow_flexion: 3, waist_flexion: -20}
legs:
  per_cycle: 2
  key_poses:
    # upbeat: hips extend a little (-4), knees bend (36), feet pointed
    - phase: upbeat
      share: 0.2914
      targets: {hip_flexion: -4, knee_flexion: 36, ankle_plantarflexion: 70}
    # kick (downbeat): hips flex (18) and the knees straighten partly (26): the legs beat down
    # together, twice a cycle (per_cycle 2), the first during the catch
    - phase: kick
      share: 0.7086
      targets: {hip_flexion: 18, knee_flexion: 26, ankle_plantarflexion: 70}
