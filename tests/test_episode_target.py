"""How an episode tells the planner its target: the planner's segmenter named by a click (the default), a dark
target's silhouette, or the ground-truth mask (``target="oracle"``)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from grasp_opt import segment
from sim.episode import Episode, click_pixel
from sim.errors import SimError


def test_a_click_on_an_object_without_depth_names_its_silhouette():
    """A dark ball returns no depth at all (wam_barrett, seed 10000): the click names the closed no-return region."""
    ep = Episode.start("wam_barrett", "single", 10_000, object_class="ball", target="oracle")
    truth = ep.truth.target_mask()
    bare = dataclasses.replace(ep.observation, mask=None)
    seg = segment(bare, click_pixel(truth))
    assert seg.ok and seg.dark and seg.n_target_points == 0
    assert np.count_nonzero(seg.mask & truth) / np.count_nonzero(seg.mask | truth) > 0.6
    assert segment(bare, (0, 0)).status != "ok" or not segment(bare, (0, 0)).dark  # the image border is open


def test_the_episode_says_how_its_target_was_found():
    seg = Episode.start("wam_barrett", "single", 3, object_class="block")
    oracle = Episode.start("wam_barrett", "single", 3, object_class="block", target="oracle")
    np.testing.assert_array_equal(oracle.observation.mask, oracle.truth.target_mask())
    assert seg.target_source == "segmented" and seg.segmentation.ok
    ep_iou = seg._segmentation_record()["iou"]
    assert ep_iou > 0.85
    with pytest.raises(SimError, match="target"):
        Episode.start("wam_barrett", "single", 3, object_class="block", target="truth")
