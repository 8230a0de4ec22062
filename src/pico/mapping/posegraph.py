"""A 2D pose graph: keyframe poses (x, y, heading) and relative-pose edges, optimised by Levenberg-Marquardt.

Pure numpy, no IO, no clock (docs/mapping.md, "Loop closure"). An edge says
where node ``j`` lies in node ``i``'s frame, with an information matrix
(1/m^2, 1/rad^2). Sequential edges (the estimate's own travel between
keyframes) are taken as they are; loop edges (a scan matched against old
keyframes) go through a Cauchy kernel, so one that does not fit weighs
little, and ``optimise`` reports each edge's chi^2 after so that a caller
can drop one that still does not fit and solve again. Node 0 is held fixed:
the map frame is the start pose.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pico.types import FloatArray

IntArray = np.ndarray[tuple[int], np.dtype[np.intp]]
BoolArray = np.ndarray[tuple[int], np.dtype[np.bool_]]


@dataclass(frozen=True, slots=True, eq=False)
class Edges:
    """E edges, as arrays: node i, node j, j in i's frame (x, y, a), information (3 x 3), robust or not."""

    i: IntArray
    j: IntArray
    measured: FloatArray  # (E, 3)
    information: FloatArray  # (E, 3, 3)
    robust: BoolArray  # (E,) loop edges: Cauchy-weighted


def wrap(a: FloatArray) -> FloatArray:
    out: FloatArray = (a + np.pi) % (2.0 * np.pi) - np.pi
    return out


def relative(a: FloatArray, b: FloatArray) -> FloatArray:
    """Pose(s) ``b`` in the frame of pose(s) ``a``, (..., 3) each."""
    c, s = np.cos(a[..., 2]), np.sin(a[..., 2])
    dx, dy = b[..., 0] - a[..., 0], b[..., 1] - a[..., 1]
    out: FloatArray = np.stack((c * dx + s * dy, -s * dx + c * dy, wrap(b[..., 2] - a[..., 2])), axis=-1)
    return out


def compose(a: FloatArray, b: FloatArray) -> FloatArray:
    """Pose(s) ``b`` given in the frame of ``a``, in ``a``'s parent frame."""
    c, s = np.cos(a[..., 2]), np.sin(a[..., 2])
    out: FloatArray = np.stack(
        (
            a[..., 0] + c * b[..., 0] - s * b[..., 1],
            a[..., 1] + s * b[..., 0] + c * b[..., 1],
            wrap(a[..., 2] + b[..., 2]),
        ),
        axis=-1,
    )
    return out


def residuals(poses: FloatArray, edges: Edges) -> FloatArray:
    """(E, 3): each edge's predicted relative pose minus its measurement (heading wrapped)."""
    r = relative(poses[edges.i], poses[edges.j]) - edges.measured
    r[:, 2] = wrap(r[:, 2])
    return r


def chi2(poses: FloatArray, edges: Edges) -> FloatArray:
    """(E,): each edge's squared Mahalanobis residual."""
    r = residuals(poses, edges)
    out: FloatArray = np.einsum("ea,eab,eb->e", r, edges.information, r)
    return out


def _weights(c2: FloatArray, edges: Edges, kernel: float) -> FloatArray:
    """Cauchy weights for the robust edges (1 for the others): an edge k^2 in chi^2 off weighs half."""
    w: FloatArray = np.where(edges.robust, 1.0 / (1.0 + c2 / kernel**2), 1.0)
    return w


def _cost(poses: FloatArray, edges: Edges, kernel: float) -> float:
    c2 = chi2(poses, edges)
    rho = np.where(edges.robust, kernel**2 * np.log1p(c2 / kernel**2), c2)
    return float(rho.sum())


def optimise(
    poses: FloatArray, edges: Edges, *, iterations: int, kernel: float
) -> tuple[FloatArray, FloatArray]:
    """The poses (N, 3) that best fit the edges, node 0 fixed; and each edge's chi^2 at them.

    Gauss-Newton with a Levenberg damping that grows when a step raises the cost
    (iteratively reweighted for the Cauchy kernel). The normal equations are
    dense, 3N x 3N: a few hundred keyframes solve in milliseconds.
    """
    x = poses.astype(np.float64, copy=True)
    n = len(x)
    if n < 2 or len(edges.i) == 0:
        return x, chi2(x, edges)
    lam = 1e-4
    cost = _cost(x, edges, kernel)
    for _ in range(iterations):
        step = _step(x, edges, kernel, lam)
        trial = x.copy()
        trial[1:] += step.reshape(-1, 3)
        trial[:, 2] = wrap(trial[:, 2])
        trial_cost = _cost(trial, edges, kernel)
        if trial_cost < cost:
            x, lam = trial, max(lam * 0.3, 1e-9)
            done = cost - trial_cost < 1e-9 * (1.0 + cost)
            cost = trial_cost
            if done:
                break
        else:
            lam *= 10.0
    return x, chi2(x, edges)


def _step(x: FloatArray, edges: Edges, kernel: float, lam: float) -> FloatArray:
    """One damped Gauss-Newton step for nodes 1..N-1."""
    pi, pj = x[edges.i], x[edges.j]
    c, s = np.cos(pi[:, 2]), np.sin(pi[:, 2])
    dx, dy = pj[:, 0] - pi[:, 0], pj[:, 1] - pi[:, 1]
    e = len(edges.i)
    a = np.zeros((e, 3, 3))  # d residual / d node i
    b = np.zeros((e, 3, 3))  # d residual / d node j
    a[:, 0, 0], a[:, 0, 1], a[:, 0, 2] = -c, -s, -s * dx + c * dy
    a[:, 1, 0], a[:, 1, 1], a[:, 1, 2] = s, -c, -c * dx - s * dy
    a[:, 2, 2] = -1.0
    b[:, 0, 0], b[:, 0, 1] = c, s
    b[:, 1, 0], b[:, 1, 1] = -s, c
    b[:, 2, 2] = 1.0
    r = residuals(x, edges)
    w = _weights(np.einsum("ea,eab,eb->e", r, edges.information, r), edges, kernel)
    omega = edges.information * w[:, None, None]
    n = len(x)
    h = np.zeros((3 * n, 3 * n))
    g = np.zeros(3 * n)
    blocks = ((edges.i, a), (edges.j, b))
    rows = np.arange(3)
    for k, (nk, jk) in enumerate(blocks):
        jt_omega = np.einsum("eba,ebc->eac", jk, omega)
        np.add.at(g, (3 * nk[:, None] + rows).reshape(-1), np.einsum("eac,ec->ea", jt_omega, r).reshape(-1))
        for nl, jl in blocks[k:]:
            blk = np.einsum("eac,ecd->ead", jt_omega, jl)
            ri = (3 * nk[:, None, None] + rows[None, :, None]).repeat(3, axis=2)
            ci = (3 * nl[:, None, None] + rows[None, None, :]).repeat(3, axis=1)
            np.add.at(h, (ri.reshape(-1), ci.reshape(-1)), blk.reshape(-1))
            if nl is not nk:
                np.add.at(h, (ci.reshape(-1), ri.reshape(-1)), blk.reshape(-1))
    h, g = h[3:, 3:], g[3:]  # node 0 fixed
    h[np.diag_indices_from(h)] += lam * (np.diag(h) + 1.0)
    out: FloatArray = np.asarray(np.linalg.solve(h, -g), np.float64)
    return out
