"""Simulated sensors: a SwissRanger-like time-of-flight depth camera and a registered RGB camera.

Depth camera (defaults from the paper): 176 x 144 pixels, 47.5 x 39.6 degree field of view, 8 m range,
Gaussian depth noise with sigma 2 cm on the z-depth, no return from dark surfaces (luminance of the surface
colour below ``dark_threshold``) nor from surfaces seen at grazing angles (angle between the ray and the
surface normal above ``grazing_threshold_deg``). Rays are cast with ``mj_multiRay`` through pixel centres.
Robot geometry (geom group :data:`ROBOT_GROUP`) is invisible to the depth camera: the standard robot
self-filter of a real system, which removes the robot's own points using its known model.

RGB camera: rendered offscreen by MuJoCo on the CPU, pinhole intrinsics from its vertical field of view,
mounted ``baseline`` metres along the depth camera's x axis with the same orientation.

Camera frames follow OpenCV (x right, y down, z forward).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sim.errors import SimError

__all__ = ["ROBOT_GROUP", "DepthCameraConfig", "DepthFrame", "RgbCameraConfig", "capture_depth", "intrinsics"]

#: Geom group of robot geometry (the depth camera's self-filter ignores it); objects and scene are group 0.
ROBOT_GROUP = 2


@dataclass(frozen=True)
class DepthCameraConfig:
    width: int = 176
    height: int = 144
    hfov_deg: float = 47.5
    vfov_deg: float = 39.6
    max_range: float = 8.0  # [m]
    noise_sigma: float = 0.02  # [m], on the z-depth
    dark_threshold: float = 0.15  # surface luminance (0..1) below which there is no return
    grazing_threshold_deg: float = 80.0  # ray-to-normal angle above which there is no return

    def validate(self) -> DepthCameraConfig:
        if self.width < 2 or self.height < 2:
            raise SimError(f"depth camera must be at least 2x2 pixels; got {self.width}x{self.height}")
        if not (0 < self.hfov_deg < 180 and 0 < self.vfov_deg < 180):
            raise SimError("depth camera fields of view must be in (0, 180) degrees")
        if self.noise_sigma < 0 or self.max_range <= 0:
            raise SimError("noise_sigma must be >= 0 and max_range > 0 (metres)")
        return self

    @property
    def K(self) -> np.ndarray:
        fx = (self.width / 2) / np.tan(np.radians(self.hfov_deg) / 2)
        fy = (self.height / 2) / np.tan(np.radians(self.vfov_deg) / 2)
        return np.array([[fx, 0, (self.width - 1) / 2], [0, fy, (self.height - 1) / 2], [0, 0, 1.0]])


@dataclass(frozen=True)
class RgbCameraConfig:
    width: int = 640
    height: int = 480
    vfov_deg: float = 39.6
    baseline: float = 0.025  # [m] along the depth camera's x axis

    @property
    def K(self) -> np.ndarray:
        return intrinsics(self.width, self.height, self.vfov_deg)


def intrinsics(width: int, height: int, vfov_deg: float) -> np.ndarray:
    """Pinhole K of a MuJoCo camera (square pixels, vertical field of view ``vfov_deg``)."""
    f = (height / 2) / np.tan(np.radians(vfov_deg) / 2)
    return np.array([[f, 0, (width - 1) / 2], [0, f, (height - 1) / 2], [0, 0, 1.0]])


@dataclass
class DepthFrame:
    """One depth capture: z-depth (m, 0 = no return), the geom each pixel's ray hit (-1 none; also where that
    surface returned no depth, dark or grazing: the ground truth of what the pixel sees), and why pixels dropped."""

    depth: np.ndarray
    geom_id: np.ndarray
    dropped_dark: int
    dropped_grazing: int
    dropped_range: int


def capture_depth(
    model, data, config: DepthCameraConfig, transform_camera_to_world: np.ndarray, rng: np.random.Generator
) -> DepthFrame:
    """Cast one ray per pixel and apply the sensor model; see the module docstring."""
    import mujoco

    cfg = config.validate()
    K = cfg.K
    u, v = np.meshgrid(np.arange(cfg.width, dtype=float), np.arange(cfg.height, dtype=float))
    d_cam = np.stack([(u - K[0, 2]) / K[0, 0], (v - K[1, 2]) / K[1, 1], np.ones_like(u)], -1).reshape(-1, 3)
    d_unit_cam = d_cam / np.linalg.norm(d_cam, axis=1, keepdims=True)
    R, origin = transform_camera_to_world[:3, :3], transform_camera_to_world[:3, 3]
    d_world = d_unit_cam @ R.T
    n = len(d_world)
    geomid = np.full(n, -1, dtype=np.int32)
    dist = np.zeros(n)
    normal = np.zeros((n, 3))
    groups = np.ones(6, dtype=np.uint8)
    groups[ROBOT_GROUP] = 0
    mujoco.mj_multiRay(
        model,
        data,
        origin.astype(np.float64),
        d_world.reshape(-1).copy(),
        groups,
        1,
        -1,
        geomid,
        dist,
        normal.reshape(-1),
        n,
        cfg.max_range,
    )
    hit = (geomid >= 0) & (dist > 0) & (dist <= cfg.max_range)
    dropped_range = int((~hit).sum())
    rgba = model.geom_rgba[np.maximum(geomid, 0)]
    if model.nmat:  # a material's colour wins over the geom's when set
        matid = model.geom_matid[np.maximum(geomid, 0)]
        rgba = np.where((matid >= 0)[:, None], model.mat_rgba[np.maximum(matid, 0)], rgba)
    lum = rgba[:, :3] @ np.array([0.299, 0.587, 0.114])
    dark = hit & (lum < cfg.dark_threshold)
    cosang = np.abs(np.sum(normal * d_world, axis=1))
    grazing = hit & ~dark & (cosang < np.cos(np.radians(cfg.grazing_threshold_deg)))
    ok = hit & ~dark & ~grazing
    z = dist * d_unit_cam[:, 2]
    if cfg.noise_sigma > 0:
        z = z + rng.normal(scale=cfg.noise_sigma, size=n)
    z = np.where(ok & (z > 0), z, 0.0)
    return DepthFrame(
        depth=z.reshape(cfg.height, cfg.width),
        geom_id=np.where(hit, geomid, -1).reshape(cfg.height, cfg.width),
        dropped_dark=int(dark.sum()),
        dropped_grazing=int(grazing.sum()),
        dropped_range=dropped_range,
    )
