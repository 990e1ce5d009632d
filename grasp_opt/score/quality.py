"""Analytic grasp quality in the grasp wrench space: the force-closure test and the Ferrari-Canny epsilon.

From point contacts with Coulomb friction on an object (positions in the world frame, m; inward normals,
unit, pointing from the hand into the object; friction coefficient ``mu``), each friction cone is linearised
by ``n_edges`` edges inscribed in it (conservative), of unit normal component:
``f_ij = n_i + mu (cos phi_j t1_i + sin phi_j t2_i)``. Each edge gives a primitive wrench
``w_ij = [f_ij, (p_i - c) x f_ij / L]`` (6-D): ``c`` is the torque reference point (the object's centre of
mass where it is known) and ``L`` the characteristic length (m) that makes torques commensurate with forces.

- **Force closure** (:func:`force_closure`): the primitive wrenches positively span R^6. That holds exactly
  when they have rank 6 and some strictly positive combination of them is zero; the linear program
  ``max t  s.t.  W lam = 0, sum(lam) = 1, lam >= t`` (cvxpy: Clarabel, HiGHS where Clarabel fails) has
  ``t > 0`` then (above ``FC_TOL``, since an interior-point solution is accurate to about 1e-8).
- **Ferrari-Canny epsilon** (:func:`ferrari_canny_epsilon`, the L1 metric of Ferrari & Canny 1992): the radius
  of the largest ball about the origin inside the convex hull of the primitive wrenches (contact normal
  forces summing to at most 1); 0 without force closure. The hull's facets come from Qhull; ``signed``
  quality (:func:`grasp_wrench_quality`) also says how far outside the hull the origin is (the distance from the
  origin to the hull, a QP in cvxpy with Clarabel), so that grasps without closure still rank.

The cone edges turn with each contact's tangent basis, so epsilon is exact under translation and only
approximately (to the linearisation, a few per cent with 8 edges) invariant under rotation.
Two point contacts never reach force closure (nothing resists a torque about the line through them); a
finger pad pressed flat gives several contacts (MuJoCo reports up to four per pad) and does. Torsional
(soft-finger) friction is not modelled.
"""

from __future__ import annotations

import warnings
from dataclasses import asdict, dataclass

import numpy as np
from scipy.spatial import ConvexHull, QhullError

from grasp_opt.errors import PlannerInputError

__all__ = [
    "ForceClosure",
    "WrenchQuality",
    "ferrari_canny_epsilon",
    "force_closure",
    "grasp_wrench_quality",
    "primitive_wrenches",
]

RANK_TOL = 1e-9
FC_TOL = 1e-7  # the LP margin t above which the wrenches count as positively spanning


def _tangents(n: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Two unit vectors orthogonal to each row of ``n`` ``(m, 3)`` and to each other."""
    a = np.where(np.abs(n[:, [0]]) < 0.9, np.array([[1.0, 0, 0]]), np.array([[0, 1.0, 0]]))
    t1 = np.cross(n, a)
    t1 /= np.linalg.norm(t1, axis=1, keepdims=True)
    return t1, np.cross(n, t1)


def primitive_wrenches(
    positions,
    normals,
    mu: float,
    n_edges: int = 8,
    reference_point=None,
    torque_length: float | None = None,
) -> np.ndarray:
    """The primitive wrenches ``(6, m * n_edges)`` of contacts at ``positions`` ``(m, 3)`` (world, m) with inward
    ``normals`` ``(m, 3)`` (normalised here) and friction ``mu``. ``reference_point`` (world, m): the torque
    reference, default the contacts' centroid; ``torque_length`` (m): default the largest contact distance from
    it (1 m when that is 0)."""
    p = np.asarray(positions, dtype=np.float64).reshape(-1, 3)
    n = np.asarray(normals, dtype=np.float64).reshape(-1, 3)
    if len(p) == 0 or n.shape != p.shape:
        raise PlannerInputError(f"positions and normals must be (m >= 1, 3) alike; got {p.shape} and {n.shape}")
    if not (np.all(np.isfinite(p)) and np.all(np.isfinite(n))):
        raise PlannerInputError("contact positions or normals hold NaN or inf")
    norms = np.linalg.norm(n, axis=1)
    if np.any(norms < 1e-9):
        raise PlannerInputError("a contact normal has zero length")
    if not (np.isfinite(mu) and mu >= 0):
        raise PlannerInputError(f"friction coefficient mu must be finite and >= 0; got {mu}")
    if int(n_edges) < 3:
        raise PlannerInputError(f"n_edges must be at least 3 to linearise a friction cone; got {n_edges}")
    n = n / norms[:, None]
    c = p.mean(axis=0) if reference_point is None else np.asarray(reference_point, dtype=np.float64).reshape(3)
    r = p - c
    if torque_length is None:
        torque_length = float(np.max(np.linalg.norm(r, axis=1))) or 1.0
    if not (np.isfinite(torque_length) and torque_length > 0):
        raise PlannerInputError(f"torque_length must be a positive length in metres; got {torque_length}")
    t1, t2 = _tangents(n)
    phi = 2 * np.pi * np.arange(int(n_edges)) / int(n_edges)
    f = n[:, None, :] + mu * (np.cos(phi)[None, :, None] * t1[:, None, :] + np.sin(phi)[None, :, None] * t2[:, None, :])
    tau = np.cross(np.broadcast_to(r[:, None, :], f.shape), f) / torque_length
    return np.concatenate([f, tau], axis=2).reshape(-1, 6).T


@dataclass(frozen=True)
class ForceClosure:
    """The force-closure test: ``is_force_closure``; ``margin`` the LP's ``t`` (the smallest weight of the best
    strictly positive zero combination; 0 or less without closure; NaN when the LP is infeasible or not
    solved because the rank is below 6); ``rank`` of the primitive wrenches; ``solver_status`` cvxpy's status
    (or ``"rank < 6"``)."""

    is_force_closure: bool
    margin: float
    rank: int
    solver_status: str


def _solve(prob, solvers: tuple[str, ...], what: str) -> str:
    """Solve ``prob`` with the first of ``solvers`` that does not fail; the solver used."""
    import cvxpy as cp

    errors = []
    for name in solvers:
        try:
            with warnings.catch_warnings():  # "solution may be inaccurate": the status says so
                warnings.simplefilter("ignore", UserWarning)
                prob.solve(solver=name)
        except cp.error.SolverError as e:
            errors.append(f"{name}: {e}")
            continue
        if prob.status in (cp.OPTIMAL, cp.OPTIMAL_INACCURATE, cp.INFEASIBLE, cp.UNBOUNDED):
            return name
        errors.append(f"{name}: status {prob.status}")
    raise PlannerInputError(f"every cvxpy solver failed on the {what}: {'; '.join(errors)}")


SOLVERS = ("CLARABEL", "HIGHS", "SCS")  # Clarabel first (quiet); HiGHS where Clarabel's interior point fails


def force_closure(W: np.ndarray, solvers: tuple[str, ...] = SOLVERS) -> ForceClosure:
    """The LP test of the module text on primitive wrenches ``W`` ``(6, k)``."""
    import cvxpy as cp

    W = np.asarray(W, dtype=np.float64)
    rank = int(np.linalg.matrix_rank(W, tol=RANK_TOL * max(1.0, float(np.abs(W).max(initial=0.0)))))
    if rank < 6:  # the wrenches span a subspace: no closure, whatever the LP says
        return ForceClosure(False, float("nan"), rank, "rank < 6")
    k = W.shape[1]
    lam = cp.Variable(k)
    t = cp.Variable()
    prob = cp.Problem(cp.Maximize(t), [W @ lam == 0, cp.sum(lam) == 1, lam >= t])
    _solve(prob, solvers, "force-closure LP")
    margin = float(t.value) if t.value is not None else float("nan")
    ok = rank == 6 and prob.status in (cp.OPTIMAL, cp.OPTIMAL_INACCURATE) and margin > FC_TOL
    return ForceClosure(bool(ok), margin, rank, str(prob.status))


def ferrari_canny_epsilon(W: np.ndarray) -> float:
    """The radius of the largest origin-centred ball in the convex hull of ``W``'s columns (6-D); 0 when the
    origin is not strictly inside (no force closure) or the hull is flat (rank < 6)."""
    W = np.asarray(W, dtype=np.float64)
    if np.linalg.matrix_rank(W, tol=RANK_TOL * max(1.0, float(np.abs(W).max(initial=0.0)))) < 6:
        return 0.0
    try:
        hull = ConvexHull(W.T)
    except QhullError:
        return 0.0
    # facets: normal . x + offset <= 0 inside, unit normals; the origin's distance to facet k is -offset_k
    return max(0.0, float(np.min(-hull.equations[:, -1])))


def _hull_distance(W: np.ndarray, solvers: tuple[str, ...] = ("CLARABEL", "SCS")) -> float:
    """Distance (>= 0) from the origin to the convex hull of ``W``'s columns (a QP)."""
    import cvxpy as cp

    lam = cp.Variable(W.shape[1])
    prob = cp.Problem(cp.Minimize(cp.sum_squares(W @ lam)), [cp.sum(lam) == 1, lam >= 0])
    _solve(prob, solvers, "distance QP")
    if lam.value is None:
        return float("nan")
    return float(np.linalg.norm(W @ lam.value))


@dataclass(frozen=True)
class WrenchQuality:
    """The grasp-wrench-space measures of one set of contacts.

    ``n_contacts``; ``force_closure`` and ``fc_margin`` (:class:`ForceClosure`); ``epsilon`` (Ferrari-Canny,
    >= 0, 0 without closure); ``signed_epsilon``: ``epsilon`` with closure, else minus the distance from the
    origin to the hull (a ranking over grasps without closure too); ``rank`` of the primitive wrenches;
    ``torque_length`` (m) used.
    """

    n_contacts: int
    force_closure: bool
    fc_margin: float
    epsilon: float
    signed_epsilon: float
    rank: int
    torque_length: float

    def as_dict(self) -> dict:
        return asdict(self)


def grasp_wrench_quality(
    positions,
    normals,
    mu: float,
    n_edges: int = 8,
    reference_point=None,
    torque_length: float | None = None,
) -> WrenchQuality:
    """Force closure, epsilon and the signed epsilon of contacts (see :func:`primitive_wrenches` for the
    arguments). No contact at all gives ``force_closure=False``, ``epsilon=0``, ``signed_epsilon=-inf``."""
    p = np.asarray(positions, dtype=np.float64).reshape(-1, 3)
    if len(p) == 0:
        L = float("nan") if torque_length is None else float(torque_length)
        return WrenchQuality(0, False, float("nan"), 0.0, float("-inf"), 0, L)
    c = p.mean(axis=0) if reference_point is None else np.asarray(reference_point, dtype=np.float64).reshape(3)
    if torque_length is None:
        torque_length = float(np.max(np.linalg.norm(p - c, axis=1))) or 1.0
    W = primitive_wrenches(p, normals, mu, n_edges, c, torque_length)
    fc = force_closure(W)
    eps = ferrari_canny_epsilon(W) if fc.is_force_closure else 0.0
    signed = eps if fc.is_force_closure else -_hull_distance(W)
    return WrenchQuality(len(p), fc.is_force_closure, fc.margin, eps, signed, fc.rank, float(torque_length))
