"""The one episode: scene -> observe -> plan -> execute -> record (docs/architecture.md).

The demo, every benchmark and the labelling run this sequence and nothing else:

    ep = Episode.start("wam_barrett", "single", seed=3, object_class="ball")   # scene + sensors
X
    outcome = ep.execute(mode="arm")                                          # the harness
    row = ep.record()                                                         # one flat, JSON-ready row

The planner sees only the :class:`~grasp_opt.Observation`; the ground truth stays here, for the record.
The target is found by the planner's own segmenter by default (``target="segmented"``: the user's click on
the target, emulated by the visible target pixel nearest its centroid, names a cluster of
:func:`grasp_opt.segment`); ``target="oracle"`` hands the planner the ground-truth mask instead. Records say
which (``target``) and how the segmentation went (``segmentation``).
Labelling uses the same steps with the planner's scored configurations (:meth:`Episode.score`) and executes
several of them (:meth:`Episode.execute` with a given plan).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from grasp_opt import (
    DEFAULT_METHOD,
    GraspModel,
    GraspPlan,
    GraspPlanner,
    GraspResult,
    Observation,
    PlannerConfig,
    ScoredGrasps,
    Segmentation,
    segment,
    with_target,
)
from kinematics import Robot
from sim.errors import SimError
from sim.harness import TrialConfig, TrialOutcome, run_trial
from sim.scene import GroundTruth, Scene, make_scene

__all__ = ["TARGET_SOURCES", "Episode", "click_pixel", "run_episode", "target_observation"]

#: How an episode's planner learns which object is the target (see the module docstring).
TARGET_SOURCES = ("segmented", "oracle")


def click_pixel(mask: np.ndarray) -> tuple[int, int] | None:
    """The ``(u, v)`` pixel of ``mask`` nearest its centroid (a user's click on the object), None if empty."""
    v, u = np.nonzero(mask)
    if len(u) == 0:
        return None
    k = int(np.argmin((u - u.mean()) ** 2 + (v - v.mean()) ** 2))
    return int(u[k]), int(v[k])


def _check_target(target: str) -> None:
    if target not in TARGET_SOURCES:
        raise SimError(f"target must be one of {', '.join(TARGET_SOURCES)}; got {target!r}")


def target_observation(
    obs: Observation, truth: GroundTruth, target: str = "segmented"
) -> tuple[Observation, Segmentation | None]:
    """The observation the planner gets, its mask from ``target`` (:data:`TARGET_SOURCES`): ``"oracle"``, the
    ground-truth mask as observed; ``"segmented"``, the cluster :func:`grasp_opt.segment` finds at the click
    (:func:`click_pixel` of the true mask), or no mask where it finds none. Returns it with the segmentation."""
    _check_target(target)
    if target == "oracle":
        return obs, None
    bare = replace(obs, mask=None)
    click = click_pixel(truth.target_mask())
    seg = segment(bare, click) if click is not None else None
    return (with_target(bare, seg) if seg is not None and seg.ok else bare), seg


@dataclass
class Episode:
    """One scene and what happened in it. ``timings`` (s) per step: scene, observe, plan, execute."""

    scene: Scene
    observation: Observation
    truth: GroundTruth
    result: GraspResult | None = None
    outcome: TrialOutcome | None = None
    mode: str | None = None
    timings: dict[str, float] = field(default_factory=dict)
    target_source: str = "oracle"
    segmentation: Segmentation | None = None
    _planner: GraspPlanner | None = field(default=None, repr=False)

    # ------------------------------------------------------------------ steps
    @classmethod
    def start(
        cls,
        robot: str | Robot,
        kind: str = "single",
        seed: int = 0,
        observe_seed: int | None = None,
        target: str = "segmented",
        **scene_options,
    ) -> Episode:
        """Build and settle the scene (``sim.make_scene(kind, robot, seed, **scene_options)``), observe it with
        the simulated depth and RGB cameras (noise seeded by ``observe_seed``, default the scene's) and give the
        observation its target mask from ``target`` (:data:`TARGET_SOURCES`). A segmentation that finds no
        target leaves the observation without a mask (``segmentation.status`` says why)."""
        _check_target(target)
        t = time.perf_counter()
        scene = make_scene(kind, robot, seed=seed, **scene_options)
        t_scene = time.perf_counter() - t
        t = time.perf_counter()
        obs, truth = scene.observe(seed=observe_seed)
        timings = {"scene": t_scene, "observe": time.perf_counter() - t}
        t = time.perf_counter()
        obs, seg = target_observation(obs, truth, target)
        timings["segment"] = time.perf_counter() - t
        return cls(scene, obs, truth, timings=timings, target_source=target, segmentation=seg)

    def planner(self, model: GraspModel | str | Path | None = None, config: PlannerConfig | None = None):
        """The planner for this scene's robot (made once; ``model``/``config`` only count the first time)."""
        if self._planner is None:
            self._planner = GraspPlanner(self.scene.robot, model=model, config=config)
        return self._planner

    def score(self, seed: int | None = None, budget: int | None = None, method: str = DEFAULT_METHOD, **planner_kw):
        """The planner's scored, checked configurations (:meth:`GraspPlanner.score`; ``method`` defaults to its
        default, :data:`grasp_opt.DEFAULT_METHOD`)."""
        t = time.perf_counter()
        scored = self.planner(**planner_kw).score(self.observation, self._seed(seed), budget, method)
        self.timings["score"] = time.perf_counter() - t
        return scored

    def plan(self, seed: int | None = None, budget: int | None = None, method: str = DEFAULT_METHOD, **planner_kw):
        """Plan a grasp (:meth:`GraspPlanner.plan`; ``seed`` defaults to the scene's, ``method`` to the planner's
        default, :data:`grasp_opt.DEFAULT_METHOD`)."""
        t = time.perf_counter()
        self.result = self.planner(**planner_kw).plan(self.observation, self._seed(seed), budget, method)
        self.timings["plan"] = time.perf_counter() - t
        return self.result

    def plan_path(self, scored: ScoredGrasps, theta, seed: int = 0) -> GraspPlan | None:
        """A plan for one of ``scored``'s configurations (or a perturbed one), or None."""
        return self.planner().plan_path(scored, theta, seed)

    def execute(
        self,
        plan: GraspPlan | None = None,
        mode: str = "arm",
        config: TrialConfig | None = None,
        strip_path=None,
    ) -> TrialOutcome:
        """Execute ``plan`` (default: the planned grasp's) in the harness; the outcome is kept only for the
        planned grasp."""
        own = plan is None
        if own:
            if self.result is None or self.result.plan is None:
                raise SimError("nothing to execute: plan() found no grasp (check result.reason) or was not called")
            plan = self.result.plan
        t = time.perf_counter()
        outcome = run_trial(self.scene, plan, mode=mode, config=config, strip_path=strip_path)
        if own:
            self.outcome, self.mode = outcome, mode
            self.timings["execute"] = time.perf_counter() - t
        return outcome

    # ------------------------------------------------------------------ record
    @property
    def target(self):
        return self.truth.objects[self.truth.target]

    def record(self) -> dict:
        """A flat row: the scene, the plan (the paper's "prediction": a grasp and a plan were returned) and
        the outcome (``failure_reason`` ``no_grasp`` when nothing was planned)."""
        res, out = self.result, self.outcome
        row = {
            "scene": self.scene.kind,
            "class": self.target.object_class,
            "size": self.target.size_class,
            "mass_kg": float(self.target.mass),
            "seed": int(self.scene.seed),
            "robot": self.scene.robot.name,
            "method": res.method if res is not None else None,
            "prediction": bool(res is not None and res.ok),
            "plan_reason": None if res is None else res.reason,
            "score": None if res is None or not res.ok else float(res.score),
            "mode": self.mode,
            "success": bool(out is not None and out.success),
            "strict_success": bool(out is not None and out.strict_success),
            "robust_success": bool(out is not None and out.robust_success),
            "failure_reason": out.failure_reason if out is not None else ("no_grasp" if not (res and res.ok) else None),
        }
        if res is not None:
            row["plan_timings"] = dict(res.timings)
        if out is not None:
            row.update(
                lift_height=out.lift_height,
                slip_translation=out.slip_translation,
                slip_rotation_deg=out.slip_rotation_deg,
                hold_penetration=out.hold_penetration,
                grasp_family=out.grasp_family,
                disturbance={k: [float(x) if np.isfinite(x) else None for x in v] for k, v in out.disturbance.items()},
            )
            for k in ("hand_position_error", "hand_rotation_error_deg", "approach_fraction", "guard_stopped"):
                if hasattr(out, k):
                    row[k] = getattr(out, k)
        row["target"] = self.target_source
        if self.target_source == "segmented":
            row["segmentation"] = self._segmentation_record()
        row["timings"] = dict(self.timings)
        row["plan_s"] = self.timings.get("plan", float("nan"))
        return row

    def _segmentation_record(self) -> dict:
        """The segmentation's status and its overlap with the ground-truth target mask (IoU on the depth grid)."""
        seg = self.segmentation
        if seg is None:
            return {"status": "no_click", "iou": 0.0}
        truth = self.truth.target_mask()
        union = int(np.count_nonzero(truth | seg.mask)) if seg.mask is not None else 0
        inter = int(np.count_nonzero(truth & seg.mask)) if seg.mask is not None else 0
        return {"status": seg.status, "iou": inter / union if union else 0.0, "points": seg.n_target_points}

    def _seed(self, seed: int | None) -> int:
        return int(self.scene.seed if seed is None else seed)


def run_episode(
    robot: str | Robot,
    kind: str = "single",
    seed: int = 0,
    method: str = DEFAULT_METHOD,
    mode: str | None = "arm",
    model: GraspModel | str | Path | None = None,
    budget: int | None = None,
    planner_config: PlannerConfig | None = None,
    trial_config: TrialConfig | None = None,
    strip_path=None,
    target: str = "segmented",
    **scene_options,
) -> Episode:
    """The whole sequence; ``mode=None`` stops after planning. Returns the :class:`Episode` (see ``record``)."""
    ep = Episode.start(robot, kind, seed, target=target, **scene_options)
    ep.plan(seed=seed, budget=budget, method=method, model=model, config=planner_config)
    if mode is not None and ep.result.ok:
        ep.execute(mode=mode, config=trial_config, strip_path=strip_path)
    return ep
