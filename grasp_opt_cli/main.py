"""The ``grasp-opt`` command (developer note: each sub-command is one function ``cmd_<name>``; the user-facing
text is :data:`DESCRIPTION` and each option's help)."""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

import numpy as np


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


def cmd_dataset(args: argparse.Namespace) -> int:
    """Label grasps in the harness: training-class scenes (with --validation, held-out ones)."""
    from sim.dataset import DatasetConfig, generate_dataset
    from sim.errors import SimError
    from sim.objects import TRAINING_CLASSES

    classes = tuple(args.classes.split(",")) if args.classes else TRAINING_CLASSES
    if (args.trials is None) == (args.scenes is None):
        raise SimError("give the size as --scenes N or as --trials N (scenes = trials / --per-scene), one of them")
    if args.source == "planner" and args.trials is not None:
        raise SimError(
            "with --source planner give --scenes N: each scene labels the --top-k best rows and their refinements "
            "(and perturbed copies of the successes), not --per-scene random ones"
        )
    scenes = args.scenes if args.scenes is not None else max(1, -(-args.trials // args.per_scene))
    cfg = DatasetConfig(
        robot=args.robot,
        scenes=scenes,
        per_scene=args.per_scene,
        explore_per_success=args.explore_per_success,
        classes=classes,
        validation=args.validation,
        seed=args.seed,
        workers=args.workers,
        arm_check_every=args.arm_check_every,
        source=args.source,
        model=args.model,
        top_k=args.top_k,
        kind=args.kind,
        method=args.method,
    )
    summary = generate_dataset(cfg, args.out, engine=args.engine, address=args.address or None)
    print(
        f"{args.out}: {summary['trials']} trials in {summary['scenes']} scenes, {summary['successes']} successes, "
        f"{summary['robust']} robust"
    )
    return 0


def cmd_add_images(args: argparse.Namespace) -> int:
    """Add the colour image to the shards written before shards stored it (sim.dataset_images)."""
    from sim.dataset_images import add_images

    for folder in args.data:
        counts = add_images(folder)
        print(
            f"{folder}: {counts['added']} images added, {counts['had_image']} shards had one "
            f"({counts['empty']} of the added are scenes without grasps)"
        )
    return 0


def cmd_train(args: argparse.Namespace) -> int:
    """Fit the grasp score and the image classifier; write the model JSON with its training summary.

    Reads the datasets with grasp_opt alone (no simulator needed); several ``--data`` folders (random labels and
    the planner-choice rounds) are read as one."""
    import json

    from grasp_opt.score.datasets import default_label, load_datasets
    from grasp_opt.score.features import feature_names
    from grasp_opt.score.training import fit_model
    from kinematics import load_robot

    train = load_datasets(args.data)
    if train["split"] != "training":
        data = " ".join(args.data)
        print(f"grasp-opt train: error: {data} is a {train['split']} dataset, not training data", file=sys.stderr)
        return 2
    robot_name = str(train["robot"])
    robot = load_robot(robot_name)
    validation = load_datasets(args.validation) if args.validation else None
    if validation is not None and _holds_test_classes("train", validation, " ".join(args.validation)):
        return 2
    if validation is not None and str(validation["robot"]) != robot_name:
        print(
            f"grasp-opt train: error: the validation data are labelled for {validation['robot']}, the training "
            f"data for {robot_name}",
            file=sys.stderr,
        )
        return 2
    label = default_label(train) if args.label == "auto" else args.label
    if args.label == "auto" and label == "lift":
        print(
            f"grasp-opt train: training on the lift label: {len(train['shards_without_robust'])} shards hold no "
            "robust label (labelled before it was stored; relabel them for the robust label)",
            file=sys.stderr,
        )
    names = feature_names(len(robot.metadata.closing_directions))
    model = fit_model(robot_name, train, names, validation, seed=args.seed, label=label)
    model.training.update(
        {
            "data": ", ".join(args.data),
            "validation_data": ", ".join(args.validation) if args.validation else None,
            "classes": sorted(set(train["object_class"].tolist())),
            "validation_classes": sorted(set(validation["object_class"].tolist())) if validation else [],
            "validation_scenes": int(len(set(validation["scene_seed"].tolist()))) if validation else 0,
        }
    )
    model.save(args.out)
    print(json.dumps(model.training, indent=1))
    if "ranking" in model.training.get("validation", {}):  # the within-scene AUC, the image weight chosen
        from grasp_opt.score.evaluation import format_ranking

        print(format_ranking(model.training["validation"]["ranking"]))
    print(f"wrote {args.out}")
    return 0


def _holds_test_classes(command: str, validation: dict, path) -> bool:
    """Say so (and return True) when validation data hold a novel (test) class: the data that choose the image
    weight must be held-out training-class scenes."""
    from sim.objects import NOVEL_CLASSES

    test = sorted(set(validation["object_class"].tolist()) & set(NOVEL_CLASSES))
    if test:
        print(
            f"grasp-opt {command}: error: {path} holds test classes {test}: the validation data that chooses "
            "the image weight must be held-out training-class scenes (grasp-opt dataset --validation)",
            file=sys.stderr,
        )
    return bool(test)


def cmd_reweigh(args: argparse.Namespace) -> int:
    """Choose a trained model's image weight again on held-out validation data; the grasp score and the image
    classifier stay as they are. Writes the model with its new validation figures."""
    import json

    from grasp_opt.score.datasets import load_dataset
    from grasp_opt.score.evaluation import format_ranking
    from grasp_opt.score.model import GraspModel
    from grasp_opt.score.training import choose_image_weight

    model = GraspModel.load(args.model)
    validation = load_dataset(args.validation)
    if validation["split"] != "validation":
        print(
            f"grasp-opt reweigh: error: {args.validation} is a {validation['split']} dataset; label held-out "
            "scenes with grasp-opt dataset --validation",
            file=sys.stderr,
        )
        return 2
    if str(validation["robot"]) != model.robot:
        print(
            f"grasp-opt reweigh: error: {args.validation} is labelled for {validation['robot']}, the model is "
            f"{model.robot}'s",
            file=sys.stderr,
        )
        return 2
    if _holds_test_classes("reweigh", validation, args.validation):
        return 2
    choose_image_weight(model, validation, seed=args.seed)
    model.training.update(
        {
            "validation_data": str(args.validation),
            "validation_classes": sorted(set(validation["object_class"].tolist())),
            "validation_scenes": int(len(set(validation["scene_seed"].tolist()))),
        }
    )
    model.save(args.out)
    print(json.dumps(model.training["image_weight"]))
    print(format_ranking(model.training["validation"]["ranking"]))
    print(f"wrote {args.out}")
    return 0


def _check_model(model: str | None) -> None:
    """Read a ``--model`` file before the scene is built: a malformed one fails first (ModelFileError)."""
    if model not in (None, "heuristic"):
        from grasp_opt.score.model import GraspModel

        GraspModel.load(model)


def cmd_demo(args: argparse.Namespace) -> int:
    """The main job: scene -> sensors -> planner (shipped model) -> harness -> outcome, timings and a PNG."""
    from grasp_opt.pictures.visualize import save_grasp_figure
    from sim.episode import Episode

    _check_model(args.model)
    ep = Episode.start(args.robot, args.scene, seed=args.seed)
    obs, target = ep.observation, ep.target
    print(
        f"scene {args.scene} (seed {args.seed}): {len(ep.scene.objects)} objects; target {target.object_class} "
        f"({target.size_class}, {target.mass:.2f} kg); cloud {obs.n_points} points"
    )
    result = ep.plan(method=args.method, model=args.model)
    print(result.summary())
    strip = Path(args.out).with_suffix(".strip.png")
    outcome = None
    if result.ok:
        outcome = ep.execute(mode=args.mode, strip_path=strip)
        verdict = "SUCCESS" if outcome.success else f"FAILED ({outcome.failure_reason})"
        print(
            f"execution ({args.mode} mode): {verdict}; lifted {outcome.lift_height * 100:.1f} cm, slip "
            f"{outcome.slip_translation * 100:.1f} cm / {outcome.slip_rotation_deg:.1f} deg, strict "
            f"{'yes' if outcome.strict_success else 'no'}, {len(outcome.contacts)} contacts"
        )
    timings = {k: v for k, v in ep.timings.items() if k != "plan"}
    timings.update({f"plan.{k}": v for k, v in result.timings.items()})
    print("timings [s]: " + ", ".join(f"{k} {v:.3f}" for k, v in timings.items()))
    extra = None
    if strip.is_file():
        from PIL import Image

        extra = np.asarray(Image.open(strip))
        strip.unlink()
    title = f"{args.robot} on {args.scene} seed {args.seed}: " + (
        "no grasp" if outcome is None else ("success" if outcome.success else f"failed ({outcome.failure_reason})")
    )
    print(f"wrote {save_grasp_figure(obs, result, ep.scene.robot, args.out, extra, title)}")
    return 0


def cmd_view(args: argparse.Namespace) -> int:
    """Serve an interactive 3-D view (viser) of one scene's observation, candidates and chosen hand."""
    import socket
    import time

    from grasp_opt.pictures.viewer import show_grasp
    from sim.episode import Episode

    _check_model(args.model)
    ep = Episode.start(args.robot, args.scene, seed=args.seed)
    result = ep.plan(method=args.method, model=args.model)
    print(result.summary())
    port = args.port
    if port == 0:  # a free one
        with socket.socket() as s:
            s.bind((args.host, 0))
            port = s.getsockname()[1]
    title = f"{ep.scene.robot.name} on {args.scene} seed {args.seed}"
    server = show_grasp(ep.observation, result, ep.scene.robot, host=args.host, port=port, title=title)
    print(f"serving the 3-D view on http://{args.host}:{server.get_port()} (Ctrl-C to stop)", flush=True)
    try:
        end = time.monotonic() + args.seconds if args.seconds > 0 else float("inf")
        while time.monotonic() < end:
            time.sleep(min(0.2, max(end - time.monotonic(), 0.0)))
    finally:
        server.stop()
    return 0


DESCRIPTION = """\
Grasp synthesis from a partial point cloud (Saxena, Wong & Ng 2008): plan a grasp for a robot arm and hand
from one depth image, try it in a MuJoCo simulation, label grasps and train the grasp score.

Start with:
  grasp-opt robots                                  the built-in robots
  grasp-opt demo --out demo.png                     plan and execute one grasp, write a picture
  grasp-opt view --robot katana_gripper --scene single --seed 0    the same in the browser (3-D)
"""

SCENES_HELP = "scene kind: single, clutter_terrain, clutter_kitchen, dishwasher"
MODEL_HELP = (
    "grasp model JSON from `grasp-opt train`, or 'heuristic' for the heuristic score "
    "(default: the robot's shipped model; a robot without one uses the heuristic score, "
    "with a warning)"
)


class _HelpFormatter(argparse.RawDescriptionHelpFormatter):
    """Keeps the description's line breaks and appends each option's default to its help (options whose
    default is empty or None say in their help what that means)."""

    def _get_help_string(self, action: argparse.Action) -> str:
        text = action.help or ""
        default = action.default
        empty = default is None or default is False or default == "" or default is argparse.SUPPRESS
        if action.option_strings and "default" not in text and not empty:
            text += " (default: %(default)s)"
        return text


def _sub(sub, name: str, help_text: str, func) -> argparse.ArgumentParser:
    s = sub.add_parser(
        name, help=help_text, description=help_text[0].upper() + help_text[1:] + ".", formatter_class=_HelpFormatter
    )
    s.set_defaults(func=func)
    return s


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="grasp-opt", description=DESCRIPTION, formatter_class=_HelpFormatter)
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")
    _sub(sub, "robots", "list the built-in robots: theta dimension, arm joints and hand dofs", cmd_robots)
    s = _sub(sub, "render-robot", "render a robot at its home configuration to a PNG", cmd_render_robot)
    s.add_argument("name", help="built-in robot name or a robot folder")
    s.add_argument("--out", required=True, help="output PNG path")
    s.add_argument("--width", type=int, default=640, help="image width [px]")
    s.add_argument("--height", type=int, default=480, help="image height [px]")
    s = _sub(sub, "objects", "draw a gallery of every object class to a PNG", cmd_objects)
    s.add_argument("--out", default="objects.png", help="output PNG path")
    s.add_argument("--seed", type=int, default=0, help="random seed of the objects' sizes (non-negative)")
    s = _sub(
        sub,
        "dataset",
        "label grasps in the simulated harness (training-class scenes; held-out ones with --validation)",
        cmd_dataset,
    )
    s.add_argument("--robot", required=True, help="built-in robot name or a robot folder")
    s.add_argument("--out", required=True, help="output folder (resumable: rerun to continue)")
    s.add_argument("--trials", type=int, default=None, help="random grasps to execute: scenes = trials / --per-scene")
    s.add_argument("--scenes", type=int, default=None, help="number of scenes (in place of --trials)")
    s.add_argument("--per-scene", type=int, default=6, help="random grasps executed per scene")
    s.add_argument(
        "--explore-per-success",
        type=int,
        default=5,
        help="perturbed copies executed around each success (of the first 4; 0: none)",
    )
    s.add_argument(
        "--source",
        default="random",
        choices=["random", "planner"],
        help="which grasps are labelled: random feasible ones, or where the planner with --model goes (its "
        "--top-k best-scored rows and their refinements: the planner-choice rounds, docs/training.md)",
    )
    s.add_argument("--model", default="", help="with --source planner: the model JSON whose choices are labelled")
    s.add_argument("--top-k", type=int, default=3, help="with --source planner: best rows executed and refined")
    s.add_argument(
        "--kind",
        default="single",
        choices=["single", "clutter_kitchen", "clutter_terrain"],
        help="scenes: one object on the table, or clutter of training classes (with --source planner)",
    )
    s.add_argument(
        "--method",
        default="paper",
        choices=["paper", "geometric"],
        help="with --source planner: whose rows are labelled and refined (the sampler's, or the rule's grasps)",
    )
    s.add_argument("--classes", default="", help="comma-separated training classes (empty: plate,bowl,block)")
    s.add_argument(
        "--validation",
        action="store_true",
        help="held-out training-class scenes (the validation split: they choose the image weight, never fit the score)",
    )
    s.add_argument("--workers", type=int, default=2, help="processes (local) or CPUs of a local Ray instance")
    s.add_argument("--seed", type=int, default=0, help="random seed of the scenes and grasps (non-negative)")
    s.add_argument(
        "--arm-check-every",
        type=int,
        default=3,
        help="every N-th scene also runs its first grasp in "
        "arm mode: the floating/arm label agreement (default %(default)s)",
    )
    s.add_argument(
        "--engine",
        default="local",
        choices=["local", "ray"],
        help="where scenes run: local processes or Ray (docs/training.md)",
    )
    s.add_argument(
        "--address",
        default="",
        help="with --engine ray: join this Ray cluster (HOST:PORT or 'auto'; empty: start a local instance)",
    )
    s = _sub(
        sub,
        "add-images",
        "add the colour image to dataset shards labelled before shards stored it (rebuilds and checks each scene)",
        cmd_add_images,
    )
    s.add_argument("--data", required=True, nargs="+", help="dataset folders (from grasp-opt dataset)")
    s = _sub(sub, "train", "fit the grasp score and the image classifier from a labelled dataset", cmd_train)
    s.add_argument(
        "--data",
        required=True,
        nargs="+",
        help="training dataset folders (from grasp-opt dataset; several: read as one, e.g. the random labels "
        "and the planner-choice rounds)",
    )
    s.add_argument(
        "--validation",
        nargs="+",
        default=[],
        help="held-out validation dataset folders (grasp-opt dataset --validation; none: no validation)",
    )
    s.add_argument(
        "--label",
        default="auto",
        choices=["auto", "robust", "lift"],
        help="the label fitted: robust (held through the 6-direction disturbance), lift (lifted and held), or "
        "auto: robust where every grasp holds it, else lift",
    )
    s.add_argument("--out", required=True, help="output model JSON")
    s.add_argument("--seed", type=int, default=0, help="seed of the cross-validation folds (non-negative)")
    s = _sub(sub, "reweigh", "choose a trained model's image weight again on held-out validation data", cmd_reweigh)
    s.add_argument("--model", required=True, help="the model JSON (from grasp-opt train)")
    s.add_argument("--validation", required=True, help="held-out validation dataset (grasp-opt dataset --validation)")
    s.add_argument("--out", required=True, help="output model JSON (may be the input)")
    s.add_argument("--seed", type=int, default=0, help="seed of the bootstrap intervals (non-negative)")
    s = _sub(sub, "demo", "plan and execute one grasp end to end, and write a picture of it", cmd_demo)
    s.add_argument("--robot", default="wam_barrett", help="built-in robot name or a robot folder")
    s.add_argument("--scene", default="clutter_kitchen", help=SCENES_HELP)
    s.add_argument("--seed", type=int, default=0, help="seed of the scene, the sensors and the planner (non-negative)")
    s.add_argument(
        "--mode",
        default="arm",
        choices=["arm", "floating"],
        help="execution: the whole arm, or the hand alone (floating)",
    )
    s.add_argument(
        "--method",
        default="geometric_refined",
        help="grasp method (default %(default)s, the best on validation; see docs/method.md)",
    )
    s.add_argument("--model", default=None, help=MODEL_HELP)
    s.add_argument(
        "--out",
        default="demo.png",
        help="output PNG: the image, the cloud with the hand, the close-up and the execution strip",
    )
    s = _sub(
        sub, "view", "serve an interactive 3-D view of a scene's cloud, candidates and chosen hand (viser)", cmd_view
    )
    s.add_argument("--robot", default="katana_gripper", help="built-in robot name or a robot folder")
    s.add_argument("--scene", default="single", help=SCENES_HELP)
    s.add_argument("--seed", type=int, default=0, help="seed of the scene, the sensors and the planner (non-negative)")
    s.add_argument("--method", default="geometric_refined", help="grasp method (default %(default)s)")
    s.add_argument("--model", default=None, help=MODEL_HELP)
    s.add_argument("--host", default="127.0.0.1", help="address to serve on (0.0.0.0: every interface)")
    s.add_argument("--port", type=int, default=8080, help="port to serve on (0: a free one)")
    s.add_argument("--seconds", type=float, default=0.0, help="stop after this long (0: until Ctrl-C)")
    return p


#: options that must be non-negative (an argparse type would print the usage too; one line is clearer)
_NON_NEGATIVE = ("seed", "port", "seconds", "explore_per_success")
_POSITIVE = ("trials", "scenes", "per_scene", "width", "height", "workers", "top_k")
#: what each command's --out names: a file with this suffix, or a folder
_OUT_KIND = {
    "render-robot": ".png",
    "objects": ".png",
    "demo": ".png",
    "train": ".json",
    "reweigh": ".json",
    "dataset": "folder",
}


def _check_numbers(args: argparse.Namespace) -> str | None:
    for name in _NON_NEGATIVE + _POSITIVE:
        value = getattr(args, name, None)
        if value is None:
            continue
        if value < 0 or (name in _POSITIVE and value == 0):
            kind = "positive" if name in _POSITIVE else "non-negative"
            return f"--{name.replace('_', '-')} must be a {kind} number; got {value:g}"
    return None


def _check_out(command: str, out: str | None) -> str | None:
    """Whether ``--out`` can be written, checked before any work: a file of the command's suffix (not a
    folder) in a folder that exists or can be made and takes a file, or (``dataset``) a folder."""
    import tempfile

    kind = _OUT_KIND.get(command)
    if kind is None or out is None:
        return None
    path = Path(out)
    if kind == "folder":
        if path.exists() and not path.is_dir():
            return f"--out {out} is a file; the dataset is a folder: name a new or existing folder"
        folder = path
    else:
        if path.is_dir():
            return f"--out {out} is a folder; name the {kind} file to write, e.g. {path / ('out' + kind)}"
        if path.suffix.lower() != kind:
            return f"--out {out} must name a {kind} file (e.g. {path.with_suffix(kind)})"
        folder = path.parent
    blocker = next((p for p in [folder, *folder.parents] if p.exists() and not p.is_dir()), None)
    if blocker is not None:
        return f"cannot write --out {out}: {blocker} is a file, not a folder"
    existing = next(p for p in [folder, *folder.parents] if p.exists())  # made later, by the command itself
    try:
        with tempfile.NamedTemporaryFile(dir=existing, prefix=".grasp-opt-write-test"):
            pass
    except OSError as exc:
        return (
            f"cannot write --out {out}: no file can be made in {existing} ({exc.strerror or exc}); choose a "
            "folder you can write to"
        )
    return None


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    bad = _check_numbers(args) or _check_out(args.command, getattr(args, "out", None))
    if bad:
        print(f"grasp-opt {args.command}: error: {bad}", file=sys.stderr)
        return 2
    from grasp_opt.errors import GraspOptError
    from kinematics.errors import KinematicsError

    errors: tuple[type[Exception], ...] = (KinematicsError, GraspOptError)
    try:
        if args.command not in ("train", "reweigh", "robots"):  # these need no simulator
            from sim.errors import SimError
            from sim.render import require_simulator

            errors += (SimError,)
            # the sim extra's packages, else the install to run (pip install "grasp-opt[sim]"); a missing OpenGL
            # backend fails here too, with the backends to try
            require_simulator(f"grasp-opt {args.command}")
        return args.func(args)
    except errors as exc:
        print(f"grasp-opt {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:  # Ctrl-C: one line, no traceback, the shell's code for SIGINT
        if args.command != "dataset":  # generate_dataset has said what is labelled and how to resume
            print(f"grasp-opt {args.command}: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # the reader of stdout went away (`grasp-opt robots | head`): stop quietly
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())  # so that the interpreter's final flush does not fail again
        return 141  # the shell's code for SIGPIPE


if __name__ == "__main__":
    sys.exit(main())
