"""Methods that end with refinement (:func:`grasp_opt.refine.refine`): another method's scored rows, the best
``n_seeds`` of them refined by the constrained optimisation of the learned score (docs/math.md).

- ``paper_refined`` (:class:`RefinedSampling`): the paper's sampling and scoring (``paper``, the workspace's
  sample budget), then refinement of the best-scored samples;
- ``geometric_refined`` (:class:`RefinedGeometric`): the rule's grasps (``geometric``, ranked by the rule's own
  priority), then refinement of its best rows. Where ``geometric`` hands over to the paper's sampler, the
  sampler's rows are refined.
- ``geometric_random_step`` (:class:`RandomStepGeometric`): a control for comparisons, not a planner to use:
  ``geometric_refined`` with each accepted step replaced by one of the same length in a random direction that
  passes the same exact re-check (``RefineConfig.step = "random"``).

Each solve's report is in ``scored.diagnostics["refinement"]``; ``refine=False`` returns the base method's rows
unchanged (the same samples, for comparisons).
"""

from __future__ import annotations

from grasp_opt.methods.candidates import Candidates
from grasp_opt.methods.family import GraspMethod, PlanContext, ScoredGrasps
from grasp_opt.methods.geometric import GeometricConfig, GeometricGrasps
from grasp_opt.methods.paper_sampling import PaperSampling
from grasp_opt.refine.neighbourhood import NeighbourhoodSizes
from grasp_opt.refine.problem import RefineOptions
from grasp_opt.refine.refinement import RefineConfig, refine

__all__ = ["RandomStepGeometric", "RefinedGeometric", "RefinedMethod", "RefinedSampling"]


class RefinedMethod(GraspMethod):
    """A base method's rows, then :func:`refine` of its ``n_seeds`` best (subclasses set :attr:`name` and
    :meth:`base`)."""

    name = "refined"

    def __init__(
        self,
        n_seeds: int = 3,
        refine: bool = True,
        sizes: NeighbourhoodSizes | None = None,
        options: RefineOptions | None = None,
        step: str = "optimised",
    ):
        self.config = RefineConfig(n_seeds, sizes or NeighbourhoodSizes(), options or RefineOptions(), step).validate()
        self.refine = refine

    @property
    def n_seeds(self) -> int:
        return self.config.n_seeds

    def base(self) -> GraspMethod:  # pragma: no cover - every subclass sets its base
        raise NotImplementedError

    def n_candidates(self, config) -> int:
        return self.base().n_candidates(config)

    def propose(self, ctx: PlanContext, candidates: Candidates) -> ScoredGrasps:
        scored = self.base().propose(ctx, candidates)
        scored.method = self.name
        if not self.refine or len(scored) == 0 or self.config.n_seeds == 0:
            return scored
        return refine(scored, self.config)


class RefinedSampling(RefinedMethod):
    """``paper_refined``: the paper's sampling, then refinement of its best samples."""

    name = "paper_refined"
    summary = "the paper's sampling, the best seeds refined by a constrained IPOPT optimisation of the learned score"

    def base(self) -> GraspMethod:
        return PaperSampling()


class RefinedGeometric(RefinedMethod):
    """``geometric_refined``: the rule's grasps, then refinement of its best rows (``geometric`` options in
    ``geometric``)."""

    name = "geometric_refined"
    summary = "the geometric rule's grasps, the best refined by a constrained IPOPT optimisation of the learned score"

    def __init__(
        self,
        n_seeds: int = 3,
        refine: bool = True,
        sizes=None,
        options=None,
        geometric: GeometricConfig | None = None,
        step: str = "optimised",
    ):
        super().__init__(n_seeds, refine, sizes, options, step)
        self.geometric = geometric

    def base(self) -> GraspMethod:
        return GeometricGrasps(self.geometric)


class RandomStepGeometric(RefinedGeometric):
    """``geometric_random_step``: the control of ``geometric_refined``, each accepted step replaced by a random one of
    the same length (:data:`~grasp_opt.refine.refinement.STEPS`)."""

    name = "geometric_random_step"
    summary = "a control: geometric_refined with each accepted step replaced by a random step of the same length"

    def __init__(self, n_seeds: int = 3, refine: bool = True, sizes=None, options=None, geometric=None):
        super().__init__(n_seeds, refine, sizes, options, geometric, step="random")
