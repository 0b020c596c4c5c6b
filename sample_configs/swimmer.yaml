# The reference swimmer's body (thesis 3.2): 15 box segments, joints, keypoint sites, PD gains.
#
# Geometry is given in the standing pose: x anterior, y to the swimmer's left, z up, the ground
# at z = 0, arms hanging in the anatomical position (palms forward). Every segment frame is
# parallel to this frame in the standing pose; the MJCF is generated from this file
# (`strokelab model --out swimmer.xml`).
#
# Bilateral entries are written once, for the left side (y > 0). The right side is their mirror
# image in the sagittal plane (y -> -y; joint axes, being axial vectors, map (x, y, z) -> (-x, y, -z)),
# and the names get the prefixes l_ and r_, so `upper_arm` becomes `l_upper_arm` and `r_upper_arm`.
#
# Proportions: an elite swimmer of 1.93 m and 88 kg (M. Phelps, as in the thesis, after McArdle,
# Katch & Katch 2010), arm span 2.03 m (about 10 cm more than the height). Segment lengths follow
# Winter (2009, Biomechanics and Motor Control of Human Movement, table 4.1) scaled to that height,
# with the arms lengthened to the span. Box cross-sections are chosen so that each box holds about
# the volume mass / density of its segment.

# Standing height (head top to soles of the boxes below; checked against the segments) and mass.
height_m: 1.93
mass_kg: 88.0
# Which joint set of `joint_sets` below the model uses: `human` (default) or `thesis` (Table 3.1).
joint_set: human
# Which density of the lungs of `lungs.presets` below the body floats with: `human` (default: the
# whole body 955 kg/m^3 inhaled, 990 exhaled, as a swimmer floats, a few per cent above water) or
# `thesis` (610/710: the whole body 837/900, floating 15-20% above water; the thesis' own setting,
# and the float sample_configs/styles/thesis_float/ and thesis/ are tuned at).
lungs_preset: human

# Mass fractions: Clauser, McConville & Young (1969, AMRL-TR-69-70), percent of body mass:
# head 7.3, trunk 50.7, upper arm 2.6, forearm 1.6, hand 0.7, thigh 10.3, calf 4.3, foot 1.5.
# Clauser's trunk is split into torso (thorax + abdomen) and pelvis in Dempster's ratio
# (thorax + abdomen 0.355 : pelvis 0.142, Winter table 4.1): torso 0.362, pelvis 0.145.
# Densities: Dempster (1955) via Winter table 4.1 (head 1.11, arm 1.07-1.16, leg 1.05-1.10 g/cm^3),
# lowered a little for the lean, trained swimmer where Clauser's cadaver values are higher. The torso
# holds the lungs: its density is the `lungs` preset's (below), between inhaled and exhaled.
# drag_coefficient is the flat-plate C_d of the `surface` drag model for that segment's faces:
# about 1 for limbs and flat hands and feet (Hoerner 1965, plates 1.17, cylinders broadside 1.0-1.2),
# lower for the rounded head and trunk (a sphere or rounded front: 0.3-0.5).
segments:
  pelvis:
    mass_fraction: 0.145
    density_kg_m3: 1040
    size_m: [0.20, 0.34, 0.18]
    center_m: [0.0, 0.0, 1.04]
    drag_coefficient: 0.6
  torso:
    parent: pelvis
    joint: waist
    joint_m: [0.0, 0.0, 1.13]
    mass_fraction: 0.362
    size_m: [0.25, 0.36, 0.52]
    center_m: [0.0, 0.0, 1.39]
    drag_coefficient: 0.4
  head:
    parent: torso
    joint: neck
    joint_m: [0.0, 0.0, 1.65]
    mass_fraction: 0.073
    density_kg_m3: 1070
    size_m: [0.15, 0.15, 0.28]
    center_m: [0.0, 0.0, 1.79]
    drag_coefficient: 0.4
  upper_arm:
    bilateral: true
    parent: torso
    joint: shoulder
    joint_m: [0.0, 0.225, 1.60]
    mass_fraction: 0.026
    density_kg_m3: 1070
    size_m: [0.085, 0.08, 0.32]
    center_m: [0.0, 0.225, 1.44]
    drag_coefficient: 1.0
  forearm:
    bilateral: true
    parent: upper_arm
    joint: elbow
    joint_m: [0.0, 0.225, 1.28]
    mass_fraction: 0.016
    density_kg_m3: 1110
    size_m: [0.06, 0.075, 0.27]
    center_m: [0.0, 0.225, 1.145]
    drag_coefficient: 1.0
  hand:
    bilateral: true
    parent: forearm
    joint: wrist
    joint_m: [0.0, 0.225, 1.01]
    mass_fraction: 0.007
    density_kg_m3: 1120
    size_m: [0.03, 0.09, 0.20]
    center_m: [0.0, 0.225, 0.91]
    drag_coefficient: 1.1
  thigh:
    bilateral: true
    parent: pelvis
    joint: hip
    joint_m: [0.0, 0.09, 0.95]
    mass_fraction: 0.103
    density_kg_m3: 1050
    size_m: [0.14, 0.14, 0.43]
    center_m: [0.0, 0.09, 0.735]
    drag_coefficient: 1.0
  calf:
    bilateral: true
    parent: thigh
    joint: knee
    joint_m: [0.0, 0.09, 0.52]
    mass_fraction: 0.043
    density_kg_m3: 1080
    size_m: [0.095, 0.085, 0.47]
    center_m: [0.0, 0.09, 0.285]
    drag_coefficient: 1.0
  foot:
    bilateral: true
    parent: calf
    joint: ankle
    joint_m: [0.0, 0.09, 0.05]
    mass_fraction: 0.015
    density_kg_m3: 1100
    size_m: [0.26, 0.09, 0.05]
    center_m: [0.08, 0.09, 0.025]
    drag_coefficient: 1.0

# The lungs (thesis 3.5): the torso's density between a full breath in and a normal breath out,
# for the breathing model; `lungs_preset` above picks one.
# human: the whole body about 950-1000 kg/m^3 as a swimmer floats, a few per cent above the water
#   at a full breath and just afloat breathed out (McArdle, Katch & Katch 2010, body composition: density
#   with air in the lungs; a lean man is ~1070 kg/m^3 at residual lung volume, Siri 1961 fat-free
#   1100 / fat 900 kg/m^3, and floats only with air in his lungs). Torso 810 and 885 kg/m^3 give
#   the whole body 955 and 990 kg/m^3 (tests/sim/test_kinematics.py), a breath of
#   31.9 kg x (1/810 - 1/885) m^3/kg = 3.3 L between them, the size of a tidal breath in hard
#   swimming (2-3.5 L; e.g. Holmer 1974, Acta Physiol Scand Suppl 407).
# thesis: the thesis' own values (2.2.1, from Bostanci et al. 2013 lung volumes and Clauser's torso
#   volume), 610 full and 710 exhaled: the whole body 837/900 kg/m^3, floating 10-16% above water.
lungs:
  segment: torso
  presets:
    human: {inhaled_density_kg_m3: 810, exhaled_density_kg_m3: 885}
    thesis: {inhaled_density_kg_m3: 610, exhaled_density_kg_m3: 710}

# The 18 skeleton keypoints (DESIGN.md) as MJCF sites: the segment that carries each, and its
# position in the standing pose. Bilateral keypoints get l_/r_ like the segments.
keypoints:
  head: {segment: head, pos_m: [0.0, 0.0, 1.79]}
  neck: {segment: torso, pos_m: [0.0, 0.0, 1.65]}
  shoulder: {segment: upper_arm, bilateral: true, pos_m: [0.0, 0.225, 1.60]}
  elbow: {segment: forearm, bilateral: true, pos_m: [0.0, 0.225, 1.28]}
  wrist: {segment: hand, bilateral: true, pos_m: [0.0, 0.225, 1.01]}
  hand: {segment: hand, bilateral: true, pos_m: [0.0, 0.225, 0.81]}
  hip: {segment: thigh, bilateral: true, pos_m: [0.0, 0.09, 0.95]}
  knee: {segment: calf, bilateral: true, pos_m: [0.0, 0.09, 0.52]}
  ankle: {segment: foot, bilateral: true, pos_m: [0.0, 0.09, 0.05]}
  toe: {segment: foot, bilateral: true, pos_m: [0.21, 0.09, 0.02]}

# Joints: for each, its degrees of freedom in the order MuJoCo composes them, each a rotation axis
# in the standing frame (left side; right side mirrored), with the sign convention that a positive
# angle is the anatomical motion named: flexion, abduction, internal rotation, pronation,
# plantarflexion; for the trunk and neck lateral = bending to the left, rotation = turning left.
# MJCF joint names are <joint>_<dof>, with l_/r_ for bilateral joints: `l_shoulder_flexion`.
# torque_limit_nm caps the PD torque (peak isokinetic joint torques of trained adults, e.g.
# Anderson et al. 2007 J Biomech 40:3105 for the leg; shoulder ~150 N m as in the prototype).
# armature_kg_m2 is added inertia about each hinge: it keeps MuJoCo's joint-space inertia
# invertible where two hinge axes of a joint align (gimbal lock), and is of the order of the
# water's added inertia on a limb (a hand's about its wrist: ~0.01 kg m^2).
joints:
  waist:
    torque_limit_nm: 300
    armature_kg_m2: 0.01
    dofs: {flexion: [0, 1, 0], lateral: [-1, 0, 0], rotation: [0, 0, 1]}
  neck:
    torque_limit_nm: 60
    armature_kg_m2: 0.01
    dofs: {flexion: [0, 1, 0], lateral: [-1, 0, 0], rotation: [0, 0, 1]}
  # `ball: true` makes the shoulder one ball joint where the joint set gives all three DOFs (the
  # human set): PD on its orientation moves the arm the short way between key-poses, where three
  # hinges interpolate their Euler angles and swing the arm through the gimbal pole (abduction 90);
  # flexion, abduction and rotation are then the Euler angles of its orientation, in this order
  # (sim/ball.py). A style posed for the ball says so itself (`ball_joints: [shoulder]`: the
  # shipped butterfly and breaststroke); the front crawl and backstroke were posed on the hinge
  # chain, whose Euler paths their recoveries use, and swim with this setting (docs/swimming.md).
  shoulder:
    torque_limit_nm: 150
    armature_kg_m2: 0.01
    ball: false
    dofs: {flexion: [0, -1, 0], abduction: [1, 0, 0], rotation: [0, 0, -1]}
  elbow:
    torque_limit_nm: 80
    armature_kg_m2: 0.01
    dofs: {flexion: [0, -1, 0]}
  wrist:
    torque_limit_nm: 30
    armature_kg_m2: 0.01
    dofs: {flexion: [0, -1, 0], pronation: [0, 0, -1]}
  hip:
    torque_limit_nm: 250
    armature_kg_m2: 0.01
    dofs: {flexion: [0, -1, 0], abduction: [1, 0, 0], rotation: [0, 0, -1]}
  knee:
    torque_limit_nm: 150
    armature_kg_m2: 0.01
    dofs: {flexion: [0, 1, 0]}
  ankle:
    torque_limit_nm: 100
    armature_kg_m2: 0.01
    dofs: {plantarflexion: [0, 1, 0]}

# Ranges of motion in degrees, [lower, upper], per joint set. A DOF a set does not list is absent
# from the model (the joint is rigid about that axis).
joint_sets:
  # Table 3.1 of the thesis (after Faloutsos et al. 2001), its x/y/z axes mapped onto anatomical ones:
  # x -> flexion, y -> the segment's long axis (rotation, pronation) or, at shoulders and hips,
  # abduction, z -> lateral bending. Where its sign convention differs (hip flexion is negative in
  # the table) the range is re-signed so positive is the anatomical motion named above.
  thesis:
    waist: {flexion: [-45, 90], lateral: [-70, 70], rotation: [-50, 50]}
    neck: {flexion: [-50, 90], lateral: [-60, 60], rotation: [-80, 80]}
    shoulder: {flexion: [-90, 90], abduction: [-80, 160]}
    elbow: {flexion: [0, 120]}
    wrist: {flexion: [-45, 45], pronation: [-90, 90]}
    hip: {flexion: [-20, 120], abduction: [-20, 20]}
    knee: {flexion: [0, 165]}
    ankle: {plantarflexion: [-30, 100]}
  # The default: human ranges of motion (American Academy of Orthopaedic Surgeons, Greene & Heckman
  # 1994; trunk after Norkin & White 2016), with humeral rotation at the shoulders and rotation at the
  # hips, which an anatomical crawl recovery, a high-elbow catch and a breaststroke kick need.
  # Swimmers' ankles plantarflex further than the general population's (~80-90 degrees).
  human:
    waist: {flexion: [-30, 80], lateral: [-35, 35], rotation: [-45, 45]}
    neck: {flexion: [-60, 50], lateral: [-45, 45], rotation: [-80, 80]}
    shoulder: {flexion: [-60, 180], abduction: [-40, 180], rotation: [-90, 70]}
    elbow: {flexion: [0, 150]}
    wrist: {flexion: [-70, 80], pronation: [-80, 90]}
    hip: {flexion: [-30, 120], abduction: [-30, 45], rotation: [-45, 40]}
    knee: {flexion: [0, 140]}
    ankle: {plantarflexion: [-20, 85]}

# PD control (thesis 3.4.2): tau = kp (q_d - q) - kv qdot with both gains proportional to the mass
# distal to the joint (a shoulder drives upper arm, forearm and hand). The spring part is capped at
# torque_limit_nm; the damping (kv plus the kp dt of the stable PD, see sim/mjcf.py) is the joint's
# passive viscosity and bounds how fast a joint can turn: a shoulder at 150 N m reaches about
# 150 / (4.3 kg * (kv + kp * 0.01 s)) = 7 rad/s.
control:
  kp_nm_per_rad_per_kg: 300
  kv_nms_per_rad_per_kg: 2
