"""``python -m benchmarks run <spec> [--out ...] [--seed-offset N] [--limit K] [--robot R] [--method M]``.

``<spec>`` is a file of ``benchmarks/specs/`` by name (``table1_validation``) or a path to a ``.py`` file that
defines ``SPEC`` (a :class:`benchmarks.runner.Spec`). ``python -m benchmarks list`` names the shipped specs.
A refused spec or test run is one line on stderr and exit status 2, before any trial runs.
"""

from __future__ import annotations

import argparse
from pathlib import Path


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="python -m benchmarks", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    sub = p.add_subparsers(dest="command", required=True)
    r = sub.add_parser("run", help="run a spec (resuming from its trial logs)")
    r.add_argument("spec", help="a spec name under benchmarks/specs/ or a path to a spec .py file")
    r.add_argument(
        "--out",
        default=None,
        help="result JSON, or a template of {robot} and {method} for several runs (default: the spec's)",
    )
    r.add_argument("--seed-offset", type=int, default=None, help="offset of every scene seed (default: the spec's)")
    r.add_argument(
        "--limit",
        type=int,
        default=None,
        help="run at most K units not yet in the log, per run, "
        "then write what is done (the result says complete: false)",
    )
    r.add_argument("--robot", action="append", default=None, help="only this robot of the spec (repeatable)")
    r.add_argument("--method", action="append", default=None, help="only this method of the spec (repeatable)")
    sub.add_parser("list", help="name the specs under benchmarks/specs/")
    return p


def main(argv: list[str] | None = None) -> int:
    from benchmarks.runner.run import load_spec, run_spec
    from benchmarks.runner.spec import SpecError
    from benchmarks.splits import SplitProtocolError

    p = _parser()
    args = p.parse_args(argv)
    if args.command == "list":
        for path in sorted((Path(__file__).resolve().parent.parent / "specs").glob("[!_]*.py")):
            spec, _ = load_spec(str(path))
            runs = f"{','.join(spec.robots)}: {','.join(spec.methods) or '-'}"
            print(f"{path.stem:<32} {spec.benchmark:<20} {spec.split:<10} {runs}")
        return 0
    if args.seed_offset is not None and args.seed_offset < 0:
        p.error("--seed-offset must be >= 0")
    if args.limit is not None and args.limit < 0:
        p.error("--limit must be >= 0")
    try:
        spec, path = load_spec(args.spec)
        run_spec(
            spec,
            out=args.out,
            seed_offset=args.seed_offset,
            limit=args.limit,
            robots=args.robot,
            methods=args.method,
            spec_file=path,
        )
    except (SpecError, SplitProtocolError) as e:
        p.error(str(e))
    return 0
