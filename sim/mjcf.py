"""Compose MuJoCo scenes (MJCF text) from a robot's model file, a floating hand, a table, objects, cameras.

The robot's model file is the single source: its bodies, equalities, contact excludes and actuators are
copied verbatim into the scene; only keyframes are dropped (a scene has more joints). The floating hand is
the subtree under the hand metadata's ``hand_root_body`` on a free joint, welded to a mocap body that the
harness moves.
"""

from __future__ import annotations

import copy
import xml.etree.ElementTree as ET

import numpy as np

from kinematics import Robot
from sim.mujoco_state import mat_to_quat
from sim.physics import PhysicsConfig

__all__ = ["FLOATING_MOCAP", "MjcfBuilder"]

FLOATING_MOCAP = "floating_hand_mocap"


def _fmt(v) -> str:
    return " ".join(f"{float(x):.10g}" for x in np.ravel(v))


class MjcfBuilder:
    """Accumulates the parts of a scene and writes its MJCF text (:meth:`to_xml`)."""

    def __init__(self, name: str, physics: PhysicsConfig | None = None):
        self.name = name
        self.physics = (physics or PhysicsConfig()).validate()
        self.worldbody: list[ET.Element] = []
        self.equality: list[ET.Element] = []
        self.tendon: list[ET.Element] = []
        self.contact: list[ET.Element] = []
        self.actuator: list[ET.Element] = []
        self.assets: list[ET.Element] = []
        self.robot_joint_names: list[str] = []

    # ------------------------------------------------------------------ robots
    def add_robot(self, robot: Robot, transform_base_to_world: np.ndarray) -> None:
        """The whole robot, its base placed at ``transform_base_to_world``."""
        root = ET.parse(robot.model_path).getroot()
        T = np.asarray(transform_base_to_world)
        base = ET.Element("body", name="robot_mount", pos=_fmt(T[:3, 3]), quat=_fmt(mat_to_quat(T[:3, :3])))
        for child in root.find("worldbody"):
            base.append(copy.deepcopy(child))
        self.worldbody.append(base)
        for tag, dest in (
            ("tendon", self.tendon),
            ("equality", self.equality),
            ("contact", self.contact),
            ("actuator", self.actuator),
        ):
            sec = root.find(tag)
            if sec is not None:
                dest.extend(copy.deepcopy(e) for e in sec)
        self.robot_joint_names = [j.get("name") for j in base.iter("joint")]

    def add_floating_hand(self, robot: Robot, transform_root_to_world: np.ndarray) -> None:
        """The hand subtree alone, free-floating and welded to a mocap body (:data:`FLOATING_MOCAP`).

        The hand is a dynamic body (a free joint), so contacts see its real velocity when the harness moves
        the mocap body; the weld (between mocap and hand, never the object) carries it.
        """
        root = ET.parse(robot.model_path).getroot()
        hand_root = next(
            (b for b in root.iter("body") if b.get("name") == robot.metadata.hand_root_body),
            None,
        )
        if hand_root is None:
            raise ValueError(f"{robot.model_path}: no body {robot.metadata.hand_root_body!r}")
        T = np.asarray(transform_root_to_world)
        pose = {"pos": _fmt(T[:3, 3]), "quat": _fmt(mat_to_quat(T[:3, :3]))}
        self.worldbody.append(ET.Element("body", name=FLOATING_MOCAP, mocap="true", **pose))
        hand = copy.deepcopy(hand_root)
        hand.attrib.update(pose)
        hand.insert(0, ET.Element("freejoint", name=f"{FLOATING_MOCAP}/free"))
        self.worldbody.append(hand)
        self.equality.append(
            ET.Element(
                "weld",
                name=f"{FLOATING_MOCAP}/weld",
                body1=FLOATING_MOCAP,
                body2=hand.get("name"),
                relpose="0 0 0 1 0 0 0",
                solref="0.02 1",
            )
        )
        joints = {j.get("name") for j in hand.iter("joint")}
        bodies = {b.get("name") for b in hand.iter("body")}
        tendons = set()  # fixed tendons of hand joints only (e.g. a finger's coupling residual)
        for t in root.find("tendon") if root.find("tendon") is not None else []:
            if all(j.get("joint") in joints for j in t.iter("joint")):
                self.tendon.append(copy.deepcopy(t))
                tendons.add(t.get("name"))
        for sec_name, dest in (("equality", self.equality), ("contact", self.contact), ("actuator", self.actuator)):
            sec = root.find(sec_name)
            if sec is None:
                continue
            for e in sec:
                refs = [e.get(k) for k in ("joint", "joint1", "joint2") if e.get(k)]
                brefs = [e.get(k) for k in ("body1", "body2") if e.get(k)]
                if (refs and all(r in joints for r in refs)) or (brefs and all(b in bodies for b in brefs)):
                    dest.append(copy.deepcopy(e))
                elif e.get("tendon") in tendons:
                    dest.append(copy.deepcopy(e))
        self.robot_joint_names = [j.get("name") for j in hand.iter("joint")]

    # ------------------------------------------------------------------ scene parts
    def add_xml(self, element: ET.Element | str) -> None:
        """Any worldbody element (an object body, a static geom, a camera, a light)."""
        self.worldbody.append(ET.fromstring(element) if isinstance(element, str) else element)

    def add_asset(self, element: ET.Element | str) -> None:
        self.assets.append(ET.fromstring(element) if isinstance(element, str) else element)

    def add_table(self, half_extents, top_center, rgba=(0.55, 0.42, 0.3, 1.0), name: str = "table") -> None:
        """A static box whose top face is centred at ``top_center`` (world, m)."""
        h = np.asarray(half_extents, float)
        c = np.asarray(top_center, float) - np.array([0, 0, h[2]])
        self.add_xml(
            f'<geom name="{name}" type="box" size="{_fmt(h)}" pos="{_fmt(c)}" rgba="{_fmt(rgba)}" '
            f'condim="{self.physics.condim}" friction="{self.physics.friction_attr}"/>'
        )

    def add_floor(self, z: float = -0.75, textured: bool = False, group: int = 0) -> None:
        """A floor plane; plain by default (a texture costs the offscreen renderer time). ``group`` 3 hides it
        from the RGB renderer (which draws groups 0-2) but not from the depth camera's rays."""
        look = 'material="grid"' if textured else 'rgba="0.25 0.3 0.35 1"'
        if textured:
            self.add_asset(
                '<texture name="grid" type="2d" builtin="checker" rgb1=".2 .3 .4" rgb2=".1 .2 .3" '
                'width="256" height="256"/>'
            )
            self.add_asset('<material name="grid" texture="grid" texrepeat="8 8" reflectance="0"/>')
        self.add_xml(f'<geom name="floor" type="plane" size="4 4 0.1" pos="0 0 {z:g}" {look} group="{group}"/>')

    def add_camera(self, name: str, transform_camera_to_world: np.ndarray, fovy_deg: float) -> None:
        """A camera at an OpenCV-convention pose (x right, y down, z forward); MuJoCo looks along -z, y up."""
        T = np.asarray(transform_camera_to_world)
        R_mj = T[:3, :3] @ np.diag([1.0, -1.0, -1.0])
        self.add_xml(
            f'<camera name="{name}" pos="{_fmt(T[:3, 3])}" quat="{_fmt(mat_to_quat(R_mj))}" fovy="{fovy_deg:g}"/>'
        )

    def add_default_lights(self) -> None:
        self.add_xml(
            '<light name="key" pos="0.5 -0.5 2.0" dir="-0.2 0.2 -1" diffuse="0.7 0.7 0.7" castshadow="false"/>'
        )
        self.add_xml(
            '<light name="fill" pos="-0.8 0.8 1.5" dir="0.4 -0.4 -1" diffuse="0.35 0.35 0.35" castshadow="false"/>'
        )

    # ------------------------------------------------------------------ output
    def to_xml(self) -> str:
        root = ET.Element("mujoco", model=self.name)
        ET.SubElement(root, "compiler", angle="radian", autolimits="true")
        root.append(ET.fromstring(self.physics.option_xml()))
        root.append(ET.fromstring(self.physics.default_xml()))
        vis = ET.SubElement(root, "visual")
        ET.SubElement(vis, "global", offwidth="1280", offheight="960")
        ET.SubElement(vis, "quality", shadowsize="0")
        if self.assets:
            asset = ET.SubElement(root, "asset")
            asset.extend(self.assets)
        wb = ET.SubElement(root, "worldbody")
        wb.extend(self.worldbody)
        for tag, items in (
            ("tendon", self.tendon),
            ("equality", self.equality),
            ("contact", self.contact),
            ("actuator", self.actuator),
        ):
            if items:
                sec = ET.SubElement(root, tag)
                sec.extend(items)
        return ET.tostring(root, encoding="unicode")
