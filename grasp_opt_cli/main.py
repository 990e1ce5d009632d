"""``grasp-opt``: the command-line entry point. Each sub-command is one function ``cmd_<name>``."""

from __future__ import annotations

import argparse
import sys


def cmd_robots(args: argparse.Namespace) -> int:
    """List the built-in robots: name, theta dimension, arm joints and hand dofs with their joints."""
    import robots
    from kinematics import load_robot

    for name in robots.robot_names():
        r = load_robot(name)
        m = r.metadata
        print(f"{name}: {robots.REGISTRY[name]}")
        print(f"  theta dimension: {r.dof}  ({', '.join(r.theta_names)})")
        print(f"  arm joints ({len(m.arm_joints)}): {', '.join(m.arm_joints)}")
        hand = "; ".join(f"{d.name} -> " + ", ".join(f"{j} x{c:g}" for j, c in d.joints.items()) for d in m.hand_dofs)
        print(f"  hand dofs ({len(m.hand_dofs)}): {hand}")
        print(f"  folder: {r.folder}")
    return 0


def cmd_render_robot(args: argparse.Namespace) -> int:
    """Render a robot (built-in name or folder) at its home configuration to a PNG."""
    from kinematics import load_robot
    from sim.robot_view import render_robot

    path = render_robot(load_robot(args.name), args.out, args.width, args.height)
    print(f"wrote {path}")
    return 0


def cmd_objects(args: argparse.Namespace) -> int:
    """Draw a gallery of every object class to a PNG."""
    from sim.gallery import render_gallery

    print(f"wrote {render_gallery(args.out, args.seed)}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="grasp-opt", description=__doc__)
    sub = p.add_subparsers(dest="command", required=True)
    s = sub.add_parser("robots", help="list the built-in robots")
    s.set_defaults(func=cmd_robots)
    s = sub.add_parser("render-robot", help="render a robot to a PNG")
    s.add_argument("name", help="built-in robot name or robot folder")
    s.add_argument("--out", required=True, help="output PNG path")
    s.add_argument("--width", type=int, default=640)
    s.add_argument("--height", type=int, default=480)
    s.set_defaults(func=cmd_render_robot)
    s = sub.add_parser("objects", help="draw a gallery of every object class")
    s.add_argument("--out", default="objects.png", help="output PNG path")
    s.add_argument("--seed", type=int, default=0)
    s.set_defaults(func=cmd_objects)
    return p


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    from kinematics.errors import KinematicsError

    try:
        return args.func(args)
    except KinematicsError as exc:
        print(f"grasp-opt {args.command}: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
