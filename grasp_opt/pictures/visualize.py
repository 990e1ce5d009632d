"""Pictures of what the planner chose, from the observation alone (no simulator).

:func:`save_grasp_figure` writes one PNG: the camera image with the candidates, a 3-D overview of the cloud
with the robot's collision geometry at the chosen configuration, a close-up of the hand on the object
(looking along the hand's lateral axis, so the fingers close in the picture plane), and, when given, the
execution strip at its own pixel size (never cropped). The robot is drawn from its collision geometry
(Pinocchio's ``robot.geom_model``, placed by ``robot.geometry_poses(theta)``, world frame): boxes,
capsules, cylinders and spheres as filled triangle meshes (:func:`robot_meshes`, shared with the browser
view :mod:`grasp_opt.pictures.viewer`).
"""

from __future__ import annotations

import textwrap
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from mpl_toolkits.mplot3d.art3d import Poly3DCollection

from grasp_opt.perception.observation import Observation, project
from grasp_opt.result import GraspResult

__all__ = [
    "GeometryMesh",
    "draw_cloud_and_grasp",
    "draw_grasp_closeup",
    "draw_image_and_candidates",
    "primitive_mesh",
    "robot_meshes",
    "save_grasp_figure",
]

FINGER_COLOUR = (0.85, 0.45, 0.05)  # the fingers (metadata finger_bodies)
HAND_COLOUR = (0.95, 0.75, 0.25)  # the rest of the hand (bodies under hand_root_body)
ARM_COLOUR = (0.45, 0.5, 0.6)


@dataclass(frozen=True)
class GeometryMesh:
    """One collision geometry as a triangle mesh in the world frame (metres)."""

    name: str
    part: str  # "finger", "hand" or "arm"
    vertices: np.ndarray  # (V, 3) world
    faces: np.ndarray  # (F, 3) vertex indices

    @property
    def colour(self) -> tuple[float, float, float]:
        return {"finger": FINGER_COLOUR, "hand": HAND_COLOUR}.get(self.part, ARM_COLOUR)


def _revolve(profile_r: np.ndarray, profile_z: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray]:
    """A closed surface of revolution about z from a profile (radius, height) running bottom to top."""
    a = np.linspace(0, 2 * np.pi, n, endpoint=False)
    rings = [np.c_[r * np.cos(a), r * np.sin(a), np.full(n, z)] for r, z in zip(profile_r, profile_z, strict=True)]
    V = np.vstack(rings)
    F = []
    for i in range(len(rings) - 1):
        for k in range(n):
            a0, a1 = i * n + k, i * n + (k + 1) % n
            b0, b1 = a0 + n, a1 + n
            F += [(a0, a1, b1), (a0, b1, b0)]
    bottom, top = len(V), len(V) + 1
    V = np.vstack([V, [0, 0, profile_z[0]], [0, 0, profile_z[-1]]])
    last = (len(rings) - 1) * n
    F += [(bottom, (k + 1) % n, k) for k in range(n)] + [(top, last + k, last + (k + 1) % n) for k in range(n)]
    return V, np.array(F)


def primitive_mesh(geometry, n: int = 16) -> tuple[np.ndarray, np.ndarray] | None:
    """Vertices (in the geometry's own frame) and triangles of a coal Box, Capsule, Cylinder or Sphere
    (axis z for the capsule and cylinder, coal's convention); None for any other shape."""
    kind = type(geometry).__name__
    if kind == "Box":
        h = np.asarray(geometry.halfSide, float)
        V = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], float) * h
        F = np.array(
            [
                (0, 1, 3),
                (0, 3, 2),
                (4, 6, 7),
                (4, 7, 5),
                (0, 4, 5),
                (0, 5, 1),
                (2, 3, 7),
                (2, 7, 6),
                (0, 2, 6),
                (0, 6, 4),
                (1, 5, 7),
                (1, 7, 3),
            ]
        )
        return V, F
    if kind == "Cylinder":
        r, h = float(geometry.radius), float(geometry.halfLength)
        return _revolve(np.array([r, r]), np.array([-h, h]), n)
    if kind in ("Capsule", "Sphere"):
        r = float(geometry.radius)
        h = float(geometry.halfLength) if kind == "Capsule" else 0.0
        t = np.linspace(-np.pi / 2, np.pi / 2, n // 2 + 1)[1:-1]  # latitudes, poles excluded
        lower, upper = t[t < 0], t[t >= 0]
        pr = np.r_[r * np.cos(lower), r * np.cos(upper)]
        pz = np.r_[-h + r * np.sin(lower), h + r * np.sin(upper)]
        V, F = _revolve(pr, pz, n)
        V[-2, 2], V[-1, 2] = -h - r, h + r  # the caps' centres become the poles
        return V, F
    return None


def robot_meshes(robot, theta, n: int = 16) -> list[GeometryMesh]:
    """Every collision geometry of ``robot`` at ``theta`` as a world-frame :class:`GeometryMesh`."""
    poses = robot.geometry_poses(theta)
    hand_bodies = _hand_bodies(robot)
    out = []
    for g, T, body, finger in zip(
        robot.geom_model.geometryObjects, poses, robot.geometry_bodies, robot.finger_geometry, strict=True
    ):
        mesh = primitive_mesh(g.geometry, n)
        if mesh is None:
            continue
        V, F = mesh
        part = "finger" if finger else ("hand" if body in hand_bodies else "arm")
        out.append(GeometryMesh(g.name, part, V @ T[:3, :3].T + T[:3, 3], F))
    return out


def _hand_bodies(robot) -> set[str]:
    """Names of the frames at or below the hand root body (the hand's links)."""
    model = robot.model
    root = robot.metadata.hand_root_body
    if not model.existFrame(root):
        return set()
    root_joint = model.frames[model.getFrameId(root)].parentJoint
    below = {root_joint}
    for j in range(root_joint + 1, model.njoints):
        if model.parents[j] in below:
            below.add(j)
    names = {f.name for f in model.frames if f.parentJoint in below and f.parentJoint != root_joint}
    return names | {root}


def _draw_meshes(ax, meshes: list[GeometryMesh], alpha: float = 0.9, edges: bool = False) -> None:
    """The meshes over the cloud (matplotlib sorts 3-D artists by one depth each, which puts points of the
    surface behind the hand on top of it; the hand is what the picture is for)."""
    ax.computed_zorder = False
    for m in meshes:
        tris = m.vertices[m.faces]
        col = Poly3DCollection(
            tris,
            facecolor=m.colour,
            alpha=alpha,
            linewidths=0.2 if edges else 0.0,
            edgecolor=(0.2, 0.2, 0.2, 0.5) if edges else None,
            zorder=3,
        )
        shade = _shading(tris)
        col.set_facecolor([(*(np.array(m.colour) * s), alpha) for s in shade])
        ax.add_collection3d(col)


def _shading(tris: np.ndarray) -> np.ndarray:
    """Lambert shading factors in [0.45, 1] of triangles under a light from above and in front."""
    n = np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0])
    n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-12)
    light = np.array([0.3, -0.4, 0.87])
    return 0.45 + 0.55 * np.abs(n @ light)


def _focus(obs: Observation, result: GraspResult) -> np.ndarray:
    if result.ok:
        return result.transform_hand_to_world[:3, 3]
    tp = obs.target_points()
    return tp.mean(axis=0) if len(tp) else obs.points.mean(axis=0)


def _scatter_cloud(ax, obs: Observation, centre, half, max_points, rng, size=0.6) -> None:
    near = np.all(np.abs(obs.points - centre) <= half, axis=1)  # inside the view cube (3-D axes do not clip)
    pts = obs.points[near]
    if len(pts) == 0:
        return
    sel = rng.choice(len(pts), min(max_points, len(pts)), replace=False)
    z = pts[sel, 2]
    ax.scatter(
        *pts[sel].T,
        s=size,
        c=z,
        cmap="Greys_r",
        vmin=z.min() - 0.3,
        vmax=z.max() + 0.05,
        depthshade=False,
        linewidths=0,
    )
    if obs.point_mask is not None and obs.point_mask.any():
        t = obs.points[obs.point_mask & near]
        if len(t):
            sel = rng.choice(len(t), min(max_points // 2, len(t)), replace=False)
            ax.scatter(*t[sel].T, s=size * 2.5, c="tab:red", depthshade=False, linewidths=0, label="target")


def _cube_limits(ax, centre, half: float) -> None:
    ax.set(
        xlim=(centre[0] - half, centre[0] + half),
        ylim=(centre[1] - half, centre[1] + half),
        zlim=(centre[2] - half, centre[2] + half),
    )
    ax.set_box_aspect((1, 1, 1), zoom=1.0)


def _axes_labels(ax) -> None:
    ax.set_xlabel("x [m]", labelpad=-2)
    ax.set_ylabel("y [m]", labelpad=-2)
    ax.set_zlabel("z [m]", labelpad=-2)
    ax.tick_params(labelsize=7, pad=0)


def draw_cloud_and_grasp(ax, obs: Observation, result: GraspResult, robot=None, max_points: int = 6000) -> None:
    """3-D overview: the cloud (grey, the target red), the candidates (blue) and, with a grasp, the robot's
    collision geometry at the chosen configuration (arm grey, hand yellow, fingers orange)."""
    rng = np.random.default_rng(0)
    focus = _focus(obs, result)
    half = 0.3
    _scatter_cloud(ax, obs, focus, half, max_points, rng)
    if len(result.candidates):
        ax.scatter(*result.candidates.T, s=14, c="tab:blue", depthshade=False, label="candidates")
    if result.ok and robot is not None:
        meshes = robot_meshes(robot, result.theta, n=12)
        # the arm only where it is inside the view box: matplotlib does not clip 3-D polygons
        lo, hi = focus - half, focus + half
        shown = [m for m in meshes if np.all((m.vertices >= lo) & (m.vertices <= hi), axis=1).mean() > 0.5]
        _draw_meshes(ax, shown, alpha=0.85)
    _cube_limits(ax, focus, half)
    _axes_labels(ax)
    ax.view_init(elev=35, azim=-150)
    if result.ok and robot is not None:
        from matplotlib.patches import Patch

        handles, _ = ax.get_legend_handles_labels()
        handles += [
            Patch(color=FINGER_COLOUR, label="fingers"),
            Patch(color=HAND_COLOUR, label="hand"),
            Patch(color=ARM_COLOUR, label="arm"),
        ]
        ax.legend(handles=handles, loc="upper left", fontsize=7, framealpha=0.8)
    else:
        ax.legend(loc="upper left", fontsize=7, framealpha=0.8)


def _view_along(v: np.ndarray) -> tuple[float, float]:
    """matplotlib (elev, azim) in degrees of a camera placed along unit ``v`` from the centre."""
    v = v / np.linalg.norm(v)
    return float(np.degrees(np.arcsin(np.clip(v[2], -1, 1)))), float(np.degrees(np.arctan2(v[1], v[0])))


def draw_grasp_closeup(ax, obs: Observation, result: GraspResult, robot, half: float | None = None) -> None:
    """Close-up of the chosen grasp: the hand's geometry (fingers orange) on the cloud within ``half`` of the
    hand centre, the approach axis (red arrow) and the fingertips (black), seen along the hand's lateral axis
    from the camera's side (tilted 25 degrees down), so that the fingers close in the picture plane."""
    T = result.transform_hand_to_world
    c = T[:3, 3]
    tips = robot.fingertip_positions(result.theta)
    if half is None:  # the hand's own size: its fingertips' spread, with a margin
        half = max(0.05, 1.05 * float(np.linalg.norm(tips - c, axis=1).max()))
    rng = np.random.default_rng(1)
    _scatter_cloud(ax, obs, c, half, 5000, rng, size=2.0)
    meshes = [m for m in robot_meshes(robot, result.theta, n=20) if m.part != "arm"]
    _draw_meshes(ax, meshes, alpha=0.75, edges=True)
    ax.scatter(*tips.T, s=22, c="k", marker="o", depthshade=False, label="fingertips")
    a = T[:3, 0]
    start = c - 0.08 * a
    ax.quiver(*start, *(0.07 * a), color="tab:red", lw=2, arrow_length_ratio=0.25, label="approach")
    lateral = T[:3, 2]
    cam = obs.transform_camera_to_world[:3, 3]
    if lateral @ (cam - c) < 0:
        lateral = -lateral
    view = lateral + np.array([0, 0, 0.47])  # ~25 degrees from above
    elev, azim = _view_along(view)
    ax.view_init(elev=elev, azim=azim)
    _cube_limits(ax, c, half)
    _axes_labels(ax)
    ax.legend(loc="upper left", fontsize=7, framealpha=0.8)


def draw_image_and_candidates(ax, obs: Observation, result: GraspResult) -> str:
    """The RGB image (or else the depth image, in metres) with the candidates (blue circles) and the chosen
    hand centre (yellow cross); returns what it shows: ``"rgb"``, ``"depth"`` or ``"none"``."""
    if obs.rgb is not None:
        ax.imshow(obs.rgb)
        K, T = obs.rgb_K, obs.transform_rgb_camera_to_world
        shown = "rgb"
    elif obs.depth is not None:
        T_c = obs.transform_camera_to_world
        target = obs.target_points()
        lo = hi = None  # colour range: the workspace around the target, not the far wall
        if len(target):
            mid = float(np.median((target - T_c[:3, 3]) @ T_c[:3, 2]))
            lo, hi = mid - 0.35, mid + 0.35
        elif obs.n_points:
            lo, hi = np.percentile((obs.points - T_c[:3, 3]) @ T_c[:3, 2], [1, 90])
        im = ax.imshow(np.where(obs.depth > 0, obs.depth, np.nan), cmap="viridis", vmin=lo, vmax=hi)
        ax.figure.colorbar(im, ax=ax, fraction=0.035, pad=0.01, label="depth [m]")
        K, T = obs.K, obs.transform_camera_to_world
        shown = "depth"
    else:
        ax.text(0.5, 0.5, "no image in the observation", ha="center", transform=ax.transAxes)
        ax.axis("off")
        return "none"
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
    return shown


def save_grasp_figure(
    obs: Observation, result: GraspResult, robot, out, extra_image=None, title: str = "", dpi: int = 100
) -> Path:
    """A PNG: the image with the candidates, the 3-D overview with the robot, the close-up of the grasp (only
    when there is one), and ``extra_image`` (the execution strip) below at its own pixel size."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    strip = None if extra_image is None else np.asarray(extra_image)
    width_in = max(15.0, (strip.shape[1] + 20) / dpi if strip is not None else 0.0)
    top_h = 4.6
    why = [] if result.ok else textwrap.wrap(f"no grasp: {result.reason}", int(width_in * 13))
    head = (0.35 if title else 0.05) + 0.2 * len(why)
    strip_h = 0.0 if strip is None else strip.shape[0] / dpi + 0.4
    height_in = head + top_h + strip_h + 0.05
    fig = plt.figure(figsize=(width_in, height_in))

    def box(x0_in, y0_in, w_in, h_in):  # inches from the top left -> figure fractions
        return [x0_in / width_in, 1 - (y0_in + h_in) / height_in, w_in / width_in, h_in / height_in]

    panels = 3 if result.ok and robot is not None else 2
    pw = width_in / panels
    ax1 = fig.add_axes(box(0.1, head + 0.3, pw - 0.2, top_h - 0.4))
    shown = draw_image_and_candidates(ax1, obs, result)
    what = {"rgb": "RGB image", "depth": "depth image [m]", "none": "no image"}[shown]
    if result.ok:
        ax1.set_title(f"{what}: candidates (blue), chosen hand centre (yellow)", fontsize=9)
    else:
        ax1.set_title(f"{what}: candidates (blue); no grasp chosen", fontsize=9)
    ax2 = fig.add_axes(box(pw, head + 0.15, pw, top_h - 0.35), projection="3d")
    draw_cloud_and_grasp(ax2, obs, result, robot)
    if result.ok:
        ax2.set_title("cloud (world frame) and the robot at the chosen grasp", fontsize=9)
    else:
        ax2.set_title("cloud (world frame) and the candidates; no grasp chosen", fontsize=9)
    if panels == 3:
        ax3 = fig.add_axes(box(2 * pw, head + 0.15, pw, top_h - 0.35), projection="3d")
        draw_grasp_closeup(ax3, obs, result, robot)
        ax3.set_title("close-up of the chosen grasp, along the hand's lateral axis", fontsize=9)
    if strip is not None:
        h_in = strip.shape[0] / dpi
        w_in = strip.shape[1] / dpi
        ax4 = fig.add_axes(box((width_in - w_in) / 2, head + top_h + 0.35, w_in, h_in))
        ax4.imshow(strip, interpolation="none")
        ax4.axis("off")
        ax4.set_title("execution: pre-grasp, end of approach, closed, lifted, held", fontsize=9)
    if title:
        fig.suptitle(title, fontsize=11, y=1 - 0.05 / height_in, va="top")
    for k, line in enumerate(why):  # the planner's reason, in full
        y = 1 - ((0.4 if title else 0.1) + 0.2 * k) / height_in
        fig.text(0.5, y, line, ha="center", va="top", fontsize=9, color="firebrick")
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=dpi)
    plt.close(fig)
    return out
