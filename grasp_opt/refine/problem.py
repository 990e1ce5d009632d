"""The refinement NLP of one robot: the learned score of the smooth features as the objective of an IK problem.

    min_theta  softplus(-(beta . psi~(theta) + beta_0)) + w ||theta - theta_seed||^2          (= -log sigma + w ..)
    s.t.       joint limits (and at most ``step_rad`` from the seed; hand dofs in their pre-shape ranges),
               ||c(theta) - c_seed|| <= reach                   the hand centre stays on the target,
               fingertips >= support - tol, c_z >= support + tol   (the sampler's support test),
               soft-min gap(fingertips and c, fine points) <= max_finger_gap,
               soft-min_j ||s_k(theta) - p_j|| - r_k >= margin  for every non-finger link sphere k,
               s_k,z - r_k >= support + margin                   the links above the table.

log P(y=1 | theta, I) is held at the seed's value (the centre moves at most ``reach``); the exact image term
is evaluated at the refined centre afterwards. The hand frame, finger directions, fingertips and link spheres
come from the CasADi transcription of the Pinocchio model in the robot's base frame, placed by a parameter, so
one problem serves every placement. Everything that changes per solve is a parameter (seed, neighbourhood,
base, support, model weights, temperature), so :func:`refinement_problem` builds the IPOPT solver once per
(robot, sizes) and caches it; a solve is then one call.

Link spheres (:func:`link_spheres`): the non-finger collision geometries within ``LINK_RANGE_M`` of the hand
centre at the home configuration (palm, wrist, forearm), each covered by spheres along its axis: a sphere
itself, a capsule's segment, a cylinder's axis (its radius), a box's longest axis (the larger of the other two
half sides). They approximate the geometry; the exact coal check afterwards decides.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import casadi as ca
import coal
import numpy as np

from grasp_opt.refine.neighbourhood import Neighbourhood, NeighbourhoodSizes
from grasp_opt.score.features import FAMILIES, HandGeometry, SmoothContext, feature_names, smooth_features
from grasp_opt.score.features.family import soft_min
from kinematics.casadi_fk import casadi_kinematics

__all__ = [
    "LinkSphere",
    "RefineOptions",
    "RefineOutcome",
    "RefinementProblem",
    "link_spheres",
    "refinement_problem",
    "smooth_feature_function",
]

LINK_RANGE_M = 0.25
TAU_CLEAR_M = 0.001  # soft-min width of the clearance constraints (its under-estimate is <= tau log N)
TAU_GAP_M = 0.002


@dataclass(frozen=True)
class LinkSphere:
    """A sphere on collision geometry ``geometry`` (index in the robot's geometry model): centre ``offset``
    (3,) in the geometry's frame, ``radius`` (m)."""

    geometry: int
    offset: tuple[float, float, float]
    radius: float


def link_spheres(robot) -> list[LinkSphere]:
    """Spheres covering the non-finger collision geometries near the hand (see the module docstring)."""
    home = robot.placed(np.eye(4))
    poses = home.geometry_poses(home.theta_home)
    c = home.hand_pose(home.theta_home)[:3, 3]
    out = []
    for g, (obj, pose) in enumerate(zip(robot.geom_model.geometryObjects, poses, strict=True)):
        if robot.finger_geometry[g] or np.linalg.norm(pose[:3, 3] - c) > LINK_RANGE_M:
            continue
        s = obj.geometry
        if isinstance(s, coal.Sphere):
            out.append(LinkSphere(g, (0.0, 0.0, 0.0), float(s.radius)))
            continue
        if isinstance(s, coal.Capsule | coal.Cylinder):
            axis, half, r = 2, float(s.halfLength), float(s.radius)
        elif isinstance(s, coal.Box):
            hs = np.asarray(s.halfSide, dtype=float)
            axis = int(np.argmax(hs))
            half, r = float(hs[axis]), float(np.max(np.delete(hs, axis)))
            half = max(half - r, 0.0)
        else:
            continue  # meshes/convex pieces: left to the exact check
        n = max(2, int(np.ceil(2 * half / r)) + 1)
        for z in np.linspace(-half, half, n):
            off = np.zeros(3)
            off[axis] = z
            out.append(LinkSphere(g, tuple(off), r))
    return out


def smooth_feature_function(hand: HandGeometry, n_fine: int, n_coarse: int, n_tips: int, sym=ca.MX) -> ca.Function:
    """psi~ as a CasADi Function of (centre (3), rotation (3, 3), directions (3, J), fingertips (3, K),
    fine (3, Nf), fine_mask (1, Nf), coarse (3, Nc), coarse_mask (1, Nc), base_z, t) -> (F, 1)."""
    J = hand.n_directions
    c, R = sym.sym("c", 3), sym.sym("R", 3, 3)
    D, tips = sym.sym("D", 3, J), sym.sym("tips", 3, n_tips)
    fine, fm = sym.sym("fine", 3, n_fine), sym.sym("fine_mask", 1, n_fine)
    coarse, cm = sym.sym("coarse", 3, n_coarse), sym.sym("coarse_mask", 1, n_coarse)
    base, t = sym.sym("base_z"), sym.sym("t")
    sctx = SmoothContext(hand, c, R, D, tips, fine, fm, coarse, cm, base, t)
    psi = ca.vertcat(*smooth_features(sctx))
    ins = [c, R, D, tips, fine, fm, coarse, cm, base, t]
    names = ["c", "R", "D", "tips", "fine", "fine_mask", "coarse", "coarse_mask", "base_z", "t"]
    return ca.Function("smooth_features", ins, [psi], names, ["psi"])


@dataclass(frozen=True)
class RefineOptions:
    """Solver settings. ``temperature``: the smooth features' t during the solve; ``w_reg``: weight of
    ||theta - theta_seed||^2 (per rad^2, per m^2 for prismatic dofs); ``step_rad``: the box around the seed;
    ``max_iter``: IPOPT's iteration budget for one solve (a count: the same seed refines the same way under any
    load); ``max_wall_s``: a safety net against a hung solve (s), whose status ``Maximum_WallTime_Exceeded``
    keeps the seed."""

    temperature: float = 1.0
    w_reg: float = 0.5
    step_rad: float = 0.35
    max_iter: int = 30
    max_wall_s: float = 10.0
    support_tolerance_m: float = 0.005
    clearance_margin_m: float = 0.005


@dataclass
class RefineOutcome:
    """One solve: the refined theta, IPOPT's status and iterations, the wall time (s), the objective at the
    seed and at the end (smooth, lower is better)."""

    theta: np.ndarray
    status: str
    success: bool
    iterations: int
    time_s: float
    objective_seed: float
    objective: float


class RefinementProblem:
    """The symbolic problem of one robot and sizes, built once (:func:`refinement_problem` caches it)."""

    def __init__(self, robot, sizes: NeighbourhoodSizes, options: RefineOptions):
        t0 = time.perf_counter()
        self.robot_name = robot.name
        self.sizes = sizes.validate()
        self.options = options
        meta = robot.metadata
        self.hand = HandGeometry.from_robot(robot)
        self.spheres = link_spheres(robot)
        base_robot = robot.placed(np.eye(4))
        ck = casadi_kinematics(base_robot)
        dof = robot.dof
        nf, nc, nk = sizes.n_fine, sizes.n_coarse, sizes.n_clear
        K = len(meta.fingertip_frames)
        F = len(feature_names(self.hand.n_directions))
        self.n_features = F
        # the kinematics as one SX function (scalar-heavy: SX is fastest), called from the MX problem, whose
        # point-set terms are matrix operations (MX evaluates each as one vectorised kernel)
        ths = ck.theta
        Pg, Rg = ck.geometries(ths)
        sph = []
        for sp in self.spheres:
            sph.append(Pg[:, sp.geometry] + ca.mtimes(ca.reshape(Rg[:, sp.geometry], 3, 3), ca.DM(sp.offset)))
        fk = ca.Function(
            "refine_fk", [ths],
            [ck.frame_positions[meta.hand_frame], ck.frame_rotations[meta.hand_frame],
             ca.horzcat(*[ca.mtimes(ck.frame_rotations[d.frame], ca.DM(d.axis)) for d in meta.closing_directions]),
             ca.horzcat(*[ck.frame_positions[f] for f in meta.fingertip_frames]),
             ca.horzcat(*sph) if sph else ca.SX.zeros(3, 0)],
        )  # fmt: skip
        th = ca.MX.sym("theta", dof)
        M = ca.MX
        P = {
            "theta_seed": M.sym("theta_seed", dof),
            "c_seed": M.sym("c_seed", 3),
            "Rb": M.sym("Rb", 3, 3),
            "pb": M.sym("pb", 3),
            "fine": M.sym("fine", 3, nf),
            "fine_mask": M.sym("fine_mask", 1, nf),
            "coarse": M.sym("coarse", 3, nc),
            "coarse_mask": M.sym("coarse_mask", 1, nc),
            "clear": M.sym("clear", 3, nk),
            "clear_mask": M.sym("clear_mask", 1, nk),
            "clear_shift": M.sym("clear_shift", max(len(self.spheres), 1)),
            "base_z": M.sym("base_z"),
            "support_z": M.sym("support_z"),
            "has_support": M.sym("has_support"),
            "beta": M.sym("beta", F),
            "beta0": M.sym("beta0"),
            "w_reg": M.sym("w_reg"),
            "t": M.sym("t"),
        }
        self.param_names = list(P)
        Rb, pb = P["Rb"], P["pb"]

        def world(p):
            return ca.mtimes(Rb, p) + ca.repmat(pb, 1, p.shape[1])

        p_hand, R_base, dirs_base, tips_base, spheres_base = fk(th)
        R_hand = ca.mtimes(Rb, R_base)
        c = world(p_hand)
        dirs = ca.mtimes(Rb, dirs_base)
        tips = world(tips_base)
        sctx = SmoothContext(self.hand, c, R_hand, dirs, tips, P["fine"], P["fine_mask"], P["coarse"],
                             P["coarse_mask"], P["base_z"], P["t"])  # fmt: skip
        psi = ca.vertcat(*[col for fam in FAMILIES for col in fam.smooth(sctx)])
        logit = ca.dot(P["beta"], psi) + P["beta0"]
        neg_log_sigma = ca.fmax(-logit, 0) + ca.log1p(ca.exp(-ca.fabs(logit)))
        d_theta = th - P["theta_seed"]
        f = neg_log_sigma + P["w_reg"] * ca.dot(d_theta, d_theta)
        # constraints g (lbg <= g <= ubg)
        g, lbg, ubg = [], [], []
        dc = c - P["c_seed"]
        g.append(ca.dot(dc, dc))
        lbg.append(-ca.inf)
        ubg.append(sizes.reach_m**2)
        hs = P["has_support"]
        tol = options.support_tolerance_m
        for k in range(K):
            g.append(hs * (tips[2, k] - P["support_z"] + tol))
            lbg.append(0.0)
            ubg.append(ca.inf)
        g.append(hs * (c[2] - P["support_z"] - tol))
        lbg.append(0.0)
        ubg.append(ca.inf)
        # finger gap: the nearest (soft) of fingertips and centre to the fine neighbourhood
        Q = ca.horzcat(tips, c)
        far = (1.0 - P["fine_mask"]) * 10.0
        g.append(soft_min(_distances(Q, P["fine"]) + ca.repmat(far, Q.shape[1], 1), TAU_GAP_M))
        lbg.append(-ca.inf)
        ubg.append(meta.max_finger_gap)
        # clearance of the link spheres
        if self.spheres:
            farc = (1.0 - P["clear_mask"]) * 10.0
            margin = options.clearance_margin_m
            spheres_w = world(spheres_base)
            S = len(self.spheres)
            radii = ca.DM([sp.radius for sp in self.spheres])
            dist = _distances(spheres_w, P["clear"]) + ca.repmat(farc, S, 1)  # (S, Nk)
            shift = P["clear_shift"]  # each sphere's nearest distance at the seed: exp() stays in range
            soft = shift - TAU_CLEAR_M * ca.log(ca.sum2(ca.exp(-(dist - ca.repmat(shift, 1, nk)) / TAU_CLEAR_M)))
            g.append(soft - radii)
            self._clear_rows = slice(len(lbg), len(lbg) + S)
            lbg += [margin] * S
            ubg += [ca.inf] * S
            g.append(hs * (spheres_w[2, :].T - radii - P["support_z"]))
            self._plane_rows = slice(len(lbg), len(lbg) + S)
            lbg += [margin] * S  # set per solve: 0 without a support plane (then the rows are 0)
            ubg += [ca.inf] * S
            self.sphere_centres = ca.Function("sphere_centres", [th, Rb, pb], [spheres_w])
        else:
            self.sphere_centres = None
            self._clear_rows = self._plane_rows = slice(0, 0)
        p_all = ca.vertcat(*[ca.vec(v) for v in P.values()])
        self._shapes = {k: v.shape for k, v in P.items()}
        nlp = {"x": th, "p": p_all, "f": f, "g": ca.vertcat(*g)}
        opts = {
            "ipopt.print_level": 0,
            "print_time": False,
            "ipopt.sb": "yes",
            "ipopt.max_iter": options.max_iter,
            "ipopt.max_wall_time": options.max_wall_s,
            "ipopt.hessian_approximation": "limited-memory",
            "ipopt.tol": 1e-4,
            "ipopt.acceptable_tol": 1e-3,
            "ipopt.acceptable_iter": 3,
            "ipopt.mu_strategy": "adaptive",
            "ipopt.bound_push": 1e-6,
            "ipopt.bound_frac": 1e-6,
            "ipopt.linear_solver": "mumps",
        }
        self.solver = ca.nlpsol("refine_" + robot.name, "ipopt", nlp, opts)
        self.lbg, self.ubg = np.array(lbg, float), np.array(ubg, float)
        self.objective = ca.Function("objective", [th, p_all], [f, neg_log_sigma, psi])
        self.objective_gradient = ca.Function("objective_gradient", [th, p_all], [ca.gradient(f, th)])
        self.constraints = ca.Function("constraints", [th, p_all], [ca.vertcat(*g), ca.jacobian(ca.vertcat(*g), th)])
        self.build_s = time.perf_counter() - t0
        self.dof = dof
        self.n_arm = robot.n_arm
        lo, hi = meta.preshape_bounds()
        self.hand_lo, self.hand_hi = lo, hi

    # ------------------------------------------------------------------
    def parameters(self, robot, theta_seed, c_seed, nb: Neighbourhood, beta, beta0, w_reg=None, t=None) -> np.ndarray:
        """The flat parameter vector of one solve (the order of :attr:`param_names`)."""
        T = robot.transform_base_to_world
        values = {
            "theta_seed": theta_seed,
            "c_seed": c_seed,
            "Rb": T[:3, :3],
            "pb": T[:3, 3],
            "fine": nb.fine.T,
            "fine_mask": nb.fine_mask[None],
            "coarse": nb.coarse.T,
            "coarse_mask": nb.coarse_mask[None],
            "clear": nb.clear.T,
            "clear_mask": nb.clear_mask[None],
            "clear_shift": self._clear_shift(robot, theta_seed, nb),
            "base_z": nb.base_z,
            "support_z": nb.support_z if nb.support_z is not None else 0.0,
            "has_support": 0.0 if nb.support_z is None else 1.0,
            "beta": beta,
            "beta0": beta0,
            "w_reg": self.options.w_reg if w_reg is None else w_reg,
            "t": self.options.temperature if t is None else t,
        }
        parts = []
        for k in self.param_names:
            v = np.asarray(values[k], dtype=np.float64).reshape(self._shapes[k])
            parts.append(v.ravel(order="F"))  # CasADi's vec is column-major
        return np.concatenate(parts)

    def _clear_shift(self, robot, theta_seed, nb: Neighbourhood) -> np.ndarray:
        sc = self.sphere_centres_world(robot, theta_seed)
        if len(sc) == 0:
            return np.zeros(1)
        d = np.linalg.norm(sc[:, None] - nb.clear[None], axis=2) + (1.0 - nb.clear_mask)[None] * 10.0
        return np.minimum(d.min(axis=1), 1.0)

    def sphere_centres_world(self, robot, theta) -> np.ndarray:
        """Link-sphere centres ``(S, 3)`` at ``theta`` in the world."""
        if self.sphere_centres is None:
            return np.zeros((0, 3))
        T = robot.transform_base_to_world
        return np.array(self.sphere_centres(theta, T[:3, :3], T[:3, 3])).T

    def bounds(self, robot, theta_seed) -> tuple[np.ndarray, np.ndarray]:
        step = self.options.step_rad
        lo = np.maximum(robot.limits.lower, theta_seed - step)
        hi = np.minimum(robot.limits.upper, theta_seed + step)
        n = self.n_arm
        lo[n:] = np.minimum(self.hand_lo, theta_seed[n:])
        hi[n:] = np.maximum(self.hand_hi, theta_seed[n:])
        return lo, hi

    def solve(
        self,
        robot,
        theta_seed: np.ndarray,
        params: np.ndarray,
        clearance_m: float | None = None,
        plane_clearance_m: float | None = None,
        has_support: bool = True,
    ) -> RefineOutcome:
        """One IPOPT solve from ``theta_seed``; never raises for a solver failure (the status says it).

        ``clearance_m``: the least soft-min distance (m) from a link sphere to the nearby points, and
        ``plane_clearance_m`` to the support plane (default: the options' ``clearance_margin_m``): pass the
        collision margin plus the octree's voxel allowance to match the exact checker."""
        theta_seed = np.asarray(theta_seed, dtype=np.float64)
        lo, hi = self.bounds(robot, theta_seed)
        lbg = self.lbg.copy()
        m = self.options.clearance_margin_m
        lbg[self._clear_rows] = m if clearance_m is None else clearance_m
        lbg[self._plane_rows] = (m if plane_clearance_m is None else plane_clearance_m) if has_support else 0.0
        f0 = float(self.objective(theta_seed, params)[0])
        t0 = time.perf_counter()
        try:
            sol = self.solver(x0=theta_seed, p=params, lbx=lo, ubx=hi, lbg=lbg, ubg=self.ubg)
            stats = self.solver.stats()
            theta = np.array(sol["x"]).ravel()
            status, ok, iters = str(stats.get("return_status")), bool(stats.get("success")), int(stats["iter_count"])
            f = float(sol["f"])
        except RuntimeError as exc:  # CasADi raises on evaluation errors (NaN in a function)
            theta, status, ok, iters, f = theta_seed.copy(), f"error: {exc}", False, 0, f0
        return RefineOutcome(theta, status, ok, iters, time.perf_counter() - t0, f0, f)


def _distances(A, B):
    """Euclidean distances ``(n, m)`` between the columns of ``A`` (3, n) and ``B`` (3, m), as matrix products."""
    n, m = A.shape[1], B.shape[1]
    d2 = ca.repmat(ca.sum1(A**2).T, 1, m) + ca.repmat(ca.sum1(B**2), n, 1) - 2.0 * ca.mtimes(A.T, B)
    return ca.sqrt(ca.fmax(d2, 0.0) + 1e-12)


_CACHE: dict[tuple, RefinementProblem] = {}


def refinement_problem(robot, sizes: NeighbourhoodSizes | None = None, options: RefineOptions | None = None):
    """The cached :class:`RefinementProblem` of ``robot`` (keyed by its name, model file, sizes and options:
    the base placement, the cloud and the model weights are parameters, so they never rebuild it)."""
    sizes = sizes or NeighbourhoodSizes()
    options = options or RefineOptions()
    key = (robot.name, str(robot.model_path), robot.dof, sizes, options)
    if key not in _CACHE:
        _CACHE[key] = RefinementProblem(robot, sizes, options)
    return _CACHE[key]
