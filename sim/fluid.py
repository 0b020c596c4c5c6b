"""Water force kernels: voxel buoyancy and the two drag laws (thesis 3.3; DESIGN.md "Water").

Pure functions of the bodies' kinematic state, compiled with numba. Each segment is a box; the
water is at rest, its surface the plane z = 0. For every segment the kernels return the wrench of
each physical term (buoyancy, pressure drag, skin friction) about the segment's centre of mass,
in world coordinates, ready for MuJoCo's ``xfrc_applied``.

Drag is computed in the segment frame: a point p (segment frame) moves with u = v_o + w x p,
where v_o and w are the frame origin's velocity and the angular velocity rotated into the
segment frame, so a face normal is a coordinate axis.

Inputs shared by the kernels (S segments; MuJoCo arrays are indexed by body id):

- ``xpos [nbody,3]``, ``xmat [nbody,9]`` (row-major, world = R @ local), ``xipos [nbody,3]``,
  ``cvel [nbody,6]`` ([w, v] at ``subtree_com`` of the body's root), ``subtree_com [nbody,3]``;
- ``body_id [S]``, ``root_id [S]``: MuJoCo ids of each segment and of its tree's root;
- ``center [S,3]`` box centre in the segment frame (m), ``half [S,3]`` half extents (m);
- ``volume [S]``: buoyant volume m / rho_segment (m^3); it changes as the lungs fill;
- ``cd [S]``: flat-plate drag coefficient per segment (surface law);
- ``open_ [S,6,v,v]``: 1 for a wetted patch, 0 for one covered by a jointed neighbour;
- ``out [S,3,6]``: per segment and term (:data:`BUOYANCY`, :data:`PRESSURE`,
  :data:`FRICTION`) force [N] and torque about the COM [N m], world frame.

The inner loops are branch-free so that LLVM vectorises them; ``fastmath`` allows reassociation
(not 'nnan'/'ninf'), and the finiteness check runs outside it, so non-finite states are caught.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

BUOYANCY, PRESSURE, FRICTION = 0, 1, 2
TERMS = ("buoyancy", "pressure", "friction")

_FAST = {"nsz", "arcp", "contract", "afn", "reassoc"}  # no 'nnan'/'ninf': isfinite must work
_FLAT = 1e-9  # vertical half extent (m) below which an element counts as flat


@njit(cache=True, fastmath=_FAST, inline="always")
def _clamp01(x):
    return min(max(x, 0.0), 1.0)


@njit(cache=True, fastmath=_FAST)
def _range_sums(lo, hi):
    """Count, sum of m and sum of m^2 over the integers lo..hi (zeros if empty)."""
    if hi < lo:
        return 0.0, 0.0, 0.0
    n = hi - lo + 1.0
    s1 = 0.5 * (lo + hi) * n
    s2 = (hi * (hi + 1.0) * (2.0 * hi + 1.0) - (lo - 1.0) * lo * (2.0 * lo - 1.0)) / 6.0
    return n, s1, s2


@njit(cache=True, fastmath=_FAST)
def column_fraction_sums(q0, q1, n):
    """For k_m = clamp(q0 + q1 m, 0, 1), m = 0..n-1: return (sum k_m, sum m k_m) in closed form.

    The submerged fractions of a column of voxels are such a clamped linear sequence (the
    voxel depth is linear in m); summing it exactly in O(1) is what makes buoyancy O(v^2).
    """
    if abs(q1) < 1e-12:
        k = _clamp01(q0)
        return n * k, k * n * (n - 1.0) / 2.0
    # m where the linear part reaches 0 and 1, kept within [-1, n] before rounding
    m0 = min(max(-q0 / q1, -1.0), n + 0.0)
    m1 = min(max((1.0 - q0) / q1, -1.0), n + 0.0)
    if q1 > 0.0:  # fraction grows with m: zeros, then linear, then ones
        one_lo, one_hi = max(math.ceil(m1), 0.0), n - 1.0
        lin_lo, lin_hi = max(math.floor(m0) + 1.0, 0.0), min(math.ceil(m1) - 1.0, n - 1.0)
    else:  # ones, then linear, then zeros
        one_lo, one_hi = 0.0, min(math.floor(m1), n - 1.0)
        lin_lo, lin_hi = max(math.floor(m1) + 1.0, 0.0), min(math.ceil(m0) - 1.0, n - 1.0)
    c1, s1, _ = _range_sums(one_lo, one_hi)
    cl, sl1, sl2 = _range_sums(lin_lo, lin_hi)
    k0 = c1 + q0 * cl + q1 * sl1
    k1 = s1 + q0 * sl1 + q1 * sl2
    return k0, k1


@njit(cache=True, fastmath=_FAST)
def _frame(b, xpos, xmat, cvel, subtree_com, body_id, root_id, R, wl, vl):
    """Fill R [3,3] (segment to world), the angular velocity wl and the frame origin's
    velocity vl, both in the segment frame."""
    bid = body_id[b]
    rid = root_id[b]
    for i in range(3):
        for j in range(3):
            R[i, j] = xmat[bid, 3 * i + j]
    w0, w1, w2 = cvel[bid, 0], cvel[bid, 1], cvel[bid, 2]
    # cvel's linear part is the velocity of the point at the root's subtree COM: shift it.
    r0 = xpos[bid, 0] - subtree_com[rid, 0]
    r1 = xpos[bid, 1] - subtree_com[rid, 1]
    r2 = xpos[bid, 2] - subtree_com[rid, 2]
    v0 = cvel[bid, 3] + w1 * r2 - w2 * r1
    v1 = cvel[bid, 4] + w2 * r0 - w0 * r2
    v2 = cvel[bid, 5] + w0 * r1 - w1 * r0
    for i in range(3):
        wl[i] = R[0, i] * w0 + R[1, i] * w1 + R[2, i] * w2
        vl[i] = R[0, i] * v0 + R[1, i] * v1 + R[2, i] * v2


@njit(cache=True, fastmath=_FAST)
def _lowest_z(b, zo, R, center, half):
    """Height (m) of the box's lowest corner, the frame origin being at height zo."""
    zc = zo + R[2, 0] * center[b, 0] + R[2, 1] * center[b, 1] + R[2, 2] * center[b, 2]
    return zc - (abs(R[2, 0]) * half[b, 0] + abs(R[2, 1]) * half[b, 1]
                 + abs(R[2, 2]) * half[b, 2])


@njit(cache=True, fastmath=_FAST)
def _buoyancy(b, v, zo, R, center, half, volume, rho, g, fw, tw):
    """Archimedes per voxel: F = rho g V_vox k upward, V_vox = volume / v^3, k the voxel's
    submerged fraction (exact for a horizontal slab: k = clamp(1/2 - z / (2 h_z)), with h_z the
    voxel's vertical half extent). Sums over each column of voxels in closed form. Adds the force
    and the torque about the frame origin (at height zo), world frame, to fw and tw."""
    hz_box = abs(R[2, 0]) * half[b, 0] + abs(R[2, 1]) * half[b, 1] + abs(R[2, 2]) * half[b, 2]
    zc = zo + R[2, 0] * center[b, 0] + R[2, 1] * center[b, 1] + R[2, 2] * center[b, 2]
    if zc - hz_box >= 0.0:
        return  # entirely above the water
    n = float(v)
    f_vox = rho * g * volume[b] / (n * n * n)
    # voxel (i, j, m) centre, segment frame: first + i * step0 + j * step1 + m * step2
    h0, h1, h2 = half[b, 0] / n, half[b, 1] / n, half[b, 2] / n
    first0, first1, first2 = center[b, 0] - half[b, 0] + h0, center[b, 1] - half[b, 1] + h1, \
        center[b, 2] - half[b, 2] + h2
    if zc + hz_box <= 0.0:
        # Entirely submerged: all k = 1; the voxel centres average to the box centre.
        sk = n * n * n
        sx = sk * (R[0, 0] * center[b, 0] + R[0, 1] * center[b, 1] + R[0, 2] * center[b, 2])
        sy = sk * (R[1, 0] * center[b, 0] + R[1, 1] * center[b, 1] + R[1, 2] * center[b, 2])
    else:
        inv2h = 1.0 / (2.0 * hz_box / n)  # voxel vertical half extent is hz_box / v
        # world offsets (x, y from the origin; z absolute) of voxel (0,0,0) and per index step
        x00 = R[0, 0] * first0 + R[0, 1] * first1 + R[0, 2] * first2
        y00 = R[1, 0] * first0 + R[1, 1] * first1 + R[1, 2] * first2
        z00 = zo + R[2, 0] * first0 + R[2, 1] * first1 + R[2, 2] * first2
        dxi, dyi, dzi = 2 * h0 * R[0, 0], 2 * h0 * R[1, 0], 2 * h0 * R[2, 0]
        dxj, dyj, dzj = 2 * h1 * R[0, 1], 2 * h1 * R[1, 1], 2 * h1 * R[2, 1]
        dxm, dym, dzm = 2 * h2 * R[0, 2], 2 * h2 * R[1, 2], 2 * h2 * R[2, 2]
        q1 = -dzm * inv2h
        sk, sx, sy = 0.0, 0.0, 0.0  # sums of k, k x, k y over voxels
        for i in range(v):
            for j in range(v):
                z0 = z00 + i * dzi + j * dzj
                k0, k1 = column_fraction_sums(0.5 - z0 * inv2h, q1, n)
                sk += k0
                sx += (x00 + i * dxi + j * dxj) * k0 + dxm * k1
                sy += (y00 + i * dyi + j * dyj) * k0 + dym * k1
    fw[2] += f_vox * sk
    # sum of r x (0, 0, f) over voxels = (sum f y, -sum f x, 0)
    tw[0] += f_vox * sy
    tw[1] -= f_vox * sx


@njit(cache=True, fastmath=_FAST)
def _thesis_drag(b, v, zo, R, wl, vl, center, half, rho, cd_thesis, fl, tl):
    """The thesis' drag per voxel: F = -1/2 rho C_d A_p |u| u k, A_p the product of the voxel's
    two largest edges, u the voxel's velocity, k its submerged fraction (thesis 3.3.3).
    Adds force and torque about the origin, segment frame, to fl and tl.

    Voxels are visited in rows along the box's third axis, p(m) = r + m e: along a row the
    depth and the velocity are linear in m, and the row's torque is r x sum(f) + e x sum(m f).
    """
    n = float(v)
    e0, e1, e2 = 2 * half[b, 0] / n, 2 * half[b, 1] / n, 2 * half[b, 2] / n
    area = e0 * e1 * e2 / min(e0, min(e1, e2))  # the two largest edges
    c = 0.5 * rho * cd_thesis * area
    hz = 0.5 * (abs(R[2, 0]) * e0 + abs(R[2, 1]) * e1 + abs(R[2, 2]) * e2)
    inv2h = 1.0 / (2.0 * hz)
    dz = R[2, 2] * e2  # depth step along a row
    du0, du1 = wl[1] * e2, -wl[0] * e2  # velocity step along a row: w x e, e = (0, 0, e2)
    r2 = center[b, 2] - half[b, 2] + 0.5 * e2
    f0 = f1 = f2 = t0 = t1 = t2 = 0.0
    for i in range(v):
        r0 = center[b, 0] - half[b, 0] + e0 * (i + 0.5)
        for j in range(v):
            r1 = center[b, 1] - half[b, 1] + e1 * (j + 0.5)
            z0 = zo + R[2, 0] * r0 + R[2, 1] * r1 + R[2, 2] * r2
            # velocity of the row's first voxel, u = v_o + w x r
            a0 = vl[0] + wl[1] * r2 - wl[2] * r1
            a1 = vl[1] + wl[2] * r0 - wl[0] * r2
            a2 = vl[2] + wl[0] * r1 - wl[1] * r0
            g0 = g1 = g2 = m0 = m1 = 0.0  # sums of f and of m f (first two components)
            for m in range(v):
                k = _clamp01(0.5 - (z0 + m * dz) * inv2h)
                u0 = a0 + m * du0
                u1 = a1 + m * du1
                s = -c * k * math.sqrt(u0 * u0 + u1 * u1 + a2 * a2)
                h0, h1 = s * u0, s * u1
                g0 += h0
                g1 += h1
                g2 += s * a2
                m0 += m * h0
                m1 += m * h1
            f0 += g0
            f1 += g1
            f2 += g2
            # r x G + e x M, e = (0, 0, e2)
            t0 += r1 * g2 - r2 * g1 - e2 * m1
            t1 += r2 * g0 - r0 * g2 + e2 * m0
            t2 += r0 * g1 - r1 * g0
    fl[0] += f0
    fl[1] += f1
    fl[2] += f2
    tl[0] += t0
    tl[1] += t1
    tl[2] += t2


@njit(cache=True, fastmath=_FAST)
def _surface_drag(b, v, zo, R, wl, vl, center, half, cd, open_, rho, cf, fpl, tpl, ffl, tfl):
    """The surface law, per face patch of area dA, outward normal n, velocity u:
    pressure -n 1/2 rho C_d dA max(n.u, 0)^2, the flat-plate law on leading patches, and skin
    friction -1/2 rho C_f dA |u_t| u_t with u_t = u - (n.u) n, each times the patch's submerged
    fraction and its open flag (covered patches feel nothing). Adds pressure (fpl, tpl) and
    friction (ffl, tfl) force and torque about the origin, segment frame.

    Each face is worked in its own axes (a, b, c) = (a, a+1, a+2) mod 3, a cyclic, so
    right-handed, permutation of the segment axes: n = s e_a, patches in rows along c,
    p(j) = (pa, pb, rc + j ec), along which depth and velocity are linear in j; a row's torque
    is r x sum(f) + e x sum(j f).
    """
    n = float(v)
    for face in range(6):
        a = face // 2
        s = 1.0 if face % 2 == 0 else -1.0
        ib, ic = (a + 1) % 3, (a + 2) % 3
        hb, hc = half[b, ib] / n, half[b, ic] / n  # patch half sizes
        ec = 2.0 * hc  # row step
        da = 4.0 * hb * hc
        kp = 0.5 * rho * cd[b] * da
        kf = 0.5 * rho * cf * da
        inv2h = 1.0 / (2.0 * max(abs(R[2, ib]) * hb + abs(R[2, ic]) * hc, _FLAT))
        wa, wb, wc = wl[a], wl[ib], wl[ic]
        va, vb, vc = vl[a], vl[ib], vl[ic]
        pa = center[b, a] + s * half[b, a]
        rc = center[b, ic] - half[b, ic] + hc
        dz = R[2, ic] * ec
        dua, dub = wb * ec, -wa * ec  # velocity step along a row: w x (0, 0, ec)
        fa = ta_b = ta_c = 0.0  # pressure: force along a, torque (b, c components)
        gb = gc = sa = sb = sc = 0.0  # friction: force (b, c), torque (a, b, c)
        for i in range(v):
            pb = center[b, ib] - half[b, ib] + hb * (2 * i + 1)
            z0 = zo + R[2, a] * pa + R[2, ib] * pb + R[2, ic] * rc
            # velocity of the row's first patch, u = v_o + w x p
            ua0 = va + wb * rc - wc * pb
            ub0 = vb + wc * pa - wa * rc
            uc = vc + wa * pb - wb * pa
            pf = pj = qb = qc = qj = 0.0  # row sums: pressure, j * pressure, friction b, c, j*b
            for j in range(v):
                k = _clamp01(0.5 - (z0 + j * dz) * inv2h) * open_[b, face, i, j]
                ua = ua0 + j * dua
                ub = ub0 + j * dub
                # pressure on a leading patch (n.u = s ua > 0), along -n
                pn = -s * kp * k * max(s * ua, 0.0) ** 2
                pf += pn
                pj += j * pn
                # skin friction along the tangential velocity (ub, uc)
                q = -kf * k * math.sqrt(ub * ub + uc * uc)
                qb += q * ub
                qc += q * uc
                qj += j * q * ub
            fa += pf
            ta_b += rc * pf + ec * pj  # (p x (pn, 0, 0))_b summed over the row
            ta_c -= pb * pf
            gb += qb
            gc += qc
            sa += pb * qc - rc * qb - ec * qj
            sb -= pa * qc
            sc += pa * qb
        fpl[a] += fa
        tpl[ib] += ta_b
        tpl[ic] += ta_c
        ffl[ib] += gb
        ffl[ic] += gc
        tfl[a] += sa
        tfl[ib] += sb
        tfl[ic] += sc


@njit(cache=True, fastmath=_FAST, inline="always")
def _rotate(R, x):
    """R @ x for a 3-vector, as a tuple (segment frame to world)."""
    return (R[0, 0] * x[0] + R[0, 1] * x[1] + R[0, 2] * x[2],
            R[1, 0] * x[0] + R[1, 1] * x[1] + R[1, 2] * x[2],
            R[2, 0] * x[0] + R[2, 1] * x[1] + R[2, 2] * x[2])


@njit(cache=True, fastmath=_FAST)
def _store(b, term, R, fl, tl, world, xpos, xipos, bid, out):
    """Write one term's wrench: rotated to world if given in the segment frame (world=False),
    torque moved from the frame origin to the COM: tau_com = tau_o + (o - com) x F."""
    if world:
        f0, f1, f2 = fl[0], fl[1], fl[2]
        t0, t1, t2 = tl[0], tl[1], tl[2]
    else:
        f0, f1, f2 = _rotate(R, fl)
        t0, t1, t2 = _rotate(R, tl)
    d0 = xpos[bid, 0] - xipos[bid, 0]
    d1 = xpos[bid, 1] - xipos[bid, 1]
    d2 = xpos[bid, 2] - xipos[bid, 2]
    out[b, term, 0] = f0
    out[b, term, 1] = f1
    out[b, term, 2] = f2
    out[b, term, 3] = t0 + d1 * f2 - d2 * f1
    out[b, term, 4] = t1 + d2 * f0 - d0 * f2
    out[b, term, 5] = t2 + d0 * f1 - d1 * f0


@njit(cache=True, fastmath=_FAST)
def _limit_drag(b, R, wl, vl, xpos, xipos, bid, mass_eff, inertia_eff, dt, out):
    """Explicit drag may not take more kinetic energy from a segment in one step than it has:
    if -P dt > K, with P = F.v + tau.w the drag power and K = (m v^2 + I w^2) / 2 from the
    segment's effective (articulated) mass and inertia, both drag terms are scaled by
    K / (-P dt). For quadratic drag -P / K is the rate dF/du / m that makes explicit
    integration unstable past 2 / dt; the limit acts from 1 / dt, so realistic strokes are
    untouched and violent ones (or the thesis law at high voxel counts) stay stable.
    Returns the scale applied (1 when untouched)."""
    w0, w1, w2 = _rotate(R, wl)
    o0, o1, o2 = _rotate(R, vl)
    r0 = xipos[bid, 0] - xpos[bid, 0]
    r1 = xipos[bid, 1] - xpos[bid, 1]
    r2 = xipos[bid, 2] - xpos[bid, 2]
    # COM velocity: origin velocity + w x r (world)
    v0 = o0 + w1 * r2 - w2 * r1
    v1 = o1 + w2 * r0 - w0 * r2
    v2 = o2 + w0 * r1 - w1 * r0
    power = 0.0
    for term in (PRESSURE, FRICTION):
        power += (out[b, term, 0] * v0 + out[b, term, 1] * v1 + out[b, term, 2] * v2
                  + out[b, term, 3] * w0 + out[b, term, 4] * w1 + out[b, term, 5] * w2)
    kinetic = 0.5 * (mass_eff[b] * (v0 * v0 + v1 * v1 + v2 * v2)
                     + inertia_eff[b] * (w0 * w0 + w1 * w1 + w2 * w2))
    if -power * dt <= kinetic:
        return 1.0
    scale = kinetic / (-power * dt)
    for term in (PRESSURE, FRICTION):
        for i in range(6):
            out[b, term, i] *= scale
    return scale


@njit(cache=True)  # strict IEEE here: under fastmath, x - x == 0 may be folded to true
def _finite(out, b):
    for term in range(out.shape[1]):
        for i in range(6):
            if not math.isfinite(out[b, term, i]):
                return False
    return True


@njit(cache=True, fastmath=_FAST)
def water_wrenches(model, v, xpos, xmat, xipos, cvel, subtree_com, body_id, root_id,
                   center, half, volume, cd, open_, rho, g, cd_thesis, cf, mass_eff,
                   inertia_eff, dt, out, scale, xfrc):
    """All water wrenches into ``out``; their sums per segment into ``xfrc [nbody,6]`` (MuJoCo's
    ``xfrc_applied``) at each segment's body id. ``model`` 0: surface law, 1: thesis law.
    ``mass_eff [S]`` (kg), ``inertia_eff [S]`` (kg m^2): effective inertia of each segment in
    the articulated body, for the drag limit over a step of ``dt`` (s), whose factor per segment
    goes to ``scale [S]``. Returns -1, or the index of the first segment whose wrench is not
    finite."""
    R = np.empty((3, 3))
    wl = np.empty(3)
    vl = np.empty(3)
    f1 = np.empty(3)
    t1 = np.empty(3)
    f2 = np.empty(3)
    t2 = np.empty(3)
    bad = -1
    for b in range(body_id.shape[0]):
        bid = body_id[b]
        zo = xpos[bid, 2]
        _frame(b, xpos, xmat, cvel, subtree_com, body_id, root_id, R, wl, vl)
        f1[:] = 0.0
        t1[:] = 0.0
        _buoyancy(b, v, zo, R, center, half, volume, rho, g, f1, t1)
        _store(b, BUOYANCY, R, f1, t1, True, xpos, xipos, bid, out)
        f1[:] = 0.0
        t1[:] = 0.0
        f2[:] = 0.0
        t2[:] = 0.0
        if _lowest_z(b, zo, R, center, half) < 0.0:  # no drag in the air
            if model == 0:
                _surface_drag(b, v, zo, R, wl, vl, center, half, cd, open_, rho, cf,
                              f1, t1, f2, t2)
            else:
                _thesis_drag(b, v, zo, R, wl, vl, center, half, rho, cd_thesis, f1, t1)
        _store(b, PRESSURE, R, f1, t1, False, xpos, xipos, bid, out)
        _store(b, FRICTION, R, f2, t2, False, xpos, xipos, bid, out)
        scale[b] = _limit_drag(b, R, wl, vl, xpos, xipos, bid, mass_eff, inertia_eff, dt, out)
        for i in range(6):
            xfrc[bid, i] = out[b, BUOYANCY, i] + out[b, PRESSURE, i] + out[b, FRICTION, i]
        if bad < 0 and not _finite(out, b):
            bad = b
    return bad
