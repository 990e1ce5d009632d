"""Pictures of what the planner chose, from the observation alone (no simulator): the cloud with the
chosen hand, its fingertips and the arm's skeleton in 3-D, and the RGB image with the candidates."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from grasp_opt.observation import Observation, project
from grasp_opt.result import GraspResult

__all__ = ["draw_cloud_and_grasp", "draw_image_and_candidates", "save_grasp_figure"]


def _skeleton(robot, theta) -> np.ndarray:
    """World positions of the joint origins along the chain to the hand frame (for a line plot)."""
    poses = robot.all_frame_poses(theta)
    model = robot.model
    chain = []
    fid = robot.hand_frame_id
    j = model.frames[fid].parentJoint
    while j > 0:
        chain.append(j)
        j = model.parents[j]
    bodies = [f.name for f in model.frames if f.parentJoint in chain and f.name in poses]
    pts = [poses[b][:3, 3] for b in bodies]
    return np.array(pts + [robot.hand_pose(theta)[:3, 3]])


def draw_cloud_and_grasp(ax, obs: Observation, result: GraspResult, robot=None, max_points: int = 6000) -> None:
    """3-D axes: the cloud (grey, the target red), candidates (blue), the hand frame and fingertips."""
    rng = np.random.default_rng(0)
    focus = result.transform_hand_to_world[:3, 3] if result.ok else obs.target_points().mean(axis=0)
    pts = obs.points[np.linalg.norm(obs.points - focus, axis=1) < 0.4]  # the workspace around the grasp
    if len(pts) == 0:
        pts = obs.points
    sel = rng.choice(len(pts), min(max_points, len(pts)), replace=False)
    ax.scatter(*pts[sel].T, s=0.5, c="0.6", depthshade=False)
    if obs.point_mask is not None and obs.point_mask.any():
        t = obs.points[obs.point_mask]
        t = t[np.linalg.norm(t - focus, axis=1) < 0.4]
        ax.scatter(*t.T, s=1.5, c="tab:red", depthshade=False, label="target")
    if len(result.candidates):
        ax.scatter(*result.candidates.T, s=20, c="tab:blue", depthshade=False, label="candidates")
    if result.ok:
        T = result.transform_hand_to_world
        c = T[:3, 3]
        for k, col in enumerate(("tab:red", "tab:green", "tab:blue")):
            e = c + 0.08 * T[:3, k]
            ax.plot(*np.c_[c, e], c=col, lw=2)
        if robot is not None:
            tips = robot.fingertip_positions(result.theta)
            ax.scatter(*tips.T, s=30, c="k", marker="^", depthshade=False, label="fingertips")
            sk = _skeleton(robot, result.theta)
            ax.plot(*sk.T, c="tab:orange", lw=2, label="arm")
    mid, span = focus, 0.3
    ax.set(
        xlim=(mid[0] - span, mid[0] + span), ylim=(mid[1] - span, mid[1] + span), zlim=(mid[2] - span, mid[2] + span)
    )
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.view_init(elev=35, azim=-150)
    ax.legend(loc="upper left", fontsize=7)


def draw_image_and_candidates(ax, obs: Observation, result: GraspResult) -> None:
    """The RGB image (or the depth image) with candidates (blue) and the chosen hand centre (yellow)."""
    if obs.rgb is not None:
        ax.imshow(obs.rgb)
        K, T = obs.rgb_K, obs.transform_rgb_camera_to_world
    elif obs.depth is not None:
        ax.imshow(obs.depth, cmap="viridis")
        K, T = obs.K, obs.transform_camera_to_world
    else:
        ax.text(0.5, 0.5, "no image", ha="center")
        return
    inv = np.linalg.inv(T)

    def px(p):
        cam = np.atleast_2d(p) @ inv[:3, :3].T + inv[:3, 3]
        return project(cam, K)

    if len(result.candidates):
        uv = px(result.candidates)
        ax.scatter(uv[:, 0], uv[:, 1], s=25, facecolors="none", edgecolors="tab:blue", lw=1.5)
    if result.ok:
        uv = px(result.transform_hand_to_world[:3, 3])
        ax.scatter(uv[:, 0], uv[:, 1], s=120, marker="x", c="yellow", lw=3)
    ax.axis("off")


def save_grasp_figure(obs: Observation, result: GraspResult, robot, out, extra_image=None, title: str = "") -> Path:
    """A PNG: the image with candidates, the cloud with the grasp, and optionally a strip of images below."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = 2 if extra_image is not None else 1
    fig = plt.figure(figsize=(13, 5.5 * rows))
    ax1 = fig.add_subplot(rows, 2, 1)
    draw_image_and_candidates(ax1, obs, result)
    ax1.set_title("RGB: candidates (blue), chosen hand centre (yellow)", fontsize=9)
    ax2 = fig.add_subplot(rows, 2, 2, projection="3d")
    draw_cloud_and_grasp(ax2, obs, result, robot)
    ax2.set_title("point cloud (world frame) and the chosen grasp", fontsize=9)
    if extra_image is not None:
        ax3 = fig.add_subplot(rows, 1, 2)
        ax3.imshow(extra_image)
        ax3.axis("off")
        ax3.set_title("execution: pre-grasp, approach, closed, lifted, held", fontsize=9)
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=90)
    plt.close(fig)
    return out
