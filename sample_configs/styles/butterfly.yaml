# Butterfly: both arms together (alternate: false, unsided joint names), two dolphin kicks per
# arm cycle, the trunk (waist_flexion) and hips (hip_flexion) undulating.
#
# Sources for the poses and their timing:
# - Maglischo, E. W. (2003), Swimming Fastest, ch. "Butterfly": the arm stroke as entry,
#   outsweep (catch), insweep/pull, upsweep (push), release and a low, lateral recovery over the
#   water; two kicks per cycle, the first downbeat at entry/outsweep, the second during the
#   upsweep (push) so that it balances the lift of the chest.
# - Chollet, D., Seifert, L., Boulesteix, L., Carter, M. (2006), Arm to leg coordination in elite
#   butterfly swimmers, Int J Sports Med 27:322-329: the timing of the two downbeats against the
#   hands' entry/catch and push/exit.
# - Sanders, R. H., Cappaert, J. M., Devlin, R. K. (1995), Wave characteristics of butterfly
#   swimming, J Biomech 28:9-16: the body wave runs from the chest through the hips to the feet;
#   hips rise while the chest presses (waist extension), the hips flex at the downbeats.
# - Barbosa, T. M. et al. (2005), Energy cost and intracyclic variation of the velocity of the
#   centre of mass in butterfly stroke, Eur J Appl Physiol 93:519-523: the large within-cycle
#   speed variation of butterfly (fast push, slow recovery/entry).
#
# How the arm loop is done with the model's shoulder hinges (flexion phi, then abduction theta):
# the pull is a flexion sweep 180 -> ~0 (forward -> down -> back toward the feet) made wide
# (abduction 50) so the hand path is shallower (less head-up pitching torque from a deep hand)
# and starts with an outsweep at the surface (abduction opening at flexion ~170). The recovery
# leaves the water up and back (flexion -60 with abduction rising to 90), unwinds at the gimbal
# pole (abduction 90: arm straight out sideways, flexion -60 -> 180 only twists the arm) and
# sweeps forward at shoulder height (abduction 90 -> 0 at flexion 180) with the elbow bent so that
# the forearm and hand ride above the water (at flexion 180 elbow flexion lifts the forearm up).
#
# gain_scale shoulder 0.5: the servo's damping bounds the shoulder to ~7 rad/s at scale 1, and the
# gimbal unwind adds ~240 deg of joint travel per cycle that a real shoulder does not have. At
# scale 1 the recovery cannot finish inside a human cycle and drags through the water (25 m at
# 0.38 m/s); 0.5 allows ~14 rad/s peak at the same 150 N m torque cap.
#
# Breathing: a breath every stroke (Table 4.1 pattern), the inhale in the recovery (exit state 4).
orientation: prone
cycle_duration_s: 1.25          # 48 strokes/min; elite 50-60, human range 1.2-1.6 s
alternate: false
breathing: butterfly_every_stroke
gain_scale: {shoulder: 0.5}
# The comparison's phases (app/analysis, docs/analysis.md): each starts at a kinematic event of
# the arms; the four arm phases of Chollet et al. (2006) butterfly coordination: entry and catch,
# pull, push, recovery.
analysis_phases:
  - {name: entry, starts: entry}
  - {name: pull, starts: sweep_start}
  - {name: push, starts: under_shoulder}
  - {name: recovery, starts: exit}
key_poses:
  # arms streamlined forward after the entry; legs at the top of the upbeat
  - phase: entry
    targets: {shoulder_flexion: 180, shoulder_abduction: 0,
              hip_flexion: -10, knee_flexion: 15, ankle_plantarflexion: 70}
  # outsweep/catch: hands open wide just under the surface; first downbeat, chest pressed
  # (waist extended) while the hips flex
  - phase: catch
    targets: {shoulder_flexion: 170, shoulder_abduction: 95,
              waist_flexion: -20, hip_flexion: 30, knee_flexion: 20, ankle_plantarflexion: 70}
  # pull: wide flexion sweep under the shoulders; hips rise (waist flexes), legs up
  - phase: pull
    targets: {shoulder_flexion: 90, shoulder_abduction: 50,
              waist_flexion: 30, hip_flexion: -10, knee_flexion: 15, ankle_plantarflexion: 70}
  # push (upsweep) toward the thighs
  - phase: push
    targets: {shoulder_flexion: -10, shoulder_abduction: 50,
              waist_flexion: 30, hip_flexion: -10, knee_flexion: 15, ankle_plantarflexion: 70}
  # exit/release: arms up and back out of the water, out to the side; second downbeat; back
  # arched to lift the shoulders for the recovery (and the breath)
  - phase: exit
    targets: {shoulder_flexion: -60, shoulder_abduction: 90,
              waist_flexion: -30, hip_flexion: 30, knee_flexion: 20, ankle_plantarflexion: 70}
  # recovery: arms sideways, unwinding at the pole (flexion -60 -> 180 only twists the arm);
  # held for two key-poses so the twist ends before the forward sweep starts
  - phase: recovery
    targets: {shoulder_flexion: 180, shoulder_abduction: 90,
              waist_flexion: -30, hip_flexion: -10, knee_flexion: 15, ankle_plantarflexion: 70}
  - phase: recovery
    targets: {shoulder_flexion: 180, shoulder_abduction: 90,
              waist_flexion: -30, hip_flexion: -10, knee_flexion: 15, ankle_plantarflexion: 70}
  # forward swing to the entry at shoulder height, elbows bent so forearm and hand clear the water
  - phase: entry
    targets: {shoulder_flexion: 180, shoulder_abduction: 45, elbow_flexion: 30,
              hip_flexion: -10, knee_flexion: 15, ankle_plantarflexion: 70}
