"""The built-in robots: one folder per robot, found by name.

The registry is data (:data:`REGISTRY`); a test checks that it is sorted, that every folder holds the files a
robot folder must hold (:data:`REQUIRED_FILES`) and that the README's robot table matches it.
"""

from __future__ import annotations

from pathlib import Path

__all__ = ["REGISTRY", "REQUIRED_FILES", "robot_folder", "robot_names"]

ROOT = Path(__file__).resolve().parent

#: name -> one-line description. Sorted by name.
REGISTRY: dict[str, str] = {
    "katana_gripper": "5-dof Neuronics Katana 6M180 + its two-finger angle gripper (theta in R^6)",
    "wam_barrett": "7-dof Barrett WAM + BarrettHand BH8-280 (theta in R^11)",
}

#: Files every robot folder must hold; ``{name}`` is the robot's name.
REQUIRED_FILES: tuple[str, ...] = ("{name}.xml", "hand.json", "README.md", "{name}.png")


def robot_names() -> list[str]:
    """Names of the built-in robots, sorted."""
    return sorted(REGISTRY)


def robot_folder(name: str) -> Path:
    """Folder of the built-in robot ``name`` (KeyError if unknown; kinematics.load_robot explains)."""
    if name not in REGISTRY:
        raise KeyError(name)
    return ROOT / name
