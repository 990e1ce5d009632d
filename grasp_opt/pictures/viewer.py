"""An interactive 3-D view in the browser (viser): the observation's cloud, the candidate hand centres and the
chosen hand, drawn from the robot's collision geometry (:func:`grasp_opt.pictures.visualize.robot_meshes`).

viser is an optional extra: ``pip install grasp-opt[view]``. Everything is in the world frame, metres.
``grasp-opt view --robot NAME --scene KIND --seed N`` plans on a simulated scene and serves this view on
localhost; :func:`show_grasp` serves it for any observation and result (a real robot's, too).
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from grasp_opt.errors import GraspOptError
from grasp_opt.perception.observation import Observation
from grasp_opt.pictures.visualize import robot_meshes
from grasp_opt.result import GraspResult

__all__ = ["ViewerUnavailableError", "show_grasp"]

MAX_CLOUD_POINTS = 60000  # points sent to the browser (a random subset of larger clouds)


class ViewerUnavailableError(GraspOptError, ImportError):
    """viser, the browser viewer's library, is not installed."""


def _viser():
    try:
        import viser
    except ImportError as exc:
        raise ViewerUnavailableError(
            f"the 3-D view needs viser, which is not installed ({exc}); install it with "
            "`pip install grasp-opt[view]` (or `pip install viser`)"
        ) from exc
    return viser


def _rgb255(colour) -> tuple[int, int, int]:
    return tuple(int(round(255 * c)) for c in colour)


def show_grasp(
    obs: Observation,
    result: GraspResult,
    robot=None,
    host: str = "127.0.0.1",
    port: int = 8080,
    title: str = "",
    seed: int = 0,
):
    """Start a viser server on ``host:port`` showing the cloud (grey by height, the target red), the candidates
    (blue), the robot's geometry at the chosen configuration (arm grey, hand yellow, fingers orange, the hand
    frame's axes: approach red, closing green, lateral blue) and a panel with the result; returns the server
    (``server.stop()`` ends it). Without a grasp the panel gives the planner's reason."""
    viser = _viser()

    server = viser.ViserServer(host=host, port=port, label="grasp-opt", verbose=False)
    scene = server.scene
    rng = np.random.default_rng(seed)
    pts = obs.points
    mask = obs.point_mask if obs.point_mask is not None else np.zeros(len(pts), bool)
    if len(pts) > MAX_CLOUD_POINTS:
        keep = rng.choice(len(pts), MAX_CLOUD_POINTS, replace=False)
        pts, mask = pts[keep], mask[keep]
    z = pts[:, 2]
    grey = np.clip((z - np.percentile(z, 2)) / max(np.ptp(z), 1e-6), 0, 1) * 140 + 90
    colours = np.repeat(grey[:, None], 3, axis=1).astype(np.uint8)
    colours[mask] = (220, 40, 40)
    scene.add_point_cloud("/cloud", pts.astype(np.float32), colours, point_size=0.004, point_shape="circle")
    if len(result.candidates):
        scene.add_point_cloud(
            "/candidates", result.candidates.astype(np.float32), (30, 100, 230), point_size=0.015, point_shape="circle"
        )
    focus = (
        result.transform_hand_to_world[:3, 3]
        if result.ok
        else (obs.target_points().mean(axis=0) if mask.any() else pts.mean(axis=0))
    )
    if result.ok and robot is not None:
        for m in robot_meshes(robot, result.theta, n=24):
            scene.add_mesh_simple(
                f"/robot/{m.part}/{m.name}",
                m.vertices.astype(np.float32),
                m.faces.astype(np.uint32),
                color=_rgb255(m.colour),
                opacity=0.55 if m.part == "arm" else None,
            )
        T = result.transform_hand_to_world

        x, y, zq, w = Rotation.from_matrix(T[:3, :3]).as_quat()
        scene.add_frame("/hand_frame", axes_length=0.06, axes_radius=0.003, wxyz=(w, x, y, zq), position=T[:3, 3])
        tips = robot.fingertip_positions(result.theta)
        scene.add_point_cloud("/fingertips", tips.astype(np.float32), (10, 10, 10), point_size=0.012)
    lines = [f"### {title or 'grasp-opt'}", ""]
    if result.ok:
        c = result.transform_hand_to_world[:3, 3]
        lines += [
            f"**grasp** ({result.method_used}) at ({c[0]:.3f}, {c[1]:.3f}, {c[2]:.3f}) m, score {result.score:.3f}",
            f"{result.n_feasible} of {result.n_samples} samples feasible; {len(result.candidates)} candidates",
        ]
    else:
        lines += [f"**no grasp** ({result.method_used}): {result.reason}"]
    lines += ["", "cloud: grey by height, target red; candidates blue; arm grey, hand yellow, fingers orange"]
    server.gui.add_markdown("\n".join(lines))
    cam = obs.transform_camera_to_world[:3, 3]
    server.initial_camera.position = tuple(float(v) for v in focus + 0.6 * (cam - focus))
    server.initial_camera.look_at = tuple(float(v) for v in focus)
    server.initial_camera.up = (0.0, 0.0, 1.0)
    return server
