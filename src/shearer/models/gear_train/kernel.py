"""Compiled mesh law of the gear models: the time-varying part of every mesh (004 Eq.
(36)-(38), (106)-(112)) as the force and nonlinear functions of
:class:`~shearer.solvers.SecondOrderSystem`.

The mesh force is ``F = k(t) (delta - e(t)) + c (delta' - e'(t))`` with ``delta = a . q``
(:mod:`.spur_mesh`). The mean ``k_av delta + c delta'`` is in K and C (assembled from the
element list), and with ``dk(t) = k_av sum_l a_l cos(l x) + b_l sin(l x)``, ``x = 2 pi (f t -
gamma)``, the rest is split about the static mesh deflection delta_0 (under the mean
loads) into

* a load (:func:`mesh_force`, after the drum and motor loads of
  :func:`shearer.solvers.forcing.table_force`): ``F -= [dk (delta_0 - e) - k_av e - c e'] a``,
  the parametric excitation of the static load plus the transmission error, which does
  not depend on the state;
* a nonlinear force (:func:`mesh_nonlinear`): ``f += dk (delta - delta_0) a`` with the
  tangent ``Kt += dk a a^T``, the parametric stiffness acting on the dynamic deflection.

The two sum to the mesh law exactly. docs/solvers.md ("Strategy measured") chose the
mean in K and the variation in the nonlinear function for a smooth Fourier mesh; moving
its state-independent part into F(t) leaves the chord iteration (factorised mean matrix)
only the small dynamic term to converge, which halved the iterations per step of the
MG500 train (benchmarks/gear_train.py). ``cos(l x)``, ``sin(l x)`` come from one cosine and
sine of ``2 pi f t`` per mesh frequency (meshes of a stage share it; rows are in stage
order) by the angle-addition rules, with ``cos(2 pi gamma)``, ``sin(2 pi gamma)`` stored.

Parameter blocks (:mod:`shearer.solvers.params`): slot ``FORCE`` the load table, slot
``NONLINEAR`` ``[n_mesh, H, rows]``, one row per mesh of :data:`MESH` then ``a_1..a_H,
b_1..b_H, k_1..k_H, p_1..p_H`` (stiffness and error harmonics, zero-padded to H); slot
``MODEL0`` the meshes' coefficient vectors as CSR ``[nnz, index..., coef...]`` (row m from
``ptr0`` to ``ptr1``; the table of :func:`shearer.models.elements.gap_table`).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ...solvers.forcing import table_force
from ...solvers.params import Slot, block_offset, record
from ...solvers.signatures import FORCE_SIG, NO_REFCOUNT, NONLINEAR_SIG
from .contact import contact_correction, contact_force

MESH = record("MESH", "ptr0 ptr1 k c w cg sg te0 d0 cl bl")
MESH_WIDTH = len(MESH)
HEAD = 3  # n_mesh, H, tangents (0: the solver reads none, Kt and Ct left alone)


def pack_meshes(meshes, table, d0=None, tangents: bool = True
                ) -> tuple[np.ndarray, np.ndarray]:
    """(NONLINEAR block, MODEL0 block) of ``meshes`` (:class:`.spur_mesh.MeshLaw`, in the
    order of ``table``, the :class:`~shearer.models.elements.GapTable` of their gaps);
    ``d0`` the static mesh deflections (default 0); ``tangents`` False for an explicit
    integrator, which never reads them (their accumulation was 30 % of a gear-train RK4
    step)."""
    H = max([m.harmonics for m in meshes] or [0])
    d0 = np.zeros(len(meshes)) if d0 is None else np.asarray(d0, dtype=float)
    rows = []
    for g, m in enumerate(meshes):
        ph = 2.0 * math.pi * m.phase
        row = [float(table.ptr[g]), float(table.ptr[g + 1]), m.k_mean, m.damping,
               2.0 * math.pi * m.frequency, math.cos(ph), math.sin(ph), m.te_mean,
               float(d0[g]), 1.0 if m.contact_loss else 0.0,
               -1.0 if m.backlash is None else float(m.backlash)]
        for seq in (m.a, m.b, m.te_cos, m.te_sin):
            row.extend(float(x) for x in list(seq) + [0.0] * (H - len(seq)))
        rows.append(row)
    tan = 1.0 if tangents else 0.0
    body = np.concatenate([[float(len(meshes)), float(H), tan],
                           np.asarray(rows, dtype=float).ravel()]) if rows else np.array(
        [0.0, 0.0, tan])
    nnz = table.index.size
    csr = np.concatenate([[float(nnz)], table.index.astype(float), table.coef])
    return body, csr


@njit(cache=True, **NO_REFCOUNT)
def _mesh_harmonics(p, b, H, cw, sw):  # pragma: no cover - compiled
    """``(sum of the stiffness harmonics / k_m, e, e')`` of the mesh row at ``b`` from the
    cosine and sine of its ``w t`` (004 Eq. (106)-(107), (112); angle addition for the
    phase and the harmonics): one loop for the split (:func:`mesh_force`,
    :func:`mesh_nonlinear`) and the explicit (:func:`mesh_explicit`) laws."""
    w = p[b + MESH.w]
    cg = p[b + MESH.cg]
    sg = p[b + MESH.sg]
    c1 = cw * cg + sw * sg  # cos(w t - 2 pi gamma)
    n1 = sw * cg - cw * sg
    cl = c1
    sl = n1
    rel = 0.0
    e = p[b + MESH.te0]
    ed = 0.0
    ha = b + MESH_WIDTH
    for l in range(H):
        kl = p[ha + 2 * H + l]
        pl = p[ha + 3 * H + l]
        rel += p[ha + l] * cl + p[ha + H + l] * sl
        e += kl * cl + pl * sl
        ed += (l + 1) * w * (pl * cl - kl * sl)
        cn = cl * c1 - sl * n1
        sl = sl * c1 + cl * n1
        cl = cn
    return rel, e, ed


@njit(NONLINEAR_SIG, cache=True, **NO_REFCOUNT)
def mesh_nonlinear(t, q, v, p, f, Kt, Ct):  # pragma: no cover - compiled
    """``f += dk(t) (a . q - delta_0) a``, ``Kt += dk a a^T`` for every mesh; with
    contact loss also the correction of :func:`.contact.contact_correction`."""
    o = block_offset(p, Slot.NONLINEAR)
    if o < 0:
        return 0
    nm = int(p[o])
    H = int(p[o + 1])
    tangents = p[o + 2] != 0.0
    width = MESH_WIDTH + 4 * H
    oc = block_offset(p, Slot.MODEL0)
    nnz = int(p[oc])
    oi = oc + 1
    ov = oc + 1 + nnz
    active = 0
    w_prev = -1.0
    cw = 1.0
    sw = 0.0
    for m in range(nm):
        b = o + HEAD + m * width
        w = p[b + MESH.w]
        if w != w_prev:
            cw = math.cos(w * t)
            sw = math.sin(w * t)
            w_prev = w
        rel, e, ed = _mesh_harmonics(p, b, H, cw, sw)
        dk = p[b + MESH.k] * rel
        s0 = int(p[b + MESH.ptr0])
        s1 = int(p[b + MESH.ptr1])
        if dk != 0.0:
            active = 1
            d = -p[b + MESH.d0]
            for r in range(s0, s1):
                d += p[ov + r] * q[int(p[oi + r])]
            g = dk * d
            for r in range(s0, s1):
                ir = int(p[oi + r])
                f[ir] += p[ov + r] * g
                if tangents:
                    ar = dk * p[ov + r]
                    for s in range(s0, s1):
                        Kt[ir, int(p[oi + s])] += ar * p[ov + s]
        if p[b + MESH.cl] != 0.0:
            d = -e
            dd = -ed
            for r in range(s0, s1):
                d += p[ov + r] * q[int(p[oi + r])]
                dd += p[ov + r] * v[int(p[oi + r])]
            g, gk, gc = contact_correction(p[b + MESH.k] + dk, p[b + MESH.c], d, dd,
                                           p[b + MESH.bl])
            if g != 0.0 or gk != 0.0:
                active = 1
                for r in range(s0, s1):
                    ir = int(p[oi + r])
                    f[ir] += p[ov + r] * g
                    if not tangents:
                        continue
                    for s in range(s0, s1):
                        Kt[ir, int(p[oi + s])] += gk * p[ov + r] * p[ov + s]
                        Ct[ir, int(p[oi + s])] += gc * p[ov + r] * p[ov + s]
    return active


@njit(FORCE_SIG, cache=True, **NO_REFCOUNT)
def mesh_force(t, p, F):  # pragma: no cover - compiled
    """The load table (motor, drum) and ``-[dk (delta_0 - e) - k e - c e'] a`` of every
    mesh."""
    table_force(t, p, F)
    o = block_offset(p, Slot.NONLINEAR)
    if o < 0:
        return
    nm = int(p[o])
    H = int(p[o + 1])
    width = MESH_WIDTH + 4 * H
    oc = block_offset(p, Slot.MODEL0)
    nnz = int(p[oc])
    oi = oc + 1
    ov = oc + 1 + nnz
    w_prev = -1.0
    cw = 1.0
    sw = 0.0
    for m in range(nm):
        b = o + HEAD + m * width
        k = p[b + MESH.k]
        w = p[b + MESH.w]
        if w != w_prev:
            cw = math.cos(w * t)
            sw = math.sin(w * t)
            w_prev = w
        rel, e, ed = _mesh_harmonics(p, b, H, cw, sw)
        g = k * rel * (p[b + MESH.d0] - e) - k * e - p[b + MESH.c] * ed
        if g == 0.0:
            continue
        for r in range(int(p[b + MESH.ptr0]), int(p[b + MESH.ptr1])):
            F[int(p[oi + r])] -= p[ov + r] * g


def stage_cache(n_mesh: int) -> np.ndarray:
    """MODEL1 block of :func:`mesh_explicit`: ``[t, (k(t), e, e') per mesh]``, t NaN (no
    stage time cached yet)."""
    out = np.zeros(1 + 3 * n_mesh)
    out[0] = np.nan
    return out


@njit(cache=True, **NO_REFCOUNT)
def _mesh_state(p, b, H, cw, sw):  # pragma: no cover - compiled
    """``(k(t), e, e')`` of the mesh row at ``b`` from the cosine and sine of its ``w t``
    (004 Eq. (106)-(107), (112))."""
    rel, e, ed = _mesh_harmonics(p, b, H, cw, sw)
    return p[b + MESH.k] * (1.0 + rel), e, ed


@njit(NONLINEAR_SIG, cache=True, **NO_REFCOUNT)
def mesh_explicit(t, q, v, p, f, Kt, Ct):  # pragma: no cover - compiled
    """The whole mesh law of every mesh, ``f += [k(t) (a . q - e) + c (a . q' - e')] a``
    (004 Eq. (36)-(38), (106)-(112); with contact loss the force of
    :func:`.contact.contact_correction` added), for the explicit system of
    :meth:`.assembly.GearSystem.system`, whose K and C hold no mesh: 6 coefficients per
    mesh instead of the 36 entries of its mean spring and damper in K and C. Reads the
    blocks of :func:`pack_meshes` (``delta_0`` unused); tangents never written.

    ``k(t), e, e'`` depend on t only: they are kept in the MODEL1 block
    (:func:`stage_cache`) with their t and reused while t is the same (RK4's second and
    third stages share the midpoint), so the trigonometry and the harmonics run once per
    stage time (without the block every call evaluates them). The cache lives in the
    system's parameter vector: one system is not to be integrated from two threads at
    once."""
    o = block_offset(p, Slot.NONLINEAR)
    if o < 0:
        return 0
    nm = int(p[o])
    H = int(p[o + 1])
    width = MESH_WIDTH + 4 * H
    oc = block_offset(p, Slot.MODEL0)
    nnz = int(p[oc])
    oi = oc + 1
    ov = oc + 1 + nnz
    os_ = block_offset(p, Slot.MODEL1)
    cache = os_ >= 0  # without the block: no cache, every call evaluates
    fresh = not cache or p[os_] != t
    w_prev = -1.0
    cw = 1.0
    sw = 0.0
    for m in range(nm):
        b = o + HEAD + m * width
        sm = os_ + 1 + 3 * m
        if fresh:
            w = p[b + MESH.w]
            if w != w_prev:
                cw = math.cos(w * t)
                sw = math.sin(w * t)
                w_prev = w
            k, e, ed = _mesh_state(p, b, H, cw, sw)
            if cache:
                p[sm] = k
                p[sm + 1] = e
                p[sm + 2] = ed
        else:
            k = p[sm]
            e = p[sm + 1]
            ed = p[sm + 2]
        c = p[b + MESH.c]
        s0 = int(p[b + MESH.ptr0])
        s1 = int(p[b + MESH.ptr1])
        d = -e
        dd = -ed
        for r in range(s0, s1):
            j = int(p[oi + r])
            d += p[ov + r] * q[j]
            dd += p[ov + r] * v[j]
        g = k * d + c * dd
        if p[b + MESH.cl] != 0.0:
            g += contact_correction(k, c, d, dd, p[b + MESH.bl])[0]
        for r in range(s0, s1):
            f[int(p[oi + r])] += p[ov + r] * g
    if cache:
        p[os_] = t
    return 1 if nm > 0 else 0


def mesh_force_history(meshes, A: np.ndarray, t, q, v) -> np.ndarray:
    """Total mesh forces (n_mesh, nt), N: ``k(t) (A q - e) + c (A v - e')`` (004 Eq.
    (36)-(38)); ``A`` (n_mesh x n) the dense coefficient matrix."""
    d = q @ A.T
    dv = v @ A.T
    out = np.empty((len(meshes), len(t)))
    for i, m in enumerate(meshes):
        e = m.error(t) if (m.te_cos or m.te_mean) else 0.0
        ed = m.error_rate(t) if m.te_cos else 0.0
        if m.contact_loss:
            out[i] = contact_force(m.stiffness(t), m.damping, d[:, i] - e, dv[:, i] - ed,
                                   m.backlash)
        else:
            out[i] = m.stiffness(t) * (d[:, i] - e) + m.damping * (dv[:, i] - ed)
    return out
