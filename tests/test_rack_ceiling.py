"""``benchmarks.rack_ceiling``: the rule's families on the true shape of a rack item, executed; and
``sim.ideal_grasps.ideal_grasp``'s wall pinches, which the section rule alone does not have."""

from __future__ import annotations

import json

import pytest

from benchmarks.rack_ceiling import main


def test_a_standing_plate_gets_an_ideal_wall_pinch_and_the_benchmark_resumes(tmp_path, capsys):
    """Validation rack 2070157's first plate: the section rule's ideal grasps are out of the arm's reach (the
    calibration's ceiling has none), the wall pinches on its true surface lift it."""
    out = tmp_path / "rack_ceiling.json"
    assert main(["--seed", "157", "--racks", "1", "--max-items", "1", "--out", str(out)]) == 0
    data = json.loads(out.read_text())
    (row,) = data["trials"]
    assert row["class"] == "plate" and row["kind"] == "wall" and row["success"]
    assert data["summary"]["all"] == {"scenes": 1, "ideal_lifts": 1, "ideal_robust": int(row["robust_success"])}
    assert data["provenance"]["split"] == "validation" and data["complete"]
    log = out.with_suffix(".trials.jsonl")
    before = log.read_text()
    assert main(["--seed", "157", "--racks", "1", "--max-items", "1", "--out", str(out)]) == 0
    assert log.read_text() == before  # the rerun found the item done
    assert json.loads(before)["tries"] == 1 and json.loads(before)["scene_obstacles"] is False
    for other in (["--tries", "12"], ["--scene-obstacles"]):  # another run is not continued from this one's log
        with pytest.raises(SystemExit):
            main(["--seed", "157", "--racks", "1", "--max-items", "1", "--out", str(out), *other])
        assert "was made with --tries 1; these arguments ask for another run" in capsys.readouterr().err
    capsys.readouterr()


def test_the_section_rule_alone_finds_no_ideal_grasp_of_that_plate():
    import pytest

    from benchmarks.table3 import VALIDATION_KINDS, VALIDATION_RACK_SEED_BASE, rack_scene
    from kinematics import load_robot
    from sim.errors import SimError
    from sim.ideal_grasps import ideal_grasp
    from sim.scene import make_scene

    robot = load_robot("katana_gripper")
    base = make_scene("dishwasher", robot, seed=VALIDATION_RACK_SEED_BASE + 157, kinds=VALIDATION_KINDS)
    scene = rack_scene(base, list(range(len(base.objects))), 0)
    with pytest.raises(SimError, match="no IK"):
        ideal_grasp(scene, 0)


def test_ideal_grasps_gives_the_ideal_grasp_first_then_other_passing_ones():
    import numpy as np
    import pytest

    from benchmarks.table3 import VALIDATION_KINDS, VALIDATION_RACK_SEED_BASE, rack_scene
    from kinematics import load_robot
    from sim.errors import SimError
    from sim.ideal_grasps import ideal_grasp, ideal_grasps
    from sim.scene import make_scene

    robot = load_robot("katana_gripper")
    base = make_scene("dishwasher", robot, seed=VALIDATION_RACK_SEED_BASE + 157, kinds=VALIDATION_KINDS)
    scene = rack_scene(base, list(range(len(base.objects))), 0)
    options = {"half_turn_twins": True, "wall_pinches": True}
    first = ideal_grasp(scene, 0, **options)
    several = ideal_grasps(scene, 0, 2, **options)
    assert len(several) == 2 and all(g.kind == "wall" for g in several)
    np.testing.assert_array_equal(several[0].theta, first.theta)  # the same order and IK seeds
    assert not np.allclose(several[0].transform_hand_to_world, several[1].transform_hand_to_world)
    with pytest.raises(SimError, match="count must be a whole number"):
        ideal_grasps(scene, 0, 0)
    with pytest.raises(SystemExit):
        main(["--tries", "0"])


def test_the_ideal_checks_the_rack_and_the_other_dishes_where_asked():
    import numpy as np
    import pytest

    from benchmarks.table3 import VALIDATION_KINDS, VALIDATION_RACK_SEED_BASE, rack_scene
    from kinematics import load_robot
    from sim.errors import SimError
    from sim.ideal_grasps import _static_geom_box, ideal_grasp
    from sim.scene import make_scene

    name, half, T = _static_geom_box('<geom name="t" type="capsule" size="0.003 0.06" pos="0.1 0.2 0.068"/>')
    assert name == "t" and np.allclose(half, [0.003, 0.003, 0.063]) and np.allclose(T[:3, 3], [0.1, 0.2, 0.068])
    with pytest.raises(SimError, match="a mesh geom .* has no box form"):
        _static_geom_box('<geom name="m" type="mesh" size="1"/>')
    robot = load_robot("katana_gripper")
    base = make_scene("dishwasher", robot, seed=VALIDATION_RACK_SEED_BASE + 150, kinds=VALIDATION_KINDS)
    scene = rack_scene(base, list(range(len(base.objects))), 2)  # a bowl leaning between two plates
    assert ideal_grasp(scene, 2, max_ik=3).kind in ("edge", "enclose")  # the table and the bowl alone: it passes
    with pytest.raises(SimError, match="arm collides at the grasp|collision at the pre-grasp"):
        ideal_grasp(scene, 2, max_ik=3, scene_obstacles=True)  # its approach meets the rack or a plate
