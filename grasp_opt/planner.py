"""The planner facade: :class:`GraspPlanner` turns an :class:`Observation` into a :class:`GraspResult`.

One sequence for every method (docs/architecture.md, "Data flow"): prepare the observation once (denoised cloud, support
plane, spatial index, image term, collision checkers: a :class:`~grasp_opt.methods.PlanContext`), select the
candidate hand centres, let the method (chosen by name from :mod:`grasp_opt.methods`) propose scored, checked
configurations (:meth:`GraspPlanner.score`), and try them best first for a plan
(:meth:`GraspPlanner.plan_path`): a pre-grasp (the hand backed off by the metadata's stand-off along
-approach) reachable by IK, a joint-space path from the robot's home to it and the straight approach, all
clear of the cloud. The first with a plan is the grasp (the paper's argmax among the plannable samples).
A cloud no method can grasp in (no horizontal support plane, nothing standing on it:
:func:`grasp_opt.perception.cloud.check_scene`) gives no row and its reason, whatever the method.

Collision checks use ``collision_margin`` for the non-finger links, and check the fingers (with no margin)
only along the path from home, since at the grasp they are meant to touch the object.
"""

from __future__ import annotations

import os
import time
from pathlib import Path

import numpy as np

from grasp_opt.approach import (
    ApproachDiagnostics,
    ApproachProblem,
    JointSpaceValidity,
    get_approach_planner,
    support_obstacle,
)
from grasp_opt.config import PlannerConfig
from grasp_opt.errors import ModelFileError, PlannerInputError
from grasp_opt.methods import GraspMethod, PlanContext, ScoredGrasps, get_method
from grasp_opt.methods.candidates import select_candidates
from grasp_opt.methods.clearance import clearance_checker
from grasp_opt.methods.section_grasps import prepare as prepare_section_rule
from grasp_opt.perception.cloud import SUPPORT_BAND_M, PreparedCloud, check_scene
from grasp_opt.perception.observation import Observation
from grasp_opt.plan import GraspPlan
from grasp_opt.result import GraspResult
from grasp_opt.score.features import HandGeometry, feature_names
from grasp_opt.score.heuristic import heuristic_model, warn_no_model
from grasp_opt.score.image_term import ImageTerm
from grasp_opt.score.model import GraspModel, default_model_path
from grasp_opt.warm_up import warm_up
from kinematics import PREGRASP_TOLERANCE, CollisionChecker, Robot, placement_problem, reach_check, solve_ik

__all__ = ["DEFAULT_METHOD", "GraspPlanner", "PlannerConfig"]

#: The method of :meth:`GraspPlanner.plan` and ``grasp-opt demo`` when none is named: the best on the validation
#: split (docs/decisions.md, "the default method").
DEFAULT_METHOD = "geometric_refined"


class GraspPlanner:
    """Plans grasps for ``robot`` (its ``transform_base_to_world`` must be where the robot stands).

    ``model``: a :class:`GraspModel`, a path to a model JSON, ``"heuristic"`` (the heuristic score,
    :func:`~grasp_opt.score.heuristic.heuristic_model`), or None for the shipped default of a built-in robot;
    a robot without one plans with the heuristic score and a :class:`~grasp_opt.score.heuristic.NoTrainedModelWarning`.
    """

    def __init__(self, robot: Robot, model: GraspModel | str | Path | None = None, config: PlannerConfig | None = None):
        if not isinstance(robot, Robot):
            hint = f" (a robot's name: pass kinematics.load_robot({robot!r}))" if isinstance(robot, str | Path) else ""
            raise PlannerInputError(f"robot must be a kinematics.Robot; got {type(robot).__name__}{hint}")
        if not (model is None or isinstance(model, GraspModel | str | os.PathLike)):
            raise PlannerInputError(
                f"model must be a GraspModel, the path of a model file, 'heuristic' or None (the robot's shipped "
                f"model); got {type(model).__name__}"
            )
        if not (config is None or isinstance(config, PlannerConfig)):
            raise PlannerInputError(f"config must be a PlannerConfig or None; got {type(config).__name__}")
        self.robot = robot
        self.config = config or PlannerConfig()
        if model is None:
            path = default_model_path(robot.name)
            if path.is_file():
                model = GraspModel.load(path)
            else:  # a robot of the user's own: the stated heuristic score, with a warning (grasp_opt.score.heuristic)
                warn_no_model(robot.name, f"none shipped at {path} and no model= given")
                model = heuristic_model(robot)
        elif isinstance(model, str) and model == "heuristic":  # asked for by name: no warning
            model = heuristic_model(robot)
        elif not isinstance(model, GraspModel):
            model = GraspModel.load(model)
        self.model = model
        get_approach_planner(self.config.approach_planner)  # an unknown name fails here, listing the known ones
        warm_up()  # the compiled loops' machine code, loaded here rather than in the first plan's timings
        prepare_section_rule(robot)  # the hand tables of ``geometric``'s section rule, kept per robot folder
        self.hand = HandGeometry.from_robot(robot)
        names = feature_names(self.hand.n_directions)
        if model.grasp_score.feature_names != names:
            raise ModelFileError(
                f"the model's grasp score has {len(model.grasp_score.feature_names)} features, {robot.name} needs "
                f"{len(names)} ({self.hand.n_directions} closing directions): it was trained for another hand"
            )

    # ------------------------------------------------------------------ API
    def score(
        self,
        observation: Observation,
        seed: int = 0,
        budget: int | None = None,
        method: str | GraspMethod = DEFAULT_METHOD,
    ) -> ScoredGrasps:
        """The method's scored, checked configurations for ``observation`` (unordered; see
        :meth:`ScoredGrasps.order`), before any path is planned. Timings go to ``scored.context.timings``.
        A cloud without a horizontal support plane, or with nothing on it
        (:func:`~grasp_opt.perception.cloud.check_scene`), gives no row, with the ``reason`` and ``cause``,
        before the method runs."""
        if not isinstance(observation, Observation):
            raise PlannerInputError(
                f"observation must be a grasp_opt.Observation; got {type(observation).__name__} "
                "(build one with Observation.from_depth / from_points / load)"
            )
        observation.check()  # one built or changed by hand is checked too
        impl = get_method(method)
        n = self.config.n_samples if budget is None else budget
        if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 1:
            raise PlannerInputError(f"budget must be a positive number of samples; got {budget!r}")
        if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
            raise PlannerInputError(f"seed must be a non-negative integer; got {seed!r}")
        timings: dict[str, float] = {}
        t = time.perf_counter()
        cloud = PreparedCloud.from_observation(observation)
        checker = clearance_checker(
            self.robot, cloud.points, self.config, include_fingers=self.config.fingers_clear_at_grasp
        )
        path_checker = clearance_checker(self.robot, None, self.config, include_fingers=True, obstacles_from=checker)
        if self.config.table_obstacle:
            add_table_obstacle(path_checker, cloud)
        classifier = self.model.image_classifier if self.config.image_candidates else None
        image = ImageTerm(observation, classifier)
        timings["preprocess"] = time.perf_counter() - t
        ctx = PlanContext(
            self.robot,
            self.model,
            self.hand,
            self.config,
            cloud,
            image,
            checker,
            path_checker,
            np.random.default_rng(int(seed)),
            int(n),
            int(seed),
            timings,
        )
        problem = check_scene(cloud)
        if problem is not None:
            return ScoredGrasps.empty(impl.name, ctx, problem.reason, problem.cause)
        t = time.perf_counter()
        candidates = select_candidates(cloud, image, impl.n_candidates(self.config), ctx.rng)
        timings["candidates"] = time.perf_counter() - t
        return impl.propose(ctx, candidates)

    def plan_path(
        self,
        scored: ScoredGrasps,
        theta: np.ndarray,
        seed: int,
        attempts: list[ApproachDiagnostics] | None = None,
        failures: dict[str, int] | None = None,
    ) -> GraspPlan | None:
        """A :class:`GraspPlan` for ``theta`` in the plan context of ``scored``, or None: the pre-grasp by IK
        (``seed`` seeds its restarts and the approach planner), a path home -> pre-grasp clear for every link
        (the config's ``approach_planner``: the straight joint segment where it is valid), the straight
        approach clear for the grasp checker (and for the context's ``approach_checker`` where the method set
        one). ``attempts``, when given, gets the approach planner's diagnostics (also when it finds no path);
        ``failures``, when given, counts where a None came from (:data:`PATH_FAILURES`)."""
        ctx = scored.context
        r = self.robot
        theta = r.check_theta(theta, "theta")
        T = r.hand_pose(theta)
        T_pre = r.metadata.transform_pregrasp_to_world(T)
        ik = solve_ik(
            r,
            T_pre,
            hand=theta[r.n_arm :],
            theta_init=theta,
            seed=int(seed),
            max_restarts=2,
            **PREGRASP_TOLERANCE.kwargs(),
        )
        if not ik.success:
            _count(failures, "pregrasp_ik")
            return None
        pre = ik.theta
        home = r.theta_home.copy()
        home[r.n_arm :] = theta[r.n_arm :]
        n = r.n_arm
        cfg = self.config
        problem = ApproachProblem(
            home[:n],
            pre[:n],
            r.limits.lower[:n],
            r.limits.upper[:n],
            JointSpaceValidity(ctx.path_checker, theta[n:]),
            cfg.approach_resolution,
            cfg.approach_max_checks,
            int(seed),
            cfg.path_checks,
        )
        approach = get_approach_planner(cfg.approach_planner).solve(problem)
        if attempts is not None:
            attempts.append(approach.diagnostics)
        if not approach.ok:
            _count(failures, "path")
            return None
        for s in np.linspace(0.0, 1.0, 5):  # the straight approach
            q = pre + s * (theta - pre)
            if ctx.checker.check(q, stop_at_first=True).in_collision:
                _count(failures, "straight_approach")
                return None
            if ctx.approach_checker is not None and ctx.approach_checker.check(q, stop_at_first=True).in_collision:
                _count(failures, "fingers_in_neighbour")
                return None
        return GraspPlan(theta, pre, approach.path, T, approach.diagnostics)

    def plan(
        self,
        observation: Observation,
        seed: int = 0,
        budget: int | None = None,
        method: str | GraspMethod = DEFAULT_METHOD,
    ) -> GraspResult:
        """Plan a grasp; never raises for "no grasp found" (``status == "no_grasp"`` with a ``reason`` and its
        ``cause``)."""
        scored = self.score(observation, seed, budget, method)
        timings = scored.context.timings
        cands = scored.candidates
        base = dict(
            method=scored.method,
            candidates=cands.points,
            candidate_source=cands.source,
            n_samples=scored.n_samples,
            n_feasible=len(scored),
            rejected=dict(scored.rejected),
            timings=timings,
            diagnostics=scored.diagnostics,
            fallback=scored.fallback,
        )
        if len(scored) == 0:
            cause = scored.cause or "no_feasible_grasp"
            reason = scored.reason if cause != "no_feasible_grasp" else _with_placement(scored.reason, scored.context)
            return GraspResult("no_grasp", reason=reason, cause=cause, **base)
        t = time.perf_counter()
        order = scored.order()
        if scored.max_plan_attempts is not None:
            order = order[: scored.max_plan_attempts]
        attempts: list[ApproachDiagnostics] = []
        failures: dict[str, int] = {}
        for rank, s in enumerate(order):
            path_seed = int(scored.path_seeds[s]) if scored.path_seeds is not None else seed + rank
            plan = self.plan_path(scored, scored.theta[s], path_seed, attempts, failures)
            if plan is not None:
                timings["planning"] = time.perf_counter() - t
                return GraspResult(
                    "ok",
                    theta=plan.theta,
                    transform_hand_to_world=plan.transform_hand_to_world,
                    theta_pregrasp=plan.theta_pregrasp,
                    path=plan.path,
                    score=float(scored.score[s]),
                    log_p_cloud=float(scored.log_p_cloud[s]),
                    log_p_image=float(scored.log_p_image[s]),
                    features=scored.features_dict(s),
                    approach=plan.approach,
                    approach_attempts=attempts,
                    **base,
                )
        timings["planning"] = time.perf_counter() - t
        reason = f"none of the {len(order)} best grasps has a collision-free pre-grasp and path from home"
        if failures:
            reason += " (" + ", ".join(f"{PATH_FAILURES[k]}: {n}" for k, n in failures.items()) + ")"
        if not attempts:  # the pre-grasp IK failed for every one: say where the best one's pre-grasp lies
            T_best = scored.transform_hand_to_world[order[0]]
            standoff = self.robot.metadata.pregrasp_standoff
            pre = self.robot.metadata.transform_pregrasp_to_world(T_best)[:3, 3]
            reason += (
                f": no pre-grasp ({standoff:.2f} m back along the approach) is reachable by IK; the best "
                f"one: {reach_check(self.robot, pre, T_best[:3, 0]).message}"
            )
        return GraspResult(
            "no_grasp",
            reason=_with_placement(reason, scored.context),
            cause="no_path",
            approach_attempts=attempts,
            **base,
        )


#: Where :meth:`GraspPlanner.plan_path` found no plan for a grasp, as counted in a no-path reason.
PATH_FAILURES = {
    "pregrasp_ik": "no pre-grasp by IK",
    "path": "no path from home to the pre-grasp",
    "straight_approach": "the straight approach in collision",
    "fingers_in_neighbour": "the open fingers in a neighbour on the straight approach",
}


def _count(failures: dict[str, int] | None, key: str) -> None:
    if failures is not None:
        failures[key] = failures.get(key, 0) + 1


#: A base this close to the support plane's height (m) and this close horizontally to a point standing on it
#: stands among the objects (a robot's own body would be where the objects are): see :func:`placement_hint`.
AMONG_OBJECTS_HEIGHT_M = 0.05
AMONG_OBJECTS_DISTANCE_M = 0.15


def placement_hint(robot: Robot, cloud: PreparedCloud) -> str | None:
    """Where the robot's placement, not the scene, is the likely reason no grasp is found: the base upside
    down or far below the target (:func:`kinematics.placement_problem` at the target's median point), or
    standing on the support among the objects (within :data:`AMONG_OBJECTS_HEIGHT_M` of its height and
    :data:`AMONG_OBJECTS_DISTANCE_M` of a point above it, as an identity ``transform_base_to_world`` in a
    frame whose origin is on the table puts it); None otherwise."""
    target = cloud.target_points
    if cloud.support_z is not None and len(target):
        target = target[target[:, 2] > cloud.support_z + SUPPORT_BAND_M]
    if len(target) == 0:
        return None
    problem = placement_problem(robot, np.median(target, axis=0))
    if problem is not None or cloud.support_z is None:
        return problem
    base = robot.transform_base_to_world[:3, 3]
    above = cloud.points[cloud.points[:, 2] > cloud.support_z + SUPPORT_BAND_M]
    near = float(np.min(np.linalg.norm(above[:, :2] - base[:2], axis=1))) if len(above) else np.inf
    if abs(base[2] - cloud.support_z) <= AMONG_OBJECTS_HEIGHT_M and near <= AMONG_OBJECTS_DISTANCE_M:
        identity = (
            " (transform_base_to_world is the identity)"
            if np.allclose(robot.transform_base_to_world, np.eye(4))
            else ""
        )
        return (
            f"the base at ({base[0]:.3f}, {base[1]:.3f}, {base[2]:.3f}) stands on the support plane among the "
            f"objects, {near:.2f} m from the nearest{identity}: place the robot beside the table, its base at the "
            "table's edge (docs/placement.md)"
        )
    return None


def _with_placement(reason: str | None, ctx) -> str | None:
    """``reason`` led by the :func:`placement_hint` of the plan context's robot and cloud, where there is one."""
    hint = placement_hint(ctx.robot, ctx.cloud)
    return reason if hint is None else f"{hint}. {reason}"


def add_table_obstacle(checker: CollisionChecker, cloud: PreparedCloud) -> bool:
    """Add the box under ``cloud``'s support surface (:func:`grasp_opt.approach.support_obstacle`) to
    ``checker`` as obstacle ``table_below``, unless there is no support plane or the robot's home would be in
    it (a robot standing under the table edge); returns whether it was added."""
    box = support_obstacle(cloud)
    if box is None:
        return False
    checker.add_box("table_below", box.half_extents, box.transform_box_to_world)
    if any(o == "table_below" for _, o in checker.check(checker.robot.theta_home).pairs):
        checker.remove("table_below")
        return False
    return True
