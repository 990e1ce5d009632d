"""benchmarks.report: the committed README table, docs/results.md and the model cards match results/*.json and
grasp_opt/models/*.json (a stale table or card fails here); current-yardstick results are kept apart from
history; intervals come from the counts where a file has none; unknown benchmarks are listed; the output is
deterministic and ``--check`` names what differs; each shipped model gets a card from its JSON alone."""

from __future__ import annotations

import json
import random
import shutil
from pathlib import Path

import pytest

from benchmarks import report
from benchmarks.table3 import summarise
from sim.trial_log import aggregate, aggregate_by, family_counts, wilson

ROOT = Path(__file__).resolve().parent.parent
README = "# grasp-opt\n\nBefore.\n\n<!-- results:start -->\nstale\n<!-- results:end -->\n\nAfter.\n"


def test_the_committed_report_is_current():
    """README.md's results table, docs/results.md and the model cards are what ``python -m benchmarks.report``
    makes of results/ and grasp_opt/models/: after writing a result or a model, run it and commit them."""
    problems = report.check(ROOT / "results", ROOT / "README.md", ROOT / "docs" / "results.md")
    assert not problems, "\n\n".join(problems)


def _provenance(**extra) -> dict:
    return {
        "commit": "0123456789abcdef0123",
        "dirty": False,
        "split": "test",
        "seed_offset": 3,
        "seeds": [10003, 10004, 20003, 20004],
        "models": {"wam_barrett.json": "ab" * 32},
        "judge_version": 2,
        "target": "segmented",
        **extra,
    }


def _rows(successes: dict[str, int], n: int = 4, robust_lag: int = 1) -> list[dict]:
    rows = []
    for cls, k in successes.items():
        for t in range(n):
            rows.append(
                {
                    "class": cls,
                    "size": "small",
                    "prediction": True,
                    "success": t < k,
                    "strict_success": t < k,
                    "robust_success": t < k - robust_lag,
                }
            )
    return rows


def _table1(method: str, successes: dict[str, int], provenance: dict | None) -> dict:
    rows = _rows(successes)
    payload = {
        "benchmark": "table1",
        "config": {"robot": "wam_barrett", "method": method},
        "per_class": aggregate_by(rows, "class"),
        "overall": aggregate(rows),
        "plan_s_median": 1.234,
        "date": "2027-01-02T03:04:05+0000",
    }
    if provenance is not None:
        payload["provenance"] = provenance
    return payload


def _write(folder: Path, name: str, payload: dict) -> None:
    folder.mkdir(parents=True, exist_ok=True)
    (folder / name).write_text(json.dumps(payload))


@pytest.fixture
def repo(tmp_path):
    """A results folder (one current Table 1, one old one, one unknown benchmark), a README with the markers."""
    res = tmp_path / "results"
    _write(res, "table1_geometric.json", _table1("geometric", {"ball": 4, "apple": 2}, _provenance()))
    old = _table1("paper", {"ball": 1, "apple": 3}, None)
    for e in [old["overall"], *old["per_class"].values()]:  # an older file: rates only, no counts or intervals
        for k in [k for k in e if k.endswith(("_ci", "_count")) or k.startswith("robust")]:
            del e[k]
    _write(res, "table1_paper.json", old)
    _write(res, "mystery.json", {"benchmark": "mystery_bench", "numbers": [1, 2]})
    (tmp_path / "README.md").write_text(README)
    (tmp_path / "models").mkdir()
    shutil.copy(report.MODELS / "katana_gripper.json", tmp_path / "models")
    return tmp_path


def _paths(repo: Path) -> tuple[Path, Path, Path]:
    return repo / "results", repo / "README.md", repo / "docs" / "results.md"


def _args(repo: Path) -> list[str]:
    res, readme, docs = _paths(repo)
    return ["--results", str(res), "--readme", str(readme), "--docs", str(docs), "--models", str(repo / "models")]


def test_current_results_are_apart_from_history(repo):
    text = report.render_docs(report.load_results(repo / "results"))
    current, history = text.split("## History")
    assert "`results/table1_geometric.json`" in current and "table1_paper.json" not in current
    assert "`results/table1_paper.json`" in history and "table1_geometric.json" not in history
    assert "not evidence" in history
    # the provenance: file, benchmark, split, target, judge, commit (short), dirty, seeds, seed offset, date
    assert (
        "| `results/table1_geometric.json` | `table1` | test | segmented | 2 | `0123456` | no | 4 | 3 | 2027-01-02 |"
        in (current)
    )


def test_rates_carry_wilson_intervals_from_the_file_or_its_counts(repo):
    text = report.render_docs(report.load_results(repo / "results"))
    current, history = text.split("## History")
    lo, hi = wilson(6, 8)  # the current file's own interval: 6 of 8 lifts, 4 of 8 robust
    assert f"75.0% ({100 * lo:.1f}-{100 * hi:.1f})" in current
    lo, hi = wilson(4, 8)
    assert f"50.0% ({100 * lo:.1f}-{100 * hi:.1f})" in current
    lo, hi = wilson(4, 8)  # the old file has rates only: 4 of 8 from 0.5 x 8; no robust success
    assert (
        f"| wam_barrett | `paper` | - | - | 100.0% | 50.0% ({100 * lo:.1f}-{100 * hi:.1f}) | - | 8 | 1.23 s |"
        in history
    )
    assert report.rate_ci(0.5, None, 8, [0.1, 0.9]) == "50.0% (10.0-90.0)"  # a file's interval wins
    assert report.rate_ci(float("nan"), None, 0) == "-"


def test_per_class_tables_and_unknown_benchmarks(repo):
    text = report.render_docs(report.load_results(repo / "results"))
    assert "#### `results/table1_geometric.json`: wam_barrett, geometric" in text
    assert text.index("| apple | 4 |") < text.index("| ball | 4 |")  # classes sorted
    assert "| `mystery_bench` | `results/mystery.json` |" in text
    assert "mystery" not in report.render_readme(report.load_results(repo / "results"))


def test_readme_table_holds_only_the_current_yardstick(repo, tmp_path):
    block = report.render_readme(report.load_results(repo / "results"))
    assert block.startswith(report.START) and block.endswith(report.END)
    assert "[table1_geometric.json](results/table1_geometric.json)" in block
    assert "table1_paper" not in block and report.NO_CURRENT not in block
    (repo / "results" / "table1_geometric.json").unlink()
    block = report.render_readme(report.load_results(repo / "results"))
    assert report.NO_CURRENT in block and "(docs/results.md#history)" in block
    assert report.NO_CURRENT in report.render_docs(report.load_results(repo / "results")).split("## History")[0]


def test_write_then_check_and_check_names_what_differs(repo, capsys):
    res, readme, docs = _paths(repo)
    args = _args(repo)
    assert report.main(["--check", *args]) == 1
    err = capsys.readouterr().err
    assert "results.md differs" in err and "README.md's results table" in err and "benchmarks.report" in err
    assert report.main(args) == 0
    text = readme.read_text()
    assert text.startswith("# grasp-opt\n\nBefore.\n\n") and text.endswith("\n\nAfter.\n") and "stale" not in text
    first = (readme.read_text(), docs.read_text())
    assert report.main(["--check", *args]) == 0
    assert report.main(args) == 0 and (readme.read_text(), docs.read_text()) == first  # deterministic
    _write(res, "table1_image_only.json", _table1("image_only", {"ball": 0, "apple": 0}, _provenance()))
    problems = report.check(res, readme, docs, repo / "models")
    assert len(problems) == 2 and all("table1_image_only.json" in p for p in problems)
    readme.write_text("# no markers\n")
    with pytest.raises(report.ReportError, match="results:start"):
        report.check(res, readme, docs, repo / "models")
    assert report.main(["--check", *args]) == 2


def test_output_does_not_depend_on_the_order_inside_a_file(repo):
    path = repo / "results" / "table1_geometric.json"
    before = report.render_docs(report.load_results(repo / "results"))
    payload = json.loads(path.read_text())
    items = list(payload["per_class"].items())
    random.Random(0).shuffle(items)
    payload["per_class"] = dict(reversed(items))
    path.write_text(json.dumps(dict(reversed(list(payload.items())))))
    assert report.render_docs(report.load_results(repo / "results")) == before


def test_every_known_benchmark_renders(tmp_path):
    """The newer shapes of Tables 2-3, the calibration, the judge's contacts and the section budget render
    without falling back to 'could not summarise'."""
    res = tmp_path / "results"
    rows = [
        {**r, "kind": k, "method": "geometric"}
        for k in ("clutter_kitchen", "clutter_terrain")
        for r in _rows({"plate": 3})
    ]
    _write(
        res,
        "table2_geometric.json",
        {
            "benchmark": "table2",
            "provenance": _provenance(),
            "config": {"robot": "wam_barrett"},
            "per_kind": {
                k: {"geometric": aggregate(r for r in rows if r["kind"] == k)}
                for k in ("clutter_kitchen", "clutter_terrain")
            },
            "overall": {"geometric": aggregate(rows)},
        },
    )
    _write(
        res,
        "table3_geometric.json",
        {
            "benchmark": "table3",
            "provenance": _provenance(),
            "config": {"robot": "katana_gripper", "method": "geometric"},
            "per_class": {"plate": {"attempts": 5, "success_rate": 0.4, "items": 4, "unloaded": 2}},
            "items_unloaded_per_rack": 1.2,
            "items_per_rack": 3.4,
            "racks_emptied": 2,
            "racks": [{}] * 10,
            "attempts": 5,
            "success_rate": 0.4,
        },
    )
    mode = {"trials": 6, "successes": 5, "robust_successes": 4, "success_rate": 5 / 6, "robust_success_rate": 4 / 6}
    _write(
        res,
        "harness_calibration_sampled_wam_barrett.json",
        {
            "benchmark": "harness_calibration",
            "source": "sampled",
            "provenance": _provenance(split="validation"),
            "config": {"robot": "wam_barrett", "modes": ["floating", "arm"]},
            "per_class": {"ball": {"floating": mode, "arm": mode}},
            "excluded": {},
            "overall": {"floating": mode, "arm": mode},
        },
    )
    lifts = {"trials": 10, "lifts": 8, "lift_ci": [0.5, 0.95], "robust": 6, "robust_ci": list(wilson(6, 10))}
    _write(
        res,
        "judge_contacts_wam_barrett.json",
        {
            "benchmark": "judge_contacts",
            "provenance": _provenance(split="validation"),
            "config": {"robot": "wam_barrett"},
            "results": {"stiff (judge)": {**lifts, "penetration_median_m": 0.0012, "sim_unstable": 0}},
        },
    )
    _write(
        res,
        "section_budget_wam_barrett.json",
        {
            "benchmark": "section_budget",
            "provenance": _provenance(split="validation"),
            "config": {"robot": "wam_barrett"},
            "results": {
                "0": {**lifts, "plan_s_median": 1.5, "plan_s_p90": 3.0, "scenes_cut": 0},
                "24": {**lifts, "plan_s_median": 1.0, "plan_s_p90": 2.0, "scenes_cut": 3},
            },
        },
    )
    text = report.render_docs(report.load_results(res))
    assert "Could not summarise" not in text
    for title in ("Table 2", "Table 3", "calibration", "contacts", "section budget"):
        assert title in text
    assert "| wam_barrett | `geometric` | test | segmented | all | 100.0% | 75.0%" in text
    assert "1.20 of 3.40 items unloaded per rack; 2 of 10 racks emptied" in text
    assert "| ball | 5/6 | 4/6 | 5/6 | 4/6 |  |" in text
    assert "| wam_barrett | stiff (judge) | 10 | 80.0% (50.0-95.0) |" in text and "1.20 mm" in text
    assert text.index("| wam_barrett | 24 |") < text.index("| wam_barrett | unlimited |")
    block = report.render_readme(report.load_results(res))
    assert "Table 2 (clutter" in block and "Table 3 (dishwasher)" in block


def test_grasp_families_per_class_in_tables_1_and_3(repo):
    """The executed attempts' families per class (rows without one, or with an empty one, not counted), shown in
    the per-class tables of Tables 1 and 3; a result without families shows "-" there."""
    families = {"ball": ["enclose", "enclose", "rim_pinch", ""], "apple": ["side", None, "none", "enclose"]}
    rows = _rows({"ball": 3, "apple": 1})
    for r, f in zip(rows, families["ball"] + families["apple"], strict=True):
        if f is not None:
            r["grasp_family"] = f
    assert family_counts(rows[:4]) == {"enclose": 2, "rim_pinch": 1}
    assert family_counts(_rows({"ball": 1})) == {}  # an older log: no families
    per_class = aggregate_by(rows, "class")
    assert per_class["apple"]["families"] == {"enclose": 1, "none": 1, "side": 1}
    assert "families" not in aggregate(_rows({"ball": 1}))
    payload = _table1("geometric", {"ball": 3, "apple": 1}, _provenance())
    payload["per_class"] = per_class
    _write(repo / "results", "table1_families.json", payload)
    for r in rows:
        r["class"] = "plate" if r["class"] == "ball" else "mug"
    racks = [{"classes": ["plate", "mug"], "left": ["mug"], "items": 2, "unloaded": 1}]
    t3 = summarise(rows, racks)
    assert t3["per_class"]["plate"]["families"] == {"enclose": 2, "rim_pinch": 1}
    assert "families" not in t3["per_class"]["bowl"] and t3["families"]["enclose"] == 3
    assert "families" not in summarise(_rows({"plate": 1}), racks)["per_class"]["plate"]
    _write(
        repo / "results",
        "table3_families.json",
        {"benchmark": "table3", "provenance": _provenance(), "config": {"robot": "katana_gripper"}, **t3},
    )
    text = report.render_docs(report.load_results(repo / "results"))
    assert "| ball | 4 | 100.0% | 75.0% (30.1-95.4) | 50.0% (15.0-85.0) | enclose 2, rim_pinch 1 |" in text
    assert "| apple | 4 | 100.0% | 25.0% (4.6-69.9) | 0.0% (0.0-49.0) | enclose 1, none 1, side 1 |" in text
    assert "| apple | 4 | 100.0% | 50.0% (15.0-85.0) | 25.0% (4.6-69.9) | - |" in text  # table1_geometric: none
    assert "| plate | 4 | 75.0% (30.1-95.4) | - | 1 of 1 | enclose 2, rim_pinch 1 |" in text
    assert "| bowl | 0 | - | - | 0 of 0 | - |" in text
    assert "| all | 8 | 50.0% (21.5-78.5) | - |  | enclose 3, none 1, rim_pinch 1, side 1 |" in text


def _model(**training) -> dict:
    """A model file's JSON: the shipped Katana model with its ``training`` summary replaced by ``training``."""
    payload = json.loads((report.MODELS / "katana_gripper.json").read_text())
    return {**payload, "training": {**payload["training"], **training}}


def test_model_cards_are_written_beside_each_model_and_checked(repo, capsys):
    """A card ``<robot>.md`` beside each model JSON, generated from it; a stale or missing card fails --check,
    by name; the docs page lists every model with its training and validation figures."""
    models = repo / "models"
    card = models / "katana_gripper.md"
    assert report.main(["--check", *_args(repo)]) == 1
    assert "katana_gripper.md differs" in capsys.readouterr().err
    assert report.main(_args(repo)) == 0 and report.main(["--check", *_args(repo)]) == 0
    text = card.read_text()
    assert text.startswith("# Model card: katana_gripper\n") and "do not edit by hand" in text
    assert len(text.splitlines()) <= 40  # short
    t = json.loads((models / "katana_gripper.json").read_text())["training"]
    s = t["grasp_score"]
    assert f"| {s['n']} | {s['positives']} (" in text and f"| {s['cv_roc_auc']:.3f} " in text
    assert "classes: block, bowl, plate" in text and "## Validation" in text and "## Intended use and limits" in text
    pooled = t["validation"]["ranking"]["grasp_score"]["pooled"]
    docs = _paths(repo)[2].read_text()
    section = docs.split("## Shipped models")[1].split("## History")[0]
    assert "`grasp_opt/models/katana_gripper.json` | katana_gripper |" in section and f"{pooled:.3f}" in section
    card.write_text(text.replace("block, bowl, plate", "plates"))  # edited by hand
    problems = report.check(*_paths(repo), models)
    assert len(problems) == 1 and "katana_gripper.md differs" in problems[0]
    card.unlink()
    assert len(report.check(*_paths(repo), models)) == 1


def test_a_card_says_what_the_model_file_records_and_what_it_does_not(tmp_path):
    """Scenes and the label source are shown where recorded, else 'not recorded'; validation data holding test
    classes is called out; an unreadable model file is listed with its error and gets no card."""
    sources = {"random": 30, "score_top": 6}
    _write(
        tmp_path,
        "a.json",
        _model(scenes=150, label_source="sim.trial, arm mode", validation_classes=["ball"], grasp_sources=sources),
    )
    bare = _model()
    for k in ("scenes", "label", "label_source", "grasp_sources"):  # a model file from before these were recorded
        bare["training"].pop(k, None)
    _write(tmp_path, "b.json", bare)
    (tmp_path / "c.json").write_text("{not json")
    models = report.load_models(tmp_path)
    cards = report.model_cards(models)
    assert sorted(cards) == ["grasp_opt/models/a.md", "grasp_opt/models/b.md"]
    a, b = cards["grasp_opt/models/a.md"], cards["grasp_opt/models/b.md"]
    assert "scenes: 150" in a and "label_source: sim.trial, arm mode" in a
    assert "grasp_sources: random 30, score_top 6" in a  # how the grasps were chosen, as counts
    assert "holds test classes (ball)" in a and "test classes" not in b
    assert "scenes: not recorded" in b and "labels: not recorded" in b
    section = "\n".join(report.shipped_models(models))
    assert "`grasp_opt/models/c.json`" in section and "JSONDecodeError" in section
    assert "chosen on test classes" in section.split("a.json")[1].split("\n")[0]


def test_a_run_of_validation_shapes_only_is_its_own_readme_row(tmp_path):
    res = tmp_path / "results"
    whole = _table1("geometric", {"plate": 3, "bowl": 2}, _provenance(split="validation"))
    whole["config"]["classes"] = ["plate", "bowl", "block"]
    dome = _table1("geometric", {"upturned_bowl": 3}, _provenance(split="validation"))
    dome["config"]["classes"] = ["upturned_bowl"]
    dome["date"] = "2027-02-02T03:04:05+0000"  # newer than the whole split's run: it must not replace it
    _write(res, "validation_geometric.json", whole)
    _write(res, "dome_geometric.json", dome)
    block = report.render_readme(report.load_results(res))
    assert "(results/validation_geometric.json)" in block and "(results/dome_geometric.json)" in block
    assert "validation (upturned_bowl)" in block


def test_a_variant_spec_left_off_never_stands_for_its_method_in_the_readme(tmp_path):
    res = tmp_path / "results"
    shipped = _table1("geometric", {"ball": 3}, _provenance(split="validation"))
    variant = _table1("geometric", {"ball": 4}, _provenance(split="validation"))
    variant["date"] = "2027-02-02T03:04:05+0000"
    variant["spec"] = {"name": next(iter(report.VARIANT_SPECS))}
    _write(res, "shipped.json", shipped)
    _write(res, "variant.json", variant)
    results = report.load_results(res)
    block = report.render_readme(results)
    assert "(results/shipped.json)" in block and "variant.json" not in block
    assert "variant: " in "\n".join(report.provenance_table(results))


def test_a_results_commit_is_the_one_its_run_started_at(monkeypatch):
    import benchmarks._common as common

    now = {"commit": common.git_state()["commit"], "dirty": False}
    monkeypatch.setattr(common, "git_state", lambda: now)
    monkeypatch.setattr(common, "_STARTED", {"commit": "0" * 40, "dirty": False})  # as if HEAD moved since the start
    prov = common.provenance("validation", 0, [1], "katana_gripper", target="oracle")
    assert prov["commit"] == "0" * 40 and prov["dirty"] is False
    assert prov.get("commit_at_write") == now["commit"]
    monkeypatch.setattr(common, "_STARTED", now)
    assert "commit_at_write" not in common.provenance("validation", 0, [1], "katana_gripper", target="oracle")
    monkeypatch.setattr(common, "git_state", lambda: {"commit": now["commit"], "dirty": True})  # code edited since
    assert common.provenance("validation", 0, [1], "katana_gripper", target="oracle")["dirty"] is True
    assert common._prose_or_result("docs/harness.md") and common._prose_or_result("results/x.json")
    assert common._prose_or_result("CHANGELOG.md") and not common._prose_or_result("sim/harness.py")
