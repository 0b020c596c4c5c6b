"""MJCF generated from the body and water configs, with MuJoCo's model-editing API (MjSpec).

Everything is named: bodies and geoms after segments (``l_forearm``), hinges and their position
servos after degrees of freedom (``l_shoulder_flexion``), sites after skeleton keypoints
(``l_wrist``), the free joint of the root ``root``. Callers access the model by these names.

The pool frame: x along the lane (0 at the start wall), y across (0 on the centre line), z up,
water surface at z = 0. The pool is a floor and four walls the swimmer collides with; the
swimmer's own segments do not collide with each other (as in the thesis, whose colliders only
sensed the water).
"""

from __future__ import annotations

import math

import mujoco

from sim.body import Body
from sim.config import WaterConfig

ROOT_JOINT = "root"
# Collision filtering: swimmer segments touch the pool, never each other.
_SWIMMER_CONTYPE, _SWIMMER_CONAFFINITY = 1, 2
_POOL_CONTYPE, _POOL_CONAFFINITY = 2, 1
_FREEBOARD_M = 0.3  # walls stand this far above the water


def build_spec(body: Body, water: WaterConfig) -> mujoco.MjSpec:
    """The MjSpec of the pool and the swimmer in its standing pose at the origin."""
    spec = mujoco.MjSpec()
    spec.modelname = "strokelab"
    spec.compiler.degree = False
    spec.option.timestep = water.timestep_s
    spec.option.gravity = [0.0, 0.0, -water.gravity_m_s2]
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    _add_pool(spec, water)

    frames: dict[str, mujoco.MjsBody] = {}
    for seg in body.segments:
        parent = spec.worldbody if seg.parent is None else frames[seg.parent]
        b = parent.add_body(name=seg.name, pos=list(seg.origin_m))
        frames[seg.name] = b
        if seg.parent is None:
            b.add_freejoint(name=ROOT_JOINT)
        if seg.ball:
            # no limit: MuJoCo's ball limit is a cone on the whole rotation, which cannot say the
            # anatomical per-axis ranges; the targets are held within those (sim/world.py)
            b.add_joint(name=seg.joint_name, type=mujoco.mjtJoint.mjJNT_BALL)
        for dof in () if seg.ball else seg.dofs:
            b.add_joint(name=dof.name, type=mujoco.mjtJoint.mjJNT_HINGE, axis=list(dof.axis),
                        range=list(dof.range_rad), limited=mujoco.mjtLimited.mjLIMITED_TRUE)
        b.add_geom(name=seg.name, type=mujoco.mjtGeom.mjGEOM_BOX, size=list(seg.half_size_m),
                   pos=list(seg.center_m), mass=seg.mass_kg, contype=_SWIMMER_CONTYPE,
                   conaffinity=_SWIMMER_CONAFFINITY, rgba=[0.85, 0.6, 0.45, 1.0])
    for kp in body.keypoints:
        frames[kp.segment].add_site(name=kp.name, pos=list(kp.pos_m), size=[0.015, 0, 0])

    # PD servos (thesis 3.4.2): tau = kp (q_d - q) - kv qdot, gains proportional to the mass
    # distal to the joint. Made a stable PD (Tan, Liu & Turk 2011, cited by the thesis): the
    # target is compared with the position one step ahead, q + dt qdot, which adds kp dt to the
    # damping. The spring part is a position servo capped at the joint's strength; all damping is
    # the joint's own (passive viscosity, not capped), which MuJoCo integrates implicitly: a
    # capped damper turns explicit when it saturates, and on a light hand or foot that diverges.
    # Armature keeps the joint-space inertia invertible where a joint's hinge axes align.
    dt = water.timestep_s
    for seg in body.segments:
        if not seg.dofs:
            continue
        distal = body.distal_mass_kg(seg.name)
        kp, kv = body.kp_per_kg * distal, body.kv_per_kg * distal
        if seg.ball:
            # the same stable PD on the orientation: the spring is applied by World (a position
            # servo cannot drive a ball joint), the damping is the joint's own, as for hinges
            joint = spec.joint(seg.joint_name)
            joint.damping = [kv + kp * dt, 0.0, 0.0]
            joint.armature = seg.armature_kg_m2
            continue
        for dof in seg.dofs:
            joint = spec.joint(dof.name)
            joint.damping = [kv + kp * dt, 0.0, 0.0]  # linear damping only
            joint.armature = seg.armature_kg_m2
            act = spec.add_actuator(name=dof.name, target=dof.name,
                                    trntype=mujoco.mjtTrn.mjTRN_JOINT)
            act.set_to_position(kp=kp, kv=0.0)
            act.ctrlrange = list(dof.range_rad)
            act.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
            act.forcerange = [-seg.torque_limit_nm, seg.torque_limit_nm]
            act.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
    return spec


def _add_pool(spec: mujoco.MjSpec, water: WaterConfig) -> None:
    """Floor and walls as planes (a plane's collision test with a box is cheap; box-box pairs
    with pool-sized boxes cost more than the swimmer's whole dynamics)."""
    length, width, depth = water.pool.length_m, water.pool.width_m, water.pool.depth_m
    w = spec.worldbody
    kw = dict(type=mujoco.mjtGeom.mjGEOM_PLANE, contype=_POOL_CONTYPE,
              conaffinity=_POOL_CONAFFINITY, rgba=[0.55, 0.75, 0.85, 1.0])
    half_height = 0.5 * (depth + _FREEBOARD_M)
    zc = -depth + half_height
    # A plane's normal is its local z: walls are turned so that their normals point inwards.
    w.add_geom(name="pool_floor", size=[length / 2, width / 2, 0.1],
               pos=[length / 2, 0.0, -depth], **kw)
    w.add_geom(name="pool_wall_start", size=[half_height, width / 2, 0.1], pos=[0.0, 0.0, zc],
               quat=_quat_y(math.pi / 2), **kw)
    w.add_geom(name="pool_wall_end", size=[half_height, width / 2, 0.1], pos=[length, 0.0, zc],
               quat=_quat_y(-math.pi / 2), **kw)
    w.add_geom(name="pool_wall_right", size=[length / 2, half_height, 0.1],
               pos=[length / 2, -width / 2, zc], quat=_quat_x(-math.pi / 2), **kw)
    w.add_geom(name="pool_wall_left", size=[length / 2, half_height, 0.1],
               pos=[length / 2, width / 2, zc], quat=_quat_x(math.pi / 2), **kw)


def _quat_x(angle: float) -> list[float]:
    return [math.cos(angle / 2), math.sin(angle / 2), 0.0, 0.0]


def _quat_y(angle: float) -> list[float]:
    return [math.cos(angle / 2), 0.0, math.sin(angle / 2), 0.0]


def build_model(body: Body, water: WaterConfig) -> tuple[mujoco.MjModel, mujoco.MjSpec]:
    spec = build_spec(body, water)
    return spec.compile(), spec


def to_xml(body: Body, water: WaterConfig) -> str:
    """MJCF text that MuJoCo's own tools (``simulate``, ``mujoco.viewer``) open as it is."""
    spec = build_spec(body, water)
    spec.compile()
    return spec.to_xml()
