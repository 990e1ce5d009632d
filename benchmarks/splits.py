"""The three splits every experiment names, frozen in one place, and the guard on test runs.

- ``training``: the paper's training classes (plates, bowls, rectangular blocks; :data:`sim.objects.TRAINING_CLASSES`)
  at the dataset's training scene seeds (``sim.dataset``: ``seed * 100_000 + k``). Models learn here only.
- ``validation``: the 16 scanned household meshes of ``shared/validation/ycb`` (:data:`VALIDATION_MESHES`, with
  their masses), held-out scenes of the training classes at seeds from :data:`VALIDATION_SEED_BASE`, which no
  dataset uses, and the validation-only shapes (:data:`sim.objects.VALIDATION_CLASSES`) at seeds from
  :data:`VALIDATION_SHAPE_SEED_BASE`. Every constant, threshold, variant, weight and default is chosen here or on
  training.
- ``test``: the 13 novel classes (:data:`sim.objects.NOVEL_CLASSES`; Tables 1-3). A test run happens once per
  change, from a clean commit, with a seed offset no earlier test result used and scenes no earlier test run of
  the same configuration ran (:func:`check_test_run`, :func:`check_fresh_seeds`: a benchmark's scene seeds are its
  base plus the offset plus the trial's index, so consecutive offsets share most scenes), and is never used to
  choose anything.

The decisions taken on training or validation, each with its result file, are listed in ``docs/decisions.md``.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

__all__ = [
    "RESULTS_DIR",
    "SPLITS",
    "VALIDATION_MESHES",
    "VALIDATION_SEED_BASE",
    "Split",
    "SplitProtocolError",
    "ValidationMesh",
    "check_fresh_seeds",
    "check_test_run",
    "split_of_classes",
    "used_test_offsets",
    "used_test_seeds",
    "validation_dir",
    "validation_scene_seeds",
    "validation_shape_seeds",
]

#: The repository's result files: what the reports read, and where a test run is checked.
RESULTS_DIR = Path(__file__).resolve().parent.parent / "results"
#: Held-out training-class scenes of the validation split start here (per class ``+ 1000 * index``); the
#: datasets use seeds below 2_000_000 (training from 0, their own validation from 1_000_000).
VALIDATION_SEED_BASE = 2_000_000
#: Scenes of the validation-only shapes (``sim.objects.VALIDATION_CLASSES``) start here (per shape ``+ 1000 *
#: index``), apart from the held-out scenes above and the validation clutter and racks (2_050_000 .. 2_079_999).
VALIDATION_SHAPE_SEED_BASE = 2_080_000


@dataclass(frozen=True)
class ValidationMesh:
    """One scanned mesh of the validation split: file name in :func:`validation_dir`, mass in kg."""

    name: str
    mass_kg: float

    @property
    def file(self) -> str:
        return f"{self.name}.obj"


#: The validation meshes and their masses (``shared/validation/README.md``: YCB, the URDFs' masses).
VALIDATION_MESHES: tuple[ValidationMesh, ...] = (
    ValidationMesh("004_sugar_box", 0.514),
    ValidationMesh("007_tuna_fish_can", 0.171),
    ValidationMesh("009_gelatin_box", 0.097),
    ValidationMesh("010_potted_meat_can", 0.370),
    ValidationMesh("014_lemon", 0.029),
    ValidationMesh("017_orange", 0.047),
    ValidationMesh("019_pitcher_base", 0.178),
    ValidationMesh("021_bleach_cleanser", 1.131),
    ValidationMesh("026_sponge", 0.0062),
    ValidationMesh("028_skillet_lid", 0.652),
    ValidationMesh("036_wood_block", 0.729),
    ValidationMesh("037_scissors", 0.082),
    ValidationMesh("048_hammer", 0.665),
    ValidationMesh("054_softball", 0.191),
    ValidationMesh("065-d_cups", 0.019),
    ValidationMesh("077_rubiks_cube", 0.094),
)


@dataclass(frozen=True)
class Split:
    """A split's name, its object classes (procedural) and what it is for."""

    name: str
    classes: tuple[str, ...]
    purpose: str


def _splits() -> dict[str, Split]:
    from sim.objects import NOVEL_CLASSES, TRAINING_CLASSES, VALIDATION_CLASSES

    return {
        "training": Split("training", TRAINING_CLASSES, "fit the models"),
        "validation": Split(
            "validation",
            TRAINING_CLASSES + VALIDATION_CLASSES,
            "choose (held-out training-class scenes + meshes + validation-only shapes)",
        ),
        "test": Split("test", NOVEL_CLASSES, "report once per change; never choose"),
    }


SPLITS: dict[str, Split] = _splits()


class SplitProtocolError(RuntimeError):
    """A test-split run that the protocol does not allow (a dirty tree, a reused seed offset)."""


def validation_dir() -> Path:
    """Where the validation meshes are: ``$GRASP_OPT_VALIDATION`` or ``../shared/validation/ycb`` beside the
    repository (the layout of the project's machines and CI)."""
    env = os.environ.get("GRASP_OPT_VALIDATION")
    if env:
        return Path(env)
    return Path(__file__).resolve().parent.parent.parent / "shared" / "validation" / "ycb"


def validation_scene_seeds(cls: str, n: int, offset: int = 0) -> list[int]:
    """The held-out scene seeds of training class ``cls`` for the validation split."""
    from sim.objects import TRAINING_CLASSES

    if cls not in TRAINING_CLASSES:
        raise ValueError(f"{cls!r} is not a training class; validation scenes are of {', '.join(TRAINING_CLASSES)}")
    base = VALIDATION_SEED_BASE + 1000 * TRAINING_CLASSES.index(cls) + offset
    return [base + t for t in range(n)]


def validation_shape_seeds(cls: str, n: int, offset: int = 0) -> list[int]:
    """The scene seeds of validation-only shape ``cls`` (``sim.objects.VALIDATION_CLASSES``)."""
    from sim.objects import VALIDATION_CLASSES

    if cls not in VALIDATION_CLASSES:
        raise ValueError(f"{cls!r} is not a validation shape; they are {', '.join(VALIDATION_CLASSES)}")
    base = VALIDATION_SHAPE_SEED_BASE + 1000 * VALIDATION_CLASSES.index(cls) + offset
    return [base + t for t in range(n)]


def split_of_classes(classes) -> str:
    """The split a list of procedural classes belongs to; a mix of test and other classes is refused."""
    from sim.objects import NOVEL_CLASSES

    novel = [c for c in classes if c in NOVEL_CLASSES]
    if novel and len(novel) != len(list(classes)):
        raise ValueError(f"classes mix test classes {novel} with others: run test classes on their own")
    return "test" if novel else "validation"


def _test_provenances(results_dir: str | Path, benchmark: str | None, run: str | None):
    """``(file, provenance)`` of each test-split result in ``results_dir`` (those that record a split); only
    ``benchmark``'s when given, and only those of the configuration ``run`` (the provenance's ``run``: robot,
    method, target, settings) when given."""
    import json

    for path in sorted(Path(results_dir).glob("*.json")):
        try:
            payload = json.loads(path.read_text())
        except (OSError, ValueError):
            continue
        prov = payload.get("provenance") if isinstance(payload, dict) else None
        if not isinstance(prov, dict) or prov.get("split") != "test":
            continue
        if benchmark is not None and payload.get("benchmark") != benchmark:
            continue
        if run is not None and prov.get("run") != run:
            continue
        yield path, prov


def used_test_offsets(
    results_dir: str | Path = "results", benchmark: str | None = None, run: str | None = None
) -> dict[int, list[str]]:
    """Seed offsets of the test-split results already in ``results_dir``, per offset the files (filtered as
    :func:`_test_provenances`)."""
    used: dict[int, list[str]] = {}
    for path, prov in _test_provenances(results_dir, benchmark, run):
        used.setdefault(int(prov.get("seed_offset", 0)), []).append(path.name)
    return used


def used_test_seeds(
    results_dir: str | Path = "results", benchmark: str | None = None, run: str | None = None
) -> set[int]:
    """The scene seeds (``provenance["seeds"]``) of the test-split results already in ``results_dir`` (filtered as
    :func:`_test_provenances`)."""
    return {int(s) for _, prov in _test_provenances(results_dir, benchmark, run) for s in prov.get("seeds") or []}


def check_fresh_seeds(seeds, out: str | Path, benchmark: str, run: str | None) -> None:
    """Refuse a test-split run of configuration ``run`` whose scene ``seeds`` (those it will run, or every one it
    may draw) include one an earlier ``benchmark`` test result of the same configuration in ``out``'s folder ran
    (other than ``out`` itself): consecutive seed offsets share most of their scenes, so a fresh offset is not
    enough. ``GRASP_OPT_ALLOW_TEST_RERUN=1`` lifts the check."""
    if os.environ.get("GRASP_OPT_ALLOW_TEST_RERUN") == "1":
        return
    out = Path(out)
    if out.exists():
        return  # a resumed run continues its own seeds
    shared = sorted(set(int(s) for s in seeds) & used_test_seeds(out.parent, benchmark, run))
    if shared:
        raise SplitProtocolError(
            f"{len(shared)} of this run's scene seeds ({shared[0]}..{shared[-1]}) were already run on the test split "
            f"for this configuration ({run}): consecutive seed offsets share their scenes; pass a --seed offset "
            f"whose scenes are all new"
        )


def trial_commits(rows) -> dict[str, int]:
    """How many of a log's ``rows`` ran at each commit (their ``commit`` field; ``"unknown"`` for rows written before
    the runner stamped them, or outside a git checkout)."""
    counts: dict[str, int] = {}
    for r in rows:
        c = r.get("commit") or "unknown"
        counts[c] = counts.get(c, 0) + 1
    return counts


def other_commits(rows, commit: str | None) -> list[str]:
    """The commits, other than ``commit``, that some of a log's ``rows`` ran at (sorted; rows without one left
    out)."""
    return sorted(c for c in trial_commits(rows) if c not in ("unknown", str(commit)))


def check_log_commits(provenance: dict, rows, out: str | Path) -> None:
    """Refuse to continue a reported test run (``provenance["reported"]``, set by :func:`check_test_run`) whose log at
    ``out`` holds trials run at another commit than this run's: a test result comes from one commit, so the rest of
    its trials cannot be run with other code. Rows without a commit (written before trials carried theirs) are
    not held against it; a validation run may continue at another commit, and its result counts each commit's
    trials (``provenance["trial_commits"]``)."""
    if provenance.get("split") != "test" or not provenance.get("reported"):
        return
    others = other_commits(rows, provenance.get("commit"))
    if others:
        here = str(provenance.get("commit"))[:8]
        raise SplitProtocolError(
            f"{out}: its log holds trials run at commit {', '.join(c[:8] for c in others)}, and this run is at {here}: "
            f"a test result comes from one commit; continue it from a checkout of {others[0][:8]}, or move the log "
            "aside and run the test anew at a fresh seed offset"
        )


def check_test_run(provenance: dict, out: str | Path, benchmark: str) -> None:
    """Refuse a test-split run from a dirty tree, or one whose configuration (``provenance["run"]``) an earlier
    ``benchmark`` test result already ran with the same seed offset (other than ``out`` itself, which a resumed
    run continues). Other configurations share the seeds: methods are compared on the same scenes.
    ``GRASP_OPT_ALLOW_TEST_RERUN=1`` lifts the offset check (recorded in the provenance). Only results written
    into the repository's ``results/`` (those the reports read) are test runs; any other output (a smoke run, a
    tutorial's) is recorded with ``reported`` False and not checked."""
    if provenance.get("split") != "test":
        return
    reported = Path(out).resolve().parent == RESULTS_DIR
    provenance["reported"] = reported
    if not reported:
        return
    if provenance.get("dirty"):
        raise SplitProtocolError(
            "a test-split run needs a clean commit (git status shows changes): commit first, or run the "
            "validation split while developing"
        )
    if os.environ.get("GRASP_OPT_ALLOW_TEST_RERUN") == "1":
        provenance["rerun_allowed"] = True
        return
    out = Path(out)
    used = used_test_offsets(out.parent, benchmark, provenance.get("run"))
    others = [f for f in used.get(int(provenance.get("seed_offset", 0)), []) if f != out.name]
    if others:
        raise SplitProtocolError(
            f"seed offset {provenance.get('seed_offset')} was already used on the test split by {', '.join(others)} "
            f"for this configuration ({provenance.get('run')}): pass a fresh --seed (used: {sorted(used)})"
        )
    check_fresh_seeds(provenance.get("seeds") or [], out, benchmark, provenance.get("run"))
