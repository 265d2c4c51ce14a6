"""Random tabletop layouts: deterministic from (seed, index), on the table, in reach, apart."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial import cKDTree

from nlmanip.benchmark.layouts import LayoutError, LayoutGenerator, ReachBox
from nlmanip.benchmark.workload import PAPER_INSTRUCTIONS, instruction_for, layouts
from nlmanip.objectdb.ply import read_ply
from nlmanip.pipeline import Pipeline
from nlmanip.scene import Scene


@pytest.fixture(scope="module")
def base(pipeline: Pipeline) -> Scene:
    return pipeline.scene("tabletop")


@pytest.fixture(scope="module")
def generator(base: Scene) -> LayoutGenerator:
    return LayoutGenerator.of(base)


def _world_points(scene: Scene) -> dict[str, np.ndarray]:
    return {o.id: o.pose.apply(read_ply(o.entry.require_cloud()).points_object) for o in scene}


def test_a_layout_depends_on_seed_and_index_only(generator: LayoutGenerator) -> None:
    again = LayoutGenerator.of(generator.base)
    assert generator.layout(3, 7) == again.layout(3, 7)
    # generating others first does not shift it
    assert again.layouts(3, 8)[7] == generator.layout(3, 7)
    assert generator.layout(3, 7) != generator.layout(3, 8)
    assert generator.layout(3, 7) != generator.layout(4, 7)


def test_layouts_keep_every_object_and_move_them(generator: LayoutGenerator, base: Scene) -> None:
    scene = generator.layout(0, 0)
    assert scene.ids() == base.ids()
    assert [o.color for o in scene] == [o.color for o in base]
    assert all(o.pose != b.pose for o, b in zip(scene, base, strict=True))


@pytest.mark.parametrize("index", range(12))
def test_objects_stand_upright_on_the_table_in_reach_and_apart(
    generator: LayoutGenerator, base: Scene, index: int
) -> None:
    scene = generator.layout(0, index)
    points = _world_points(scene)
    reach = ReachBox()
    for o, b in zip(scene, base, strict=True):
        assert o.pose.is_upright(1e-3)
        assert o.pose.position[2] == pytest.approx(b.pose.position[2])
        xy = points[o.id][:, :2]
        assert all(scene.table.contains_xy(float(x), float(y)) for x, y in xy), o.id
        cx, cy = xy.mean(axis=0)
        assert reach.x_min_m - 1e-6 <= cx <= reach.x_max_m + 1e-6, o.id
        assert abs(cy) <= reach.y_abs_max_m + 1e-6, o.id
        distance = np.hypot(cx, cy)
        assert scene.reach.min_m <= distance <= scene.reach.max_m
    ids = scene.ids()
    for i, a in enumerate(ids):
        tree = cKDTree(points[a][:, :2])
        for b in ids[i + 1 :]:
            gap, _ = tree.query(points[b][:, :2])
            assert gap.min() >= generator.margin_m - 1e-6, (a, b)


def test_an_impossible_margin_is_a_typed_error(base: Scene) -> None:
    crowded = LayoutGenerator.of(base, margin_m=0.5)
    crowded = LayoutGenerator(crowded.base, crowded.footprints, crowded.reach, 0.5, restarts=3)
    with pytest.raises(LayoutError, match="lower the margin"):
        crowded.layout(0, 0)


def test_each_instruction_gets_a_fair_share_of_the_layouts(generator: LayoutGenerator) -> None:
    texts = [instruction_for(0, i) for i in range(60)]
    assert {texts.count(t) for t in PAPER_INSTRUCTIONS} == {10}
    assert texts == [instruction_for(0, i) for i in range(60)]
    assert texts != [instruction_for(1, i) for i in range(60)]
    cases = layouts(generator, 0, 3)
    assert [c.index for c in cases] == [0, 1, 2]
    assert len({c.seed for c in cases}) == 3
