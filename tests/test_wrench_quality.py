"""Grasp wrench-space quality: force closure and the Ferrari-Canny epsilon on grasps whose answers are known."""

from __future__ import annotations

import numpy as np
import pytest

from grasp_opt import PlannerInputError
from grasp_opt.score.quality import ferrari_canny_epsilon, force_closure, grasp_wrench_quality, primitive_wrenches

MU = 0.6  # sim.physics' sliding friction


def pad(x: float, inward_x: float, half: float = 0.01) -> tuple[np.ndarray, np.ndarray]:
    """A flat finger pad on the face x = ``x`` of a box: four contacts at the corners of a square."""
    p = np.array([[x, dy, dz] for dy in (-half, half) for dz in (-half, half)])
    return p, np.tile([inward_x, 0.0, 0.0], (4, 1))


def ring(angles_deg, radius: float = 0.04) -> tuple[np.ndarray, np.ndarray]:
    """Point contacts on a sphere's equator at ``angles_deg``, normals to the centre (the origin)."""
    a = np.radians(angles_deg)
    p = np.column_stack([radius * np.cos(a), radius * np.sin(a), np.zeros_like(a)])
    return p, -p / radius


def test_an_antipodal_pad_grasp_of_a_box_is_force_closure():
    (p1, n1), (p2, n2) = pad(-0.03, 1.0), pad(0.03, -1.0)
    q = grasp_wrench_quality(np.vstack([p1, p2]), np.vstack([n1, n2]), MU, reference_point=np.zeros(3))
    assert q.force_closure and q.rank == 6 and q.epsilon > 0.05 and q.signed_epsilon == q.epsilon


def test_without_friction_the_same_grasp_is_not_force_closure():
    (p1, n1), (p2, n2) = pad(-0.03, 1.0), pad(0.03, -1.0)
    q = grasp_wrench_quality(np.vstack([p1, p2]), np.vstack([n1, n2]), 0.0, reference_point=np.zeros(3))
    assert not q.force_closure and q.epsilon == 0.0


def test_two_point_contacts_never_close_the_torque_about_their_line():
    q = grasp_wrench_quality([[-0.03, 0, 0], [0.03, 0, 0]], [[1, 0, 0], [-1, 0, 0]], MU)
    assert not q.force_closure and q.rank == 5 and q.epsilon == 0.0


def test_contacts_on_the_same_face_are_not_force_closure():
    p, n = pad(-0.03, 1.0)
    q = grasp_wrench_quality(np.vstack([p, p + [0, 0.02, 0]]), np.vstack([n, n]), MU, reference_point=np.zeros(3))
    assert not q.force_closure and q.epsilon == 0.0
    assert q.signed_epsilon < -0.5  # the whole hull lies on one side (normal components along +x)


def test_a_symmetric_three_finger_grasp_beats_a_skewed_one():
    sym = grasp_wrench_quality(*ring([0, 120, 240]), MU, reference_point=np.zeros(3), torque_length=0.04)
    skew = grasp_wrench_quality(*ring([0, 100, 200]), MU, reference_point=np.zeros(3), torque_length=0.04)
    bunched = grasp_wrench_quality(*ring([0, 60, 120]), MU, reference_point=np.zeros(3), torque_length=0.04)
    assert sym.force_closure and skew.force_closure
    assert sym.epsilon > skew.epsilon > bunched.epsilon > 0
    # within one half-plane wider than the friction cones allow, no closure at all
    assert not grasp_wrench_quality(*ring([0, 40, 80]), MU, reference_point=np.zeros(3)).force_closure


def test_epsilon_is_the_smallest_support_value_over_directions():
    """The ball radius equals min over unit u of max_i u . w_i (the hull's support function): sampled
    directions bound it from above and come close to it."""
    W = primitive_wrenches(*ring([0, 120, 240]), MU, reference_point=np.zeros(3), torque_length=0.04)
    eps = ferrari_canny_epsilon(W)
    u = np.random.default_rng(0).normal(size=(200_000, 6))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    support = (u @ W).max(axis=1)
    assert eps <= support.min() + 1e-12
    assert support.min() < 1.25 * eps


def test_epsilon_does_not_change_with_the_frame():
    """Exactly under translation; under rotation only up to the linearised cones (their edges turn with the
    tangent basis, not with the grasp)."""
    from scipy.spatial.transform import Rotation

    p, n = ring([0, 110, 230])
    shift = np.random.default_rng(1).normal(size=3)
    a = grasp_wrench_quality(p, n, MU, reference_point=np.zeros(3), torque_length=0.04)
    moved = grasp_wrench_quality(p + shift, n, MU, reference_point=shift, torque_length=0.04)
    assert moved.epsilon == pytest.approx(a.epsilon, rel=1e-9)
    R = Rotation.random(random_state=2).as_matrix()
    turned = grasp_wrench_quality(p @ R.T, n @ R.T, MU, reference_point=np.zeros(3), torque_length=0.04)
    assert turned.epsilon == pytest.approx(a.epsilon, rel=0.05)


def test_force_closure_lp_agrees_with_the_hull():
    rng = np.random.default_rng(3)
    for _ in range(10):
        p = rng.normal(size=(3, 3))
        n = -p + 0.5 * rng.normal(size=(3, 3))
        W = primitive_wrenches(p, n, MU)
        assert force_closure(W).is_force_closure == (ferrari_canny_epsilon(W) > 1e-9)


def test_no_contact_and_bad_input():
    q = grasp_wrench_quality(np.zeros((0, 3)), np.zeros((0, 3)), MU)
    assert q.n_contacts == 0 and not q.force_closure and q.signed_epsilon == -np.inf
    with pytest.raises(PlannerInputError, match="zero length"):
        primitive_wrenches([[0, 0, 0]], [[0, 0, 0]], MU)
    with pytest.raises(PlannerInputError, match="mu"):
        primitive_wrenches([[0, 0, 0]], [[1, 0, 0]], -1.0)
    with pytest.raises(PlannerInputError, match="alike"):
        primitive_wrenches([[0, 0, 0]], [[1, 0, 0], [0, 1, 0]], MU)


def test_the_benchmark_turns_harness_normals_into_the_object(monkeypatch):
    """MuJoCo's contact normal runs from the pair's first geom to its second, whichever is the hand's."""
    from pathlib import Path

    monkeypatch.syspath_prepend(str(Path(__file__).resolve().parents[1]))  # benchmarks/ is not installed
    from benchmarks.wrench_quality import auc, oriented_contacts
    from sim.trial import ContactRecord

    com = np.array([0.0, 0.0, 0.05])
    recs = [
        ContactRecord("finger_a", "obj", (-0.03, 0.0, 0.05), (1.0, 0.0, 0.0), 5.0),  # hand first: into the object
        ContactRecord("finger_b", "obj", (0.03, 0.0, 0.05), (1.0, 0.0, 0.0), 5.0),  # object first: flipped
        ContactRecord("palm", "obj", (0.0, 0.0, 0.1), (0.0, 0.0, 1.0), 0.001),  # barely touching: dropped
    ]
    p, n, force = oriented_contacts(recs, com)
    np.testing.assert_allclose(n, [[1, 0, 0], [-1, 0, 0]])
    assert len(p) == 2 and force == pytest.approx(10.0)
    assert auc([0, 0, 1, 1], [-np.inf, 0.1, 0.2, 0.3]) == 1.0
    assert np.isnan(auc([1, 1], [0.1, 0.2]))
