"""The simulated pool: MuJoCo model and data, the water, stepping with divergence checks.

:class:`World` is the one place where a MuJoCo step happens. Each step runs
``mj_step1`` (positions, velocities), the water kernels on that state (into ``xfrc_applied``),
then ``mj_step2`` (forces, integration), so the water always acts on the current state.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Mapping

import mujoco
import numpy as np

from sim.ball import euler_to_quat, quat_to_euler
from sim.body import Body
from sim.config import WaterConfig
from sim.errors import SimulationDiverged
from sim.mjcf import ROOT_JOINT, build_model
from sim.water import Water

log = logging.getLogger(__name__)
# MuJoCo prints its warnings itself; send them to logging instead (SimulationDiverged reports
# the ones that matter).
mujoco.set_mju_user_warning(lambda msg: log.warning("MuJoCo: %s", msg.strip()))

# Prone: the standing frame turned +90 degrees about y, so the head (z) points along the lane
# (+x), the front (x) down (-z), the left side (y) stays +y.
PRONE_QUAT = (math.cos(math.pi / 4), 0.0, math.sin(math.pi / 4), 0.0)
_DIVERGENCE_WARNINGS = (mujoco.mjtWarning.mjWARN_BADQACC, mujoco.mjtWarning.mjWARN_BADQVEL,
                        mujoco.mjtWarning.mjWARN_BADQPOS)


class _Ball:
    """A ball joint's PD: target orientation, gains, where its state lies in qpos and qvel."""

    def __init__(self, model: mujoco.MjModel, body: Body, seg) -> None:
        self.name = seg.joint_name
        self.dofs = [d.name for d in seg.dofs]
        self.axes = [d.axis for d in seg.dofs]
        self.ranges = [d.range_rad for d in seg.dofs]
        j = model.joint(seg.joint_name)
        self.qadr, self.dadr = int(j.qposadr[0]), int(j.dofadr[0])
        self.kp0 = body.kp_per_kg * body.distal_mass_kg(seg.name)
        self.kp = self.kp0
        self.damping0 = float(model.dof_damping[self.dadr])
        self.limit_nm = math.sqrt(3.0) * seg.torque_limit_nm
        self.angles = np.zeros(3)
        self.target = np.array([1.0, 0.0, 0.0, 0.0])
        self._err = np.zeros(3)

    def set_angles(self, angles: np.ndarray) -> None:
        self.angles[:] = angles
        self.target = euler_to_quat(self.axes, self.angles)

    def torque(self, data: mujoco.MjData) -> None:
        """The spring of the stable PD into ``qfrc_applied``: kp times the rotation vector from
        the joint's orientation to the target (the child's frame, as the ball's DOFs are),
        its length capped at sqrt(3) times the joint's strength: the three hinges it replaces
        reach that together, each capped alone (capping the length at the strength made the
        butterfly 0.1 m/s slower; capping each component bends the torque off the shortest
        way)."""
        mujoco.mju_subQuat(self._err, self.target, data.qpos[self.qadr:self.qadr + 4])
        tau = self.kp * self._err
        n = float(np.linalg.norm(tau))
        if n > self.limit_nm:
            tau *= self.limit_nm / n
        data.qfrc_applied[self.dadr:self.dadr + 3] = tau


class World:
    """A swimmer (or any body of boxes) in the pool of ``water``.

    Joints are driven by name through their DOFs (``l_shoulder_flexion``): a hinge's servo, or
    a ball joint's PD (:class:`_Ball`, the shoulder of the human joint set) whose target
    orientation its three DOFs' angles compose."""

    def __init__(self, body: Body, water: WaterConfig):
        self.body = body
        self.water_cfg = water
        self.model, self.spec = build_model(body, water)
        self.data = mujoco.MjData(self.model)
        self.water = Water(self.model, body, water)
        self.step_count = 0
        self._root_qpos = self.model.joint(ROOT_JOINT).qposadr[0]
        self._root_dof = self.model.joint(ROOT_JOINT).dofadr[0]
        self._act = {self.model.actuator(i).name: i for i in range(self.model.nu)}
        m = self.model
        self._balls = [_Ball(m, body, seg) for seg in body.segments if seg.ball]
        self._ball_of = {n: (b, k) for b in self._balls for k, n in enumerate(b.dofs)}
        self._qpos_of = {d.name: m.joint(d.name).qposadr[0] for d in body.dofs
                         if d.name not in self._ball_of}
        self._targets = [d.name for d in body.dofs]
        # the target vector's entries: hinges (indices into it and into ctrl), balls (slices)
        self._hinge_idx = np.array([i for i, n in enumerate(self._targets) if n in self._act],
                                   dtype=int)
        self._hinge_act = np.array([self._act[self._targets[i]] for i in self._hinge_idx],
                                   dtype=int)
        self._ball_idx = [np.array([self._targets.index(n) for n in b.dofs])
                          for b in self._balls]
        # the body's joint DOFs (every DOF after the free root's six): where the servos act.
        # Views into MuJoCo's own arrays, made once: servo_power_w runs every step.
        j = slice(self._root_dof + 6, m.nv)
        if set(range(m.nv)) - set(range(j.start, j.stop)) != set(
                range(self._root_dof, self._root_dof + 6)):
            raise RuntimeError("the free root's DOFs must come first in the model")
        d = self.data
        self._servo_terms = (d.qfrc_actuator[j], d.qfrc_damper[j], d.qfrc_applied[j])
        self._joint_qvel = d.qvel[j]
        self._qvel0 = np.zeros(m.nv - j.start)  # the last step's starting joint speeds
        self._power = np.zeros(m.nv - j.start)  # scratch for servo_power_w
        # the servos' own gains, so that scale_gains() always scales from them
        self._kp0 = {n: float(m.actuator_gainprm[i, 0]) for n, i in self._act.items()}
        self._damping0 = {n: float(m.dof_damping[m.joint(n).dofadr[0]]) for n in self._act}

    @property
    def actuator_names(self) -> list[str]:
        """The PD servos (one per hinge, named after it), in actuator order."""
        return list(self._act)

    @property
    def joint_names(self) -> list[str]:
        """The anatomical degrees of freedom (hinges and the angles of ball joints), in body
        order: the Trajectory's joint angles."""
        return list(self._targets)

    @property
    def target_names(self) -> list[str]:
        """The DOFs a target vector (:meth:`set_target_vector`) holds, in its order."""
        return list(self._targets)

    @property
    def ball_joints(self) -> list[str]:
        """The ball joints' MJCF names."""
        return [b.name for b in self._balls]

    def target_ranges(self) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper limits (rad) of each DOF, in target order."""
        r = {d.name: d.range_rad for d in self.body.dofs}
        return (np.array([r[n][0] for n in self._targets]),
                np.array([r[n][1] for n in self._targets]))

    def scale_gains(self, scale: Mapping[str, float]) -> None:
        """Scale kp and the damping of the named DOFs (1 restores the configured gains); a ball
        joint takes the scale of its DOFs (the last named)."""
        m = self.model
        for name, s in scale.items():
            if name in self._ball_of:
                b = self._ball_of[name][0]
                b.kp = s * b.kp0
                m.dof_damping[b.dadr:b.dadr + 3] = s * b.damping0
                continue
            i = self._act[name]
            m.actuator_gainprm[i, 0] = s * self._kp0[name]
            m.actuator_biasprm[i, 1] = -s * self._kp0[name]
            m.dof_damping[m.joint(name).dofadr[0]] = s * self._damping0[name]

    @property
    def dt_s(self) -> float:
        return float(self.model.opt.timestep)

    @property
    def time_s(self) -> float:
        return float(self.data.time)

    # --- state ---------------------------------------------------------------------------------

    def place(self, pos_m: tuple[float, float, float], quat=PRONE_QUAT,
              joints_rad: Mapping[str, float] | None = None,
              velocity_m_s: tuple[float, float, float] = (0.0, 0.0, 0.0)) -> None:
        """Reset and put the root at ``pos_m`` with orientation ``quat`` (w, x, y, z), joints at
        ``joints_rad`` by name (others 0), the whole body moving at ``velocity_m_s``."""
        mujoco.mj_resetData(self.model, self.data)
        q = self._root_qpos
        self.data.qpos[q:q + 3] = pos_m
        self.data.qpos[q + 3:q + 7] = np.asarray(quat) / np.linalg.norm(quat)
        self.data.qvel[self._root_dof:self._root_dof + 3] = velocity_m_s
        for b in self._balls:
            b.set_angles(np.zeros(3))
        for name, value in (joints_rad or {}).items():
            if name in self._ball_of:
                b, k = self._ball_of[name]
                b.angles[k] = value
            else:
                self.data.qpos[self._qpos_of[name]] = value
        for b in self._balls:
            self.data.qpos[b.qadr:b.qadr + 4] = euler_to_quat(b.axes, b.angles)
        self.set_targets(joints_rad or {})
        self.step_count = 0
        mujoco.mj_forward(self.model, self.data)
        self.water.apply(self.data)  # the first call also compiles or loads the kernel

    def set_targets(self, targets_rad: Mapping[str, float]) -> None:
        """PD targets (radians) by DOF name (``l_shoulder_flexion``); unnamed DOFs keep theirs.
        Targets outside a joint's range are held at its limit by the servo's control range."""
        changed = set()
        for name, value in targets_rad.items():
            if name not in self._act and name not in self._ball_of:
                raise ValueError(f"no joint {name!r} in this model; joints: "
                                 f"{', '.join(self._targets)}")
            if not math.isfinite(value):
                raise ValueError(f"target of {name} is {value}, not a finite angle")
            if name in self._ball_of:
                b, k = self._ball_of[name]
                lo, hi = b.ranges[k]
                b.angles[k] = min(max(value, lo), hi)
                changed.add(b.name)
            else:
                self.data.ctrl[self._act[name]] = value
        for b in self._balls:
            if b.name in changed:
                b.set_angles(b.angles)

    def set_target_vector(self, targets_rad: np.ndarray) -> None:
        """Every DOF's target (rad) in :attr:`target_names` order, within the limits (the
        controller's fast path)."""
        self.data.ctrl[self._hinge_act] = targets_rad[self._hinge_idx]
        for b, idx in zip(self._balls, self._ball_idx, strict=True):
            b.set_angles(targets_rad[idx])

    def ball_quats(self) -> np.ndarray:
        """The ball joints' orientations [n_balls, 4] (w, x, y, z) relative to their parents."""
        return np.array([self.data.qpos[b.qadr:b.qadr + 4] for b in self._balls]).reshape(-1, 4)

    def angles_from(self, hinge_qpos: np.ndarray, ball_quats: np.ndarray) -> np.ndarray:
        """Joint angles [T, J] in :attr:`joint_names` order from recorded hinge positions
        [T, H] (hinges in :attr:`hinge_qpos_adr` order) and ball orientations [T, n_balls, 4]."""
        T = len(hinge_qpos)
        out = np.empty((T, len(self._targets)))
        hinges = [i for i, n in enumerate(self._targets) if n not in self._ball_of]
        out[:, hinges] = hinge_qpos
        for j, (b, idx) in enumerate(zip(self._balls, self._ball_idx, strict=True)):
            out[:, idx] = quat_to_euler(b.axes, ball_quats[:, j], b.ranges)
        return out

    @property
    def hinge_qpos_adr(self) -> list[int]:
        """qpos addresses of the hinge DOFs, in joint-name order (balls left out)."""
        return [int(self._qpos_of[n]) for n in self._targets if n in self._qpos_of]

    def joint_angles(self) -> dict[str, float]:
        """Every DOF's angle (rad) by name (a ball joint's as its Euler angles)."""
        q = self.angles_from(self.data.qpos[self.hinge_qpos_adr][None],
                             self.ball_quats()[None])[0]
        return dict(zip(self._targets, (float(x) for x in q), strict=True))

    def servo_power_w(self) -> float:
        """The servos' mechanical power over the last step (W, never negative): over every joint
        DOF, |torque x joint speed| at the step's start, the torque being the whole stable PD's:
        its spring (a hinge's actuator force, a ball's applied torque) plus its damping (the
        joint's damping is the PD's kv + kp dt). Balance and steering act through the same
        servos, so they are in it; the water's forces (on the bodies, ``xfrc_applied``) are
        not."""
        # the torques of the last step, computed from its starting state (MuJoCo's actuation
        # and damping, the ball's spring), times the joint speeds they acted on
        act, damper, applied = self._servo_terms
        p = self._power
        np.add(act, damper, out=p)
        np.add(p, applied, out=p)
        np.multiply(p, self._qvel0, out=p)
        return float(np.abs(p, out=p).sum())

    # --- stepping -------------------------------------------------------------------------------

    def step(self, n: int = 1) -> None:
        """Advance ``n`` steps with the water acting; raise :class:`SimulationDiverged` if the
        state goes non-finite or MuJoCo finds it unstable."""
        m, d, water = self.model, self.data, self.water
        for _ in range(n):
            t = d.time
            self._qvel0[:] = self._joint_qvel  # the step's starting joint speeds
            mujoco.mj_step1(m, d)
            for b in self._balls:
                b.torque(d)
            bad = water.apply(d)
            if bad >= 0:
                raise SimulationDiverged(self.step_count, d.time, water.tables.names[bad],
                                         "the water force on it is not finite")
            mujoco.mj_step2(m, d)
            # MuJoCo resets the data (and the clock) when it finds the state unstable; the
            # counters are read only then, and every 64 steps, as reading them costs time.
            if d.time <= t or self.step_count % 64 == 0:
                for w in _DIVERGENCE_WARNINGS:
                    if d.warning[w].number:
                        self._diverged(w, t)
            self.step_count += 1

    def _diverged(self, warning: mujoco.mjtWarning, time_s: float) -> None:
        info = int(self.data.warning[warning].lastinfo)
        if warning == mujoco.mjtWarning.mjWARN_BADQPOS:
            joint = int(np.searchsorted(self.model.jnt_qposadr, info, side="right") - 1)
            body_id = int(self.model.jnt_bodyid[max(joint, 0)])
        else:
            body_id = int(self.model.dof_bodyid[min(info, self.model.nv - 1)])
        what = {mujoco.mjtWarning.mjWARN_BADQACC: "acceleration",
                mujoco.mjtWarning.mjWARN_BADQVEL: "velocity",
                mujoco.mjtWarning.mjWARN_BADQPOS: "position"}[warning]
        raise SimulationDiverged(self.step_count, time_s, self.model.body(body_id).name,
                                 f"MuJoCo found a non-finite or huge {what}")

    def warnings(self) -> dict[str, int]:
        """MuJoCo's warning counters that are non-zero, by name."""
        return {mujoco.mjtWarning(i).name: int(self.data.warning[i].number)
                for i in range(len(self.data.warning)) if self.data.warning[i].number}

    # --- measures ---------------------------------------------------------------------------------

    def com_m(self) -> np.ndarray:
        """Whole-body centre of mass [3] (m)."""
        return self.data.subtree_com[self.model.body(self.body.root.name).id].copy()

    def lowest_point_m(self) -> float:
        """Lowest z (m) of any segment's box corner."""
        t = self.water.tables
        ids = self.water.body_id
        rz = self.data.xmat[ids, 6:9]  # third rows of the segments' rotations
        zc = self.data.xpos[ids, 2] + np.einsum("bi,bi->b", rz, t.center)
        return float(np.min(zc - np.einsum("bi,bi->b", np.abs(rz), t.half)))

    def roll_pitch_deg(self, segment: str | None = None) -> tuple[float, float]:
        """Roll and pitch (degrees) of a segment (default the root), swimming along +x.

        Pitch is the elevation of the segment's long axis (standing z): positive head up.
        Roll is the rotation about it: 0 prone, 180 supine, positive with the left side up.
        """
        R = self.data.body(segment or self.body.root.name).xmat.reshape(3, 3)
        front, left, up = R[:, 0], R[:, 1], R[:, 2]
        pitch = math.degrees(math.asin(max(-1.0, min(1.0, up[2]))))
        roll = math.degrees(math.atan2(left[2], -front[2]))
        return roll, pitch
