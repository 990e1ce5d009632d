"""The refinement NLP of one robot: a constrained grasp optimisation of the learned score (docs/math.md).

Decision variables z = (x, s, e_c, e_o): x = (theta - theta_seed) / step (the whole theta, arm + hand, scaled by
the trust region ``step_rad``), s the closure fraction of each closing hand dof (0: the pre-shape theta, 1: its
``closed`` value; theta_c(theta, s) is the hand closed that far), e_c, e_o >= 0 the elastic slacks of the contact
and opposition constraints (one per finger each)::

    min_z  softplus(-(beta . psi~(theta) + beta_0)) + w ||x||^2 + rho_c sum e_c + rho_o sum e_o   (-log sigma + ..)
    s.t.   |x_i| <= 1 and the joint limits (hand dofs in their pre-shape ranges), 0 <= s <= 1,
           ||c(theta) - c_seed|| <= reach                        the hand centre stays on the target,
           fingertips >= support - tol, c_z >= support + tol     the sampler's support test,
           soft-min_j ||l_k(theta) - p_j|| - r_k >= margin       every non-finger link sphere k clear of the cloud,
           l_k,z - r_k >= support + margin                       and of the support plane,
           |d_f(theta_c)| <= contact_tol + e_c,f                 finger f touches the surface at its closure,
           -n_f . u_f >= cos(cone) - e_o,f                       its inward normal points at the other side.

d_f is finger f's smooth signed distance to the completed target surface at closure: over the finger's contact
spheres q_i (radius r_i) and the surface points p_j (outward normals n_j), the weights
w_ij = softmax(-(||q_i - p_j|| - r_i) / tau) give d_f = sum w_ij (n_j . (q_i - p_j) - r_i) (point to tangent plane,
negative inside), the contact point x_f = sum w_ij p_j and the normal n_f = normalised sum w_ij n_j; u_f is the unit
direction from x_f to the mean contact of the fingers on the other side of the hand's closing axis (fixed per seed).
The slacks' linear penalty is exact: where the contacts can be met within the trust region, the slacks end at 0.
A support or clearance row the seed itself violates is bounded by the seed's value instead (never worse).

log P(y=1 | theta, I) is held at the seed's value (the centre moves at most ``reach``); the exact image term
is evaluated at the refined centre afterwards. The hand frame, finger directions, fingertips, link and contact
spheres come from the CasADi transcription of the Pinocchio model in the robot's base frame, placed by a
parameter, so one problem serves every placement; derivatives are CasADi's (exact gradients and Jacobians; the
Hessian by L-BFGS unless ``hessian="exact"``). Everything that changes per solve is a parameter (seed,
neighbourhoods, contact surface, base, support, model weights, temperature), so :func:`refinement_problem`
builds the IPOPT solver once per (robot, sizes, options) and caches it; a solve is then one call.

Convergence: IPOPT's ``Solve_Succeeded`` (``tol``) or ``Solved_To_Acceptable_Level`` (``acceptable_iter`` = 3
consecutive iterations with the scaled optimality error below ``acceptable_tol`` = 1, the constraint violation
below ``acceptable_constr_viol_tol`` = 0.01 cm and the objective changing by less than
``acceptable_obj_change_tol`` = 0.1 %): a feasible point where the objective has stopped moving. The planarity
features' closed-form eigen-decomposition has kinks where two eigenvalues cross (and the symmetry features are
rough at the voxel scale), so the dual infeasibility stalls near 0.1-1 there and the strict test is rarely met:
on 36 validation seeds (wam_barrett, offset 0), with the planarity and symmetry weights set to 0 the same
solves converged 86 % of the time against 6-47 % with one of those families alone. The options were chosen
on those seeds (``benchmarks.refinement`` measures on others).

Link spheres (:func:`link_spheres`): the non-finger collision geometries within ``LINK_RANGE_M`` of the hand
centre at the home configuration (palm, wrist, forearm), each covered by spheres along its axis: a sphere
itself, a capsule's segment, a cylinder's axis (its radius), a box's longest axis (the larger of the other two
half sides). They approximate the geometry; the exact coal check afterwards decides. Contact spheres:
:func:`grasp_opt.refine.contact.contact_spheres`.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import casadi as ca
import coal
import numpy as np

from grasp_opt.refine.contact import (
    closing_rows,
    contact_set,
    contact_spheres,
    seed_closure,
    sphere_centres_numeric,
)
from grasp_opt.refine.neighbourhood import Neighbourhood, NeighbourhoodSizes
from grasp_opt.score.features import FAMILIES, HandGeometry, SmoothContext, feature_names, smooth_features
from kinematics.casadi_fk import casadi_kinematics

__all__ = [
    "CONVERGED_STATUSES",
    "LinkSphere",
    "RefineOptions",
    "RefineOutcome",
    "RefinementProblem",
    "SeedSetup",
    "link_spheres",
    "refinement_problem",
    "smooth_feature_function",
]

LINK_RANGE_M = 0.25
CM = 100.0  # the constraint rows' unit: centimetres (cm^2 for the reach), so that their violations compare
TAU_CLEAR_M = 0.001  # soft-min width of the clearance constraints (its under-estimate is <= tau log N)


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
    """Solver settings (counts and tolerances: the same seed refines the same way under any load).

    ``temperature``: the smooth features' t during the solve; ``step_rad``: the trust region, each dof at most
    this far from the seed (rad; m for a prismatic dof), which is also the unit of the scaled variables
    x = (theta - theta_seed) / step; ``w_reg``: the weight of ||x||^2; ``max_iter``: IPOPT's iteration budget;
    ``tol``, ``acceptable_tol``, ``acceptable_iter``: IPOPT's convergence tests (``Solve_Succeeded`` at ``tol``,
    ``Solved_To_Acceptable_Level`` after ``acceptable_iter`` iterations within ``acceptable_tol``); ``hessian``:
    ``"limited-memory"`` (L-BFGS) or ``"exact"`` (CasADi's). ``contact_tolerance_m``: how far each finger may be
    from the surface at its closure, either side; ``contact_temperature_m``: the soft-min width of the contact
    distance; ``friction_cone_deg``: the half angle within which each contact's inward normal must point at the
    opposite side's contacts; ``penalty_contact`` (per cm) and ``penalty_opposition`` (per unit of cosine): the
    weights of the elastic slacks of those constraints (an exact penalty: zero slack where they can be met).
    ``hand``: ``"free"`` (the default), the hand's dofs move with the arm's within the trust region and their
    pre-shape ranges, or ``"fixed"``, they keep the seed's pre-shape (the arm alone moves the hand; the closure
    fractions still model the closing)."""

    temperature: float = 1.0
    w_reg: float = 0.5
    step_rad: float = 0.2
    max_iter: int = 100
    tol: float = 1e-4
    acceptable_tol: float = 1.0
    acceptable_iter: int = 3
    acceptable_obj_change_tol: float = 1e-3
    acceptable_constr_viol_tol: float = 1e-2
    hessian: str = "limited-memory"
    support_tolerance_m: float = 0.005
    clearance_margin_m: float = 0.005
    contact_tolerance_m: float = 0.004
    contact_temperature_m: float = 0.003
    friction_cone_deg: float = 36.0
    penalty_contact: float = 2.0
    penalty_opposition: float = 2.0
    hand: str = "free"

    def validate(self) -> RefineOptions:
        if self.hand not in HAND_MODES:
            raise ValueError(f"RefineOptions.hand must be one of {HAND_MODES}; got {self.hand!r}")
        if self.max_iter < 1:
            raise ValueError(f"RefineOptions.max_iter must be >= 1; got {self.max_iter}")
        if self.hessian not in ("limited-memory", "exact"):
            raise ValueError(f"RefineOptions.hessian must be 'limited-memory' or 'exact'; got {self.hessian!r}")
        for name in ("step_rad", "tol", "acceptable_tol", "contact_tolerance_m", "contact_temperature_m"):
            if not getattr(self, name) > 0:
                raise ValueError(f"RefineOptions.{name} must be positive; got {getattr(self, name)}")
        return self


#: What a solve may do with the hand's dofs (``RefineOptions.hand``).
HAND_MODES = ("free", "fixed")

#: IPOPT's statuses that count as converged.
CONVERGED_STATUSES = ("Solve_Succeeded", "Solved_To_Acceptable_Level")


@dataclass
class RefineOutcome:
    """One solve: the refined theta, IPOPT's status (``converged``: one of :data:`CONVERGED_STATUSES`) and
    iterations, the wall time (s, measured, never used to decide), the smooth objective at the seed and at the
    end (lower is better), the largest violation of the hard constraints at the end (``constraint_violation``,
    in the rows' unit: cm, cm^2 for the reach), each finger's signed contact distance (m) and opposition
    margin (cosine over the cone's; >= 0 met) at the seed and at the end, and the closure fractions."""

    theta: np.ndarray
    status: str
    converged: bool
    iterations: int
    time_s: float
    objective_seed: float
    objective: float
    constraint_violation: float
    contact_seed_m: np.ndarray
    contact_m: np.ndarray
    opposition_seed: np.ndarray
    opposition: np.ndarray
    closure: np.ndarray

    @property
    def success(self) -> bool:
        return self.converged


@dataclass
class SeedSetup:
    """Everything one solve needs about its seed: the seed, its neighbourhood, the contact points, the closure
    fractions it starts from, and the flat parameter vector."""

    theta_seed: np.ndarray
    c_seed: np.ndarray
    neighbourhood: Neighbourhood
    closure_seed: np.ndarray
    contact_points: int
    params: np.ndarray


class RefinementProblem:
    """The symbolic problem of one robot and sizes, built once (:func:`refinement_problem` caches it). The
    decision variables z are (x, s, slack_contact, slack_opposition): x = (theta - theta_seed) / step, s the
    closure fraction of each closing dof."""

    def __init__(self, robot, sizes: NeighbourhoodSizes, options: RefineOptions):
        t0 = time.perf_counter()
        self.robot_name = robot.name
        self.sizes = sizes.validate()
        self.options = options.validate()
        meta = robot.metadata
        self.hand = HandGeometry.from_robot(robot)
        self.spheres = link_spheres(robot)
        self.contact_spheres = contact_spheres(robot)
        base_robot = robot.placed(np.eye(4))
        ck = casadi_kinematics(base_robot)
        dof = robot.dof
        nf, nc, nk, nq = sizes.n_fine, sizes.n_coarse, sizes.n_clear, sizes.n_contact
        K = len(meta.fingertip_frames)
        self.n_fingers = K
        F = len(feature_names(self.hand.n_directions))
        self.n_features = F
        closing = [robot.n_arm + i for i, d in enumerate(meta.hand_dofs) if d.closing]
        closed = [d.closed for d in meta.hand_dofs if d.closing]
        nC = len(closing)
        self.n_closing = nC
        # the kinematics as SX functions (scalar-heavy: SX is fastest), called from the MX problem, whose
        # point-set terms are matrix operations (MX evaluates each as one vectorised kernel)
        ths = ck.theta
        Pg, Rg = ck.geometries(ths)

        def on_geometry(sp):
            return Pg[:, sp.geometry] + ca.mtimes(ca.reshape(Rg[:, sp.geometry], 3, 3), ca.DM(sp.offset))

        sph = [on_geometry(sp) for sp in self.spheres]
        fk = ca.Function(
            "refine_fk",
            [ths],
            [
                ck.frame_positions[meta.hand_frame],
                ck.frame_rotations[meta.hand_frame],
                ca.horzcat(*[ca.mtimes(ck.frame_rotations[d.frame], ca.DM(d.axis)) for d in meta.closing_directions]),
                ca.horzcat(*[ck.frame_positions[f] for f in meta.fingertip_frames]),
                ca.horzcat(*sph) if sph else ca.SX.zeros(3, 0),
            ],
        )
        fk_contact = ca.Function(
            "refine_fk_contact", [ths], [ca.horzcat(*[on_geometry(sp) for sp in self.contact_spheres])]
        )
        M = ca.MX
        P = {
            "theta_seed": M.sym("theta_seed", dof),
            "scale": M.sym("scale", dof),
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
            "contact": M.sym("contact", 3, nq),
            "contact_normals": M.sym("contact_normals", 3, nq),
            "contact_mask": M.sym("contact_mask", 1, nq),
            "contact_shift": M.sym("contact_shift", K),
            "opposite": M.sym("opposite", K, K),
            "opposed": M.sym("opposed", K),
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

        self.n_z = dof + nC + 2 * K
        z = M.sym("z", self.n_z)
        x, s = z[:dof], z[dof : dof + nC]
        slack_c, slack_o = z[dof + nC : dof + nC + K], z[dof + nC + K :]
        th = P["theta_seed"] + P["scale"] * x
        E = np.zeros((dof, nC))
        E[closing, range(nC)] = 1.0
        E = ca.DM(E)
        th_close = th + ca.mtimes(E, s * (ca.DM(closed) - ca.mtimes(E.T, th)))
        p_hand, R_base, dirs_base, tips_base, spheres_base = fk(th)
        R_hand = ca.mtimes(Rb, R_base)
        c = world(p_hand)
        dirs = ca.mtimes(Rb, dirs_base)
        tips = world(tips_base)
        sctx = SmoothContext(
            self.hand,
            c,
            R_hand,
            dirs,
            tips,
            P["fine"],
            P["fine_mask"],
            P["coarse"],
            P["coarse_mask"],
            P["base_z"],
            P["t"],
        )
        psi = ca.vertcat(*[col for fam in FAMILIES for col in fam.smooth(sctx)])
        logit = ca.dot(P["beta"], psi) + P["beta0"]
        neg_log_sigma = ca.fmax(-logit, 0) + ca.log1p(ca.exp(-ca.fabs(logit)))
        # contacts at closure: each finger's soft-nearest (sphere, point) pairs give its signed distance to the
        # surface (point-to-tangent-plane, minus the sphere's radius), its contact point and its normal
        o = options
        tau = o.contact_temperature_m
        Q = world(fk_contact(th_close))  # (3, Sc)
        Pq, Nq = P["contact"], P["contact_normals"]
        radii_c = ca.DM([sp.radius for sp in self.contact_spheres])
        far_q = (1.0 - P["contact_mask"]) * 10.0
        D = _distances(Q, Pq) - ca.repmat(radii_c, 1, nq) + ca.repmat(far_q, len(self.contact_spheres), 1)
        signed = ca.mtimes(Q.T, Nq) - ca.repmat(ca.sum1(Nq * Pq), len(self.contact_spheres), 1)
        signed = signed - ca.repmat(radii_c, 1, nq)
        fingers = np.array([sp.finger for sp in self.contact_spheres])
        dist, points, normals = [], [], []
        for k in range(K):
            rows = [int(i) for i in np.flatnonzero(fingers == k)]
            W = ca.exp(-(D[rows, :] - P["contact_shift"][k]) / tau)
            Z = ca.sum1(ca.sum2(W)) + 1e-300
            wp = ca.sum1(W) / Z  # (1, Nq): the weight of each point
            dist.append(ca.sum1(ca.sum2(W * signed[rows, :])) / Z)
            points.append(ca.mtimes(Pq, wp.T))
            n = ca.mtimes(Nq, wp.T)
            normals.append(n / ca.sqrt(ca.dot(n, n) + 1e-12))
        dist = ca.vertcat(*dist)
        X, Nc = ca.horzcat(*points), ca.horzcat(*normals)
        U = ca.mtimes(X, P["opposite"].T) - X  # column k: towards the opposite side's contacts
        U = U / ca.repmat(ca.sqrt(ca.sum1(U**2) + 1e-12), 3, 1)
        cos_cone = float(np.cos(np.radians(o.friction_cone_deg)))
        opposition = -ca.sum1(Nc * U).T - cos_cone  # (K,) >= 0: the inward normal within the cone
        d_theta = x
        f = (
            neg_log_sigma
            + P["w_reg"] * ca.dot(d_theta, d_theta)
            + o.penalty_contact * ca.sum1(slack_c)
            + o.penalty_opposition * ca.sum1(slack_o)
        )
        # constraints g (lbg <= g <= ubg); rows in ``relaxed`` have their lower bound lowered to the seed's value
        g, lbg, ubg, relaxed = [], [], [], []

        def rows(expr, lo, hi, relax=False):
            n0 = len(lbg)
            g.append(expr)
            m = expr.shape[0]
            lbg.extend([lo] * m)
            ubg.extend([hi] * m)
            if relax:
                relaxed.extend(range(n0, n0 + m))
            return slice(n0, n0 + m)

        dc = c - P["c_seed"]
        self._reach_rows = rows(CM**2 * ca.dot(dc, dc), -ca.inf, CM**2 * sizes.reach_m**2)
        hs = P["has_support"]
        tol = o.support_tolerance_m
        rows(CM * hs * (tips[2, :].T - P["support_z"] + tol), 0.0, ca.inf, relax=True)
        rows(CM * hs * (c[2] - P["support_z"] - tol), 0.0, ca.inf, relax=True)
        if self.spheres:
            farc = (1.0 - P["clear_mask"]) * 10.0
            spheres_w = world(spheres_base)
            S = len(self.spheres)
            radii = ca.DM([sp.radius for sp in self.spheres])
            dl = _distances(spheres_w, P["clear"]) + ca.repmat(farc, S, 1)  # (S, Nk)
            shift = P["clear_shift"]  # each sphere's nearest distance at the seed: exp() stays in range
            soft = shift - TAU_CLEAR_M * ca.log(ca.sum2(ca.exp(-(dl - ca.repmat(shift, 1, nk)) / TAU_CLEAR_M)))
            self._clear_rows = rows(CM * (soft - radii), CM * o.clearance_margin_m, ca.inf, relax=True)
            self._plane_rows = rows(
                CM * hs * (spheres_w[2, :].T - radii - P["support_z"]), CM * o.clearance_margin_m, ca.inf, relax=True
            )
            self.sphere_centres = ca.Function("sphere_centres", [z, P["theta_seed"], P["scale"], Rb, pb], [spheres_w])
        else:
            self.sphere_centres = None
            self._clear_rows = self._plane_rows = slice(0, 0)
        ct = CM * o.contact_tolerance_m
        self._contact_rows = rows(CM * dist - slack_c, -ca.inf, ct)
        rows(CM * dist + slack_c, -ct, ca.inf)
        self._opposition_rows = rows(P["opposed"] * opposition + slack_o, 0.0, ca.inf)
        self._relaxed = np.array(relaxed, dtype=int)
        p_all = ca.vertcat(*[ca.vec(v) for v in P.values()])
        self._shapes = {k: v.shape for k, v in P.items()}
        gv = ca.vertcat(*g)
        nlp = {"x": z, "p": p_all, "f": f, "g": gv}
        opts = {
            "ipopt.print_level": 0,
            "print_time": False,
            "ipopt.sb": "yes",
            "ipopt.max_iter": o.max_iter,
            "ipopt.hessian_approximation": o.hessian,
            "ipopt.tol": o.tol,
            "ipopt.acceptable_tol": o.acceptable_tol,
            "ipopt.acceptable_iter": o.acceptable_iter,
            "ipopt.acceptable_obj_change_tol": o.acceptable_obj_change_tol,
            "ipopt.acceptable_constr_viol_tol": o.acceptable_constr_viol_tol,
            "ipopt.mu_strategy": "adaptive",
            "ipopt.bound_push": 1e-6,
            "ipopt.bound_frac": 1e-6,
            "ipopt.linear_solver": "mumps",
        }
        self.solver = ca.nlpsol("refine_" + robot.name, "ipopt", nlp, opts)
        self.lbg, self.ubg = np.array(lbg, float), np.array(ubg, float)
        self.objective = ca.Function("objective", [z, p_all], [f, neg_log_sigma, psi])
        self.objective_gradient = ca.Function("objective_gradient", [z, p_all], [ca.gradient(f, z)])
        self.constraints = ca.Function("constraints", [z, p_all], [gv, ca.jacobian(gv, z)])
        self.contact_terms = ca.Function("contact_terms", [z, p_all], [dist, opposition, X, Nc])
        self.build_s = time.perf_counter() - t0
        self.dof = dof
        self.n_arm = robot.n_arm
        lo, hi = meta.preshape_bounds()
        self.hand_lo, self.hand_hi = lo, hi

    # ------------------------------------------------------------------
    def theta_of(self, z: np.ndarray, theta_seed: np.ndarray) -> np.ndarray:
        """theta from the decision variables ``z`` of a solve from ``theta_seed``."""
        return np.asarray(theta_seed, dtype=np.float64) + self.scale() * np.asarray(z, dtype=np.float64)[: self.dof]

    def scale(self) -> np.ndarray:
        return np.full(self.dof, self.options.step_rad)

    def z_seed(self, closure: np.ndarray) -> np.ndarray:
        """The decision variables at the seed (x = 0, the seed's closure, zero slacks)."""
        return np.concatenate([np.zeros(self.dof), closure, np.zeros(2 * self.n_fingers)])

    def prepare(self, robot, theta_seed, index, surface, beta, beta0, t=None) -> SeedSetup | None:
        """The :class:`SeedSetup` of ``theta_seed`` on the cloud ``index`` and the contact ``surface``
        (:class:`~grasp_opt.refine.contact.ContactSurface`); model weights ``beta``, ``beta0`` (of the
        standardised features folded in)."""
        theta_seed = np.asarray(theta_seed, dtype=np.float64)
        c_seed = robot.hand_pose(theta_seed)[:3, 3]
        nb = Neighbourhood.around(
            index, c_seed, self.hand.hand_radius, self.sphere_centres_world(robot, theta_seed), self.sizes
        )
        closure = seed_closure(robot, self.contact_spheres, surface, theta_seed)
        centres = sphere_centres_numeric(robot, self.contact_spheres, closing_rows(robot, theta_seed, closure))
        pts, nrm, mask = contact_set(surface, centres, self.sizes.n_contact, self.sizes.contact_per_sphere)
        radii = np.array([sp.radius for sp in self.contact_spheres])
        fingers = np.array([sp.finger for sp in self.contact_spheres])
        dmat = np.linalg.norm(centres[:, None] - pts[None], axis=2) - radii[:, None] + (1.0 - mask)[None] * 10.0
        shift = np.array([dmat[fingers == k].min() for k in range(self.n_fingers)])
        # the sides of the fingers along the hand's closing axis at the seed's closure
        T = robot.hand_pose(theta_seed)
        tips = np.array([centres[fingers == k].mean(0) for k in range(self.n_fingers)])
        side = np.sign((tips - T[:3, 3]) @ T[:3, 1])
        opposite = np.zeros((self.n_fingers, self.n_fingers))
        for k in range(self.n_fingers):
            other = np.flatnonzero(side != side[k])
            if len(other) and side[k] != 0:
                opposite[k, other] = 1.0 / len(other)
        opposed = (opposite.sum(axis=1) > 0).astype(float)
        Tb = robot.transform_base_to_world
        values = {
            "theta_seed": theta_seed,
            "scale": self.scale(),
            "c_seed": c_seed,
            "Rb": Tb[:3, :3],
            "pb": Tb[:3, 3],
            "fine": nb.fine.T,
            "fine_mask": nb.fine_mask[None],
            "coarse": nb.coarse.T,
            "coarse_mask": nb.coarse_mask[None],
            "clear": nb.clear.T,
            "clear_mask": nb.clear_mask[None],
            "clear_shift": self._clear_shift(robot, theta_seed, nb),
            "contact": pts.T,
            "contact_normals": nrm.T,
            "contact_mask": mask[None],
            "contact_shift": np.minimum(shift, 1.0),
            "opposite": opposite,
            "opposed": opposed,
            "base_z": nb.base_z,
            "support_z": nb.support_z if nb.support_z is not None else 0.0,
            "has_support": 0.0 if nb.support_z is None else 1.0,
            "beta": beta,
            "beta0": beta0,
            "w_reg": self.options.w_reg,
            "t": self.options.temperature if t is None else t,
        }
        parts = []
        for k in self.param_names:
            v = np.asarray(values[k], dtype=np.float64).reshape(self._shapes[k])
            parts.append(v.ravel(order="F"))  # CasADi's vec is column-major
        return SeedSetup(theta_seed, c_seed, nb, closure, int(mask.sum()), np.concatenate(parts))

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
        z = np.zeros(self.n_z)
        scale = self.scale()
        return np.array(self.sphere_centres(z, theta, scale, T[:3, :3], T[:3, 3])).T

    def bounds(self, robot, theta_seed) -> tuple[np.ndarray, np.ndarray]:
        """Bounds of z: the joint limits and the trust region (hand dofs in their pre-shape ranges) in x,
        closure fractions in [0, 1], slacks >= 0."""
        step = self.scale()
        lo = np.maximum(robot.limits.lower, theta_seed - step)
        hi = np.minimum(robot.limits.upper, theta_seed + step)
        n = self.n_arm
        lo[n:] = np.maximum(lo[n:], np.minimum(self.hand_lo, theta_seed[n:]))
        hi[n:] = np.minimum(hi[n:], np.maximum(self.hand_hi, theta_seed[n:]))
        if self.options.hand == "fixed":
            lo[n:] = hi[n:] = theta_seed[n:]
        lo, hi = np.minimum(lo, theta_seed), np.maximum(hi, theta_seed)
        K2 = 2 * self.n_fingers
        lbz = np.concatenate([(lo - theta_seed) / step, np.zeros(self.n_closing), np.zeros(K2)])
        ubz = np.concatenate([(hi - theta_seed) / step, np.ones(self.n_closing), np.full(K2, np.inf)])
        return lbz, ubz

    def solve(
        self,
        robot,
        setup: SeedSetup,
        clearance_m: float | None = None,
        plane_clearance_m: float | None = None,
        has_support: bool = True,
    ) -> RefineOutcome:
        """One IPOPT solve from the seed of ``setup``, warm-started there; never raises for a solver failure (the
        status says it).

        ``clearance_m``: the least soft-min distance (m) from a link sphere to the nearby points, and
        ``plane_clearance_m`` to the support plane (default: the options' ``clearance_margin_m``): pass the
        collision margin plus the octree's voxel allowance to match the exact checker. A row the seed itself
        violates (support, clearance) is bounded by the seed's value instead: never worse than the seed."""
        theta_seed, params = setup.theta_seed, setup.params
        lbz, ubz = self.bounds(robot, theta_seed)
        z0 = self.z_seed(setup.closure_seed)
        d0, o0 = (np.array(v).ravel() for v in self.contact_terms(z0, params)[:2])
        K = self.n_fingers
        opposed = self._param(params, "opposed")
        z0[-2 * K : -K] = np.maximum(0.0, CM * (np.abs(d0) - self.options.contact_tolerance_m))
        z0[-K:] = np.maximum(0.0, -opposed * o0)
        lbg = self.lbg.copy()
        m = self.options.clearance_margin_m
        lbg[self._clear_rows] = CM * (m if clearance_m is None else clearance_m)
        lbg[self._plane_rows] = CM * (m if plane_clearance_m is None else plane_clearance_m) if has_support else 0.0
        g0 = np.array(self.constraints(z0, params)[0]).ravel()
        r = self._relaxed
        lbg[r] = np.minimum(lbg[r], g0[r] - 1e-9)
        f0 = float(self.objective(z0, params)[0])
        t0 = time.perf_counter()
        try:
            sol = self.solver(x0=z0, p=params, lbx=lbz, ubx=ubz, lbg=lbg, ubg=self.ubg)
            stats = self.solver.stats()
            z = np.array(sol["x"]).ravel()
            status, iters = str(stats.get("return_status")), int(stats["iter_count"])
            f = float(sol["f"])
            g = np.array(sol["g"]).ravel()
            viol = float(max(0.0, np.max(np.concatenate([lbg - g, g - self.ubg]))))
        except RuntimeError as exc:  # CasADi raises on evaluation errors (NaN in a function)
            z, status, iters, f, viol = z0.copy(), f"error: {exc}", 0, f0, float("nan")
        if not np.all(np.isfinite(z)):
            z, status = z0.copy(), f"{status} (non-finite end point)"
        elapsed = time.perf_counter() - t0
        d1, o1 = (np.array(v).ravel() for v in self.contact_terms(z, params)[:2])
        return RefineOutcome(
            self.theta_of(z, theta_seed),
            status,
            status in CONVERGED_STATUSES,
            iters,
            elapsed,
            f0,
            f,
            viol,
            d0,
            d1,
            np.where(opposed > 0, o0, np.nan),
            np.where(opposed > 0, o1, np.nan),
            z[self.dof : self.dof + self.n_closing].copy(),
        )

    def _param(self, params: np.ndarray, name: str) -> np.ndarray:
        start = 0
        for k in self.param_names:
            n = int(np.prod(self._shapes[k]))
            if k == name:
                return params[start : start + n]
            start += n
        raise KeyError(name)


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
