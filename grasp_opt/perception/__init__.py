"""Perception: what the robot sees, in the world frame (metres), before any grasp is considered.

Contract: every module here depends only on :mod:`grasp_opt.errors` and its siblings, never on a score, a
method or the planner. In: depth images, point files and calibration files (:mod:`~.io`), or arrays.
Out: an :class:`~.observation.Observation` (the cloud, its camera, the optional image and target mask), the
prepared cloud (:mod:`~.cloud`: denoised points, the support plane, the spatial index), the target's
segmentation (:mod:`~.segmentation`), a camera pose from the support plane (:mod:`~.camera_pose`), and the
compiled neighbour structures the later stages query (:mod:`~.grid`, :mod:`~.proximity`).
See docs/architecture.md.
"""
