"""Pictures of what the planner chose: static figures (:mod:`~.visualize`, matplotlib) and the browser view
(:mod:`~.viewer`, viser, the ``view`` extra).

Contract: the top of the stack: reads an :class:`~grasp_opt.perception.observation.Observation` and a
:class:`~grasp_opt.result.GraspResult`; nothing in grasp_opt imports it. See docs/architecture.md.
"""
