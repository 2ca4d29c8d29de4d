r"""What a nonlinear-spring design needs of one trajectory and one set of breakpoints, computed once.

With the piecewise-linear spring of eq. 10, sample :math:`i` sees the compliance of the
segment :math:`s(i)` that holds its load torque. Everything the segment structure fixes,
whatever the actuator and the limits, is computed here once per (trajectory, breakpoints)
and cached on the (immutable) trajectory:

* the segment of each sample and the samples grouped by segment (for per-segment
  reductions such as the compliance box of the per-sample limits);
* the per-segment Gram matrices :math:`G_s = \sum_{i\in s} X_iX_i^T` of the five load
  channels :math:`X` (:data:`seadesign.affine.CHANNELS`): eq. 9's smooth part of segment
  :math:`s` is a quadratic form of :math:`G_s` for any actuator (the same map as the
  linear spring's, :mod:`seadesign.design.linear`), so the per-segment coefficients of a
  new actuator or gear ratio are one small matrix product;
* the kinks :math:`z = \dot q_l/\dot\tau_l` in (segment, z) order with unit weights
  :math:`|\dot\tau_l|` (the Coulomb term's);
* the elongation rows at the smallest and largest torque (eq. 10 integrated).

A design loop over actuators, gear ratios or limits on one trajectory pays for this once.
"""

from __future__ import annotations

import numpy as np

from .._cache import cached_on
from ..springs import _elongation_matrix, _segment_index

__all__ = ["Segmentation", "segmentation"]

#: At most this many breakpoint sets are kept per trajectory (the oldest is dropped).
_KEEP = 8
_PAIRS = np.triu_indices(5)  # the Gram matrix is symmetric: its distinct entries, and where each full entry is
_FULL = np.array([[np.flatnonzero((_PAIRS[0] == min(k, q)) & (_PAIRS[1] == max(k, q)))[0] for q in range(5)]
                  for k in range(5)]).ravel()


class Segmentation:
    """The segment structure of one trajectory for one set of breakpoints (see the module docstring).

    Attributes
    ----------
    m : int
        Number of segments.
    segment : ndarray of int, shape (n,)
        Segment of each sample, ``0 … m-1`` (the outer segments extend to ±inf).
    order : ndarray of int, shape (n,)
        The samples grouped by segment (stable: in time order within a segment).
    count : ndarray of int, shape (m,)
        Samples per segment.
    full : ndarray of bool, shape (m,)
        Segments that hold a sample.
    starts : ndarray of int
        Start of each non-empty segment's run in ``order`` (for ``ufunc.reduceat``).
    channels : ndarray, shape (5, n)
        The load channels (:data:`seadesign.affine.CHANNELS`) of the samples in ``order``.
    gram : ndarray, shape (m, 25)
        Per-segment Gram matrix of the load channels, flattened row-major [product of the channels' units].
    kink_z, kink_abs_rate : ndarray
        Kinks [rad/(N·m)] in (segment, z) order and their :math:`|\\dot\\tau_l|` [N·m/s].
    kink_segment : ndarray of int
        Segment of each kink (non-decreasing).
    elongation_rows : ndarray, shape (2, m)
        Elongation per unit compliance of each segment at the smallest and the largest torque [N·m].
    """

    def __init__(self, traj, breakpoints: np.ndarray):
        from .linear import trajectory_sums

        self.m = m = breakpoints.size - 1
        tau = traj.torque_nm
        self.segment = seg = _segment_index(tau, breakpoints)
        small = np.int16 if m < 2**15 else np.intp  # a stable radix sort for 16-bit keys
        self.order = np.argsort(seg.astype(small), kind="stable")
        self.count = cnt = np.bincount(seg, minlength=m)
        self.full = cnt > 0
        self.starts = (np.cumsum(cnt) - cnt)[self.full]
        S = trajectory_sums(traj)
        self.channels = Xs = S.X.take(self.order, axis=1)
        prod = np.empty((_PAIRS[0].size, tau.size))  # the 15 distinct products X_k X_l (k <= l) ...
        i = 0
        for k in range(5):
            np.multiply(Xs[k], Xs[k:], out=prod[i:i + 5 - k])
            i += 5 - k
        upper = np.zeros((m, _PAIRS[0].size))  # ... summed per segment
        upper[self.full] = np.add.reduceat(prod, self.starts, axis=1).T
        self.gram = upper[:, _FULL]
        kseg = seg[S.z_order]
        korder = np.argsort(kseg.astype(small), kind="stable")  # (segment, z): z is already increasing
        self.kink_segment = kseg[korder]
        self.kink_z = S.zs[korder]
        self.kink_abs_rate = S.abs_td[korder]
        self.elongation_rows = _elongation_matrix(np.array([tau.min(), tau.max()]), breakpoints)
        for a in (self.channels, self.segment, self.order, self.count, self.full, self.starts, self.gram, self.kink_segment,
                  self.kink_z, self.kink_abs_rate, self.elongation_rows):
            a.flags.writeable = False  # shared by every design on this trajectory
        self.cache = {}  # the solvers' own derived data (e.g. the kinks' cumulative sums)

    def reduce(self, ufunc, values: np.ndarray, empty: float) -> np.ndarray:
        """Per-segment ``ufunc.reduce`` of per-sample ``values``; ``empty`` for a segment without samples.

        Parameters
        ----------
        ufunc : numpy.ufunc
            E.g. ``numpy.maximum``.
        values : ndarray, shape (n,) or (n, K)
            One value (or a row of ``K``, e.g. one per gear ratio) per sample.
        empty : float
            The result for an empty segment.

        Returns
        -------
        ndarray, shape (m,) or (m, K)
        """
        out = np.full((self.m,) + values.shape[1:], empty)
        if self.starts.size:
            out[self.full] = ufunc.reduceat(values[self.order], self.starts, axis=0)
        return out


def segmentation(traj, breakpoints: np.ndarray) -> Segmentation:
    """The :class:`Segmentation` of ``traj`` for ``breakpoints`` [N·m], cached on the trajectory.

    Parameters
    ----------
    traj : LoadTrajectory
        A validated trajectory.
    breakpoints : ndarray, shape (m + 1,)
        Checked, increasing breakpoints [N·m].
    """
    key = breakpoints.tobytes()
    store = cached_on(traj, "_segmentations", dict)
    seg = store.get(key)
    if seg is None:
        if len(store) >= _KEEP:
            store.pop(next(iter(store)))
        seg = store[key] = Segmentation(traj, breakpoints)
    return seg
