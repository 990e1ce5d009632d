"""The grasp score: features of the cloud around a hand configuration, and the models that score them.

Contract: depends on :mod:`grasp_opt.perception` and nothing above it. The paper's feature families
psi(R, theta) with their smooth (CasADi) twins (:mod:`~.features`), the image features and the image term
log P(y=1 | theta, I) (:mod:`~.image_features`, :mod:`~.image_term`), the learned logistic model stored as
JSON (:mod:`~.model`), the heuristic score for a robot without one (:mod:`~.heuristic`), training and
labelled-grasp datasets (:mod:`~.training`, :mod:`~.datasets`), the within-scene ranking measures
(:mod:`~.evaluation`) and the analytic wrench-space quality (:mod:`~.quality`). See docs/architecture.md.
"""
