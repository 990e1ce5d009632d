"""The planner facade: :class:`GraspPlanner` turns an :class:`Observation` into a :class:`GraspResult`.

``method="paper"`` (Saxena, Wong & Ng 2008): candidate hand centres from the image classifier (or the
cloud), random sampling of likely configurations around them, and the argmax over the samples of
log P(y=1 | theta, R) + log P(y=1 | theta, I). The chosen grasp must also have a plan: a pre-grasp (the hand
backed off by the metadata's stand-off along -approach) reachable by IK, a joint-space path from the
robot's home to it and the straight approach, all clear of the cloud; samples are tried best first.
Everything uses the cloud denoised by :func:`grasp_opt.cloud.prepare_cloud`; collision checks use
``collision_margin`` for the non-finger links, and check the fingers (with no margin) only along the path
from home, since at the grasp they are meant to touch the object.

``method="image_only"`` (the paper's 2-D baseline, Saxena et al. 2006): the hand centre at the best image
point, approaching along the camera ray through it, the rotation about the approach the first of eight
that IK reaches clear of the cloud, fingers at the middle of their pre-shape ranges; no 3-D features.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from grasp_opt.candidates import ImageTerm, select_candidates
from grasp_opt.cloud import prepare_cloud
from grasp_opt.errors import ModelFileError, PlannerInputError
from grasp_opt.features import HandGeometry, compute_features, feature_names
from grasp_opt.model import GraspModel, default_model_path
from grasp_opt.observation import Observation
from grasp_opt.result import GraspResult
from grasp_opt.sampler import SamplerConfig, _orthonormal, sample_configurations
from kinematics import CollisionChecker, Robot, solve_ik

__all__ = ["GraspPlanner", "PlannerConfig"]

METHODS = ("paper", "image_only")


@dataclass(frozen=True)
class PlannerConfig:
    n_candidates: int = 12
    n_samples: int = 240  # the default budget: sampling attempts
    collision_margin: float = 0.005  # [m] non-finger links vs the cloud
    octree_resolution: float = 0.01  # [m]
    path_checks: int = 15  # configurations checked along the home -> pre-grasp joint path
    max_plan_attempts: int = 8  # best samples tried for a plan
    fingers_clear_at_grasp: bool = False  # also keep the open fingers out of the (denoised) cloud at the grasp
    sampler: SamplerConfig = field(default_factory=SamplerConfig)


class GraspPlanner:
    """Plans grasps for ``robot`` (its ``transform_base_to_world`` must be where the robot stands).

    ``model``: a :class:`GraspModel`, a path to a model JSON, or None for the shipped default of a built-in
    robot.
    """

    def __init__(self, robot: Robot, model: GraspModel | str | Path | None = None, config: PlannerConfig | None = None):
        self.robot = robot
        self.config = config or PlannerConfig()
        if model is None:
            path = default_model_path(robot.name)
            if not path.is_file():
                raise ModelFileError(
                    f"no shipped model for robot {robot.name!r} ({path}); train one with `grasp-opt dataset` and "
                    "`grasp-opt train` (docs/training.md) and pass it as model=..."
                )
            model = GraspModel.load(path)
        elif not isinstance(model, GraspModel):
            model = GraspModel.load(model)
        self.model = model
        self.hand = HandGeometry.from_robot(robot)
        names = feature_names(self.hand.n_directions)
        if model.grasp_score.feature_names != names:
            raise ModelFileError(
                f"the model's grasp score has {len(model.grasp_score.feature_names)} features, {robot.name} needs "
                f"{len(names)} ({self.hand.n_directions} closing directions): it was trained for another hand"
            )

    # ------------------------------------------------------------------ API
    def plan(self, observation: Observation, seed: int = 0, budget: int | None = None, method: str = "paper"):
        """Plan a grasp; never raises for "no grasp found" (``status == "no_grasp"`` with a reason)."""
        if not isinstance(observation, Observation):
            raise PlannerInputError(
                f"observation must be a grasp_opt.Observation; got {type(observation).__name__} "
                "(build one with Observation.from_depth / from_points / load)"
            )
        if method not in METHODS:
            raise PlannerInputError(f"method must be one of {METHODS}; got {method!r}")
        n = self.config.n_samples if budget is None else budget
        if not isinstance(n, int | np.integer) or n < 1:
            raise PlannerInputError(f"budget must be a positive number of samples; got {budget!r}")
        if not isinstance(seed, int | np.integer):
            raise PlannerInputError(f"seed must be an integer; got {seed!r}")
        rng = np.random.default_rng(int(seed))
        timings: dict[str, float] = {}
        t = time.perf_counter()
        prepared = prepare_cloud(observation)
        index = prepared.index
        checker = clearance_checker(
            self.robot, prepared.points, self.config, include_fingers=self.config.fingers_clear_at_grasp
        )
        path_checker = clearance_checker(self.robot, None, self.config, include_fingers=True, obstacles_from=checker)
        image = ImageTerm(observation, self.model.image_classifier)
        timings["preprocess"] = time.perf_counter() - t
        t = time.perf_counter()
        k = 3 if method == "image_only" else self.config.n_candidates
        cands = select_candidates(
            observation, index, image, k, rng, points=prepared.points, support_z=prepared.support_z
        )
        timings["candidates"] = time.perf_counter() - t
        base = dict(method=method, candidates=cands.points, candidate_source=cands.source)
        if method == "image_only":
            return self._image_only(observation, checker, path_checker, image, cands, timings, base)
        t = time.perf_counter()
        samples = sample_configurations(self.robot, index, checker, cands, int(n), rng, self.config.sampler)
        timings["sampling"] = time.perf_counter() - t
        base.update(n_samples=samples.attempted, n_feasible=len(samples), rejected=dict(samples.rejected))
        if len(samples) == 0:
            return GraspResult("no_grasp", reason=_no_sample_reason(samples), timings=timings, **base)
        t = time.perf_counter()
        F = compute_features(
            index, samples.transform_hand_to_world[:, :3, 3], samples.transform_hand_to_world[:, :3, :3],
            samples.directions, self.hand, samples.fingertips,
        )  # fmt: skip
        timings["features"] = time.perf_counter() - t
        t = time.perf_counter()
        lp_cloud = self.model.grasp_score.log_prob(F)
        lp_image = image.log_prob(samples.transform_hand_to_world[:, :3, 3])
        total = lp_cloud + lp_image
        timings["score"] = time.perf_counter() - t
        t = time.perf_counter()
        order = np.argsort(-total, kind="stable")
        names = self.model.grasp_score.feature_names
        for rank, s in enumerate(order[: self.config.max_plan_attempts]):
            plan = self._plan_path(checker, path_checker, samples.theta[s], seed + rank)
            if plan is not None:
                timings["planning"] = time.perf_counter() - t
                return GraspResult(
                    "ok", theta=samples.theta[s], transform_hand_to_world=samples.transform_hand_to_world[s],
                    theta_pregrasp=plan[0], path=plan[1], score=float(total[s]), log_p_cloud=float(lp_cloud[s]),
                    log_p_image=float(lp_image[s]), features=dict(zip(names, map(float, F[s]), strict=True)),
                    timings=timings, **base,
                )  # fmt: skip
        timings["planning"] = time.perf_counter() - t
        return GraspResult(
            "no_grasp",
            reason=f"none of the {min(len(order), self.config.max_plan_attempts)} best grasps has a collision-free "
            "pre-grasp and path from home",
            timings=timings,
            **base,
        )

    # ------------------------------------------------------------------ helpers
    def _plan_path(self, checker: CollisionChecker, path_checker: CollisionChecker, theta: np.ndarray, seed: int):
        """(theta_pregrasp, path) or None: pre-grasp IK, home -> pre-grasp (every link, ``path_checker``) and
        the approach (``checker``) clear of the cloud."""
        r = self.robot
        T = r.hand_pose(theta)
        T_pre = T.copy()
        T_pre[:3, 3] -= r.metadata.pregrasp_standoff * T[:3, 0]
        ik = solve_ik(r, T_pre, hand=theta[r.n_arm :], theta_init=theta, seed=seed, max_restarts=2,
                      position_tolerance=1e-3, rotation_tolerance=1e-2)  # fmt: skip
        if not ik.success:
            return None
        pre = ik.theta
        home = r.theta_home.copy()
        home[r.n_arm :] = theta[r.n_arm :]
        for s in np.linspace(0.0, 1.0, self.config.path_checks):
            if path_checker.check(home + s * (pre - home), stop_at_first=True).in_collision:
                return None
        for s in np.linspace(0.0, 1.0, 5):  # the straight approach
            if checker.check(pre + s * (theta - pre), stop_at_first=True).in_collision:
                return None
        return pre, np.stack([home[: r.n_arm], pre[: r.n_arm]])

    def _image_only(self, obs, checker, path_checker, image, cands, timings, base) -> GraspResult:
        t = time.perf_counter()
        r = self.robot
        meta = r.metadata
        hand = np.array([np.mean(meta.preshape.get(d.name, (d.open, d.open))) for d in meta.hand_dofs])
        tries = 0
        for i in np.argsort(-cands.log_p_image, kind="stable"):
            p = cands.points[i]
            a = p - obs.camera_position
            a /= np.linalg.norm(a)
            for psi in np.arange(8) * np.pi / 4:
                tries += 1
                T = np.eye(4)
                T[:3, :3] = _orthonormal(a, psi)
                T[:3, 3] = p
                ik = solve_ik(r, T, hand=hand, seed=tries, max_restarts=2, position_tolerance=1e-3,
                              rotation_tolerance=2e-2, rotation_weight=1.0 if r.n_arm >= 6 else 0.3)  # fmt: skip
                if np.linalg.norm(r.hand_pose(ik.theta)[:3, 3] - p) > 0.005:
                    continue
                if checker.check(ik.theta, stop_at_first=True).in_collision:
                    continue
                plan = self._plan_path(checker, path_checker, ik.theta, tries)
                if plan is None:
                    continue
                timings["planning"] = time.perf_counter() - t
                lp = float(image.log_prob(r.hand_pose(ik.theta)[:3, 3][None])[0])
                return GraspResult(
                    "ok", theta=ik.theta, transform_hand_to_world=r.hand_pose(ik.theta), theta_pregrasp=plan[0],
                    path=plan[1], score=lp, log_p_cloud=0.0, log_p_image=lp, timings=timings, n_samples=tries,
                    n_feasible=1, **base,
                )  # fmt: skip
        timings["planning"] = time.perf_counter() - t
        return GraspResult("no_grasp", reason="no image candidate is reachable clear of the cloud", timings=timings,
                           n_samples=tries, **base)  # fmt: skip


def clearance_checker(
    robot: Robot,
    cloud: np.ndarray | None,
    config: PlannerConfig | None = None,
    include_fingers: bool = False,
    obstacles_from: CollisionChecker | None = None,
) -> CollisionChecker:
    """``robot``'s non-finger links (and the fingers, with no margin, when ``include_fingers``) against a
    denoised cloud, with the clearance margin. At the grasp the fingers are left out: they are meant to touch
    the object (the learned score judges how). ``obstacles_from`` reuses another checker's cloud octree
    instead of building one from ``cloud``."""
    config = config or PlannerConfig()
    fingers = set(robot.metadata.finger_bodies)
    margins = {b: (0.0 if b in fingers else config.collision_margin) for b in set(robot.geometry_bodies)}
    checker = CollisionChecker(robot, link_margins=margins, include_fingers=include_fingers)
    if obstacles_from is not None:
        checker.add_obstacles_from(obstacles_from)
    else:
        checker.add_point_cloud("cloud", cloud, config.octree_resolution)
    return checker


def _no_sample_reason(samples) -> str:
    if samples.attempted == 0:
        return "no candidate hand centre: the target mask selects no 3-D point (dark, occluded or out of view)"
    r = samples.rejected
    return (
        f"none of {samples.attempted} sampled configurations is feasible: {r.get('ik', 0)} unreachable (IK), "
        f"{r.get('support', 0)} into the support, {r.get('gap', 0)} too far from the object, "
        f"{r.get('collision', 0)} in collision"
    )
