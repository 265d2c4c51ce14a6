"""Object-database benchmarks (`make bench`): LCCP time per object and the quality table.

Target: clustering ≤ 1 s per object of ~5k points. The table scores raw LCCP + refinement
against the construction ground truth (per-label IoU, segments, over-/under-segmentation) and
the shipped, person-validated labels (agreement with the truth).
"""

from __future__ import annotations

import pytest

from nlmanip.objectdb.ply import read_ply
from nlmanip.objectdb.truth import quality_table
from nlmanip.pipeline import Pipeline


@pytest.fixture(scope="module")
def pipe() -> Pipeline:
    return Pipeline()


@pytest.mark.parametrize("name", ["drill", "spray_bottle", "mug", "bread"])
def test_cluster_one_object(benchmark, pipe: Pipeline, name: str) -> None:  # type: ignore[no-untyped-def]
    entry = pipe.catalog.get(name)
    cloud = read_ply(entry.require_cloud())
    benchmark.extra_info["points"] = len(cloud)
    seg = benchmark(pipe.clusterer.segment, cloud, entry.kind)
    assert seg.segments


def test_quality_table(benchmark, pipe: Pipeline, capsys) -> None:  # type: ignore[no-untyped-def]
    rows = benchmark.pedantic(quality_table, args=(pipe,), rounds=1, iterations=1)
    with capsys.disabled():
        print("\n\nobject         kind       points segs over under  IoU_E  IoU_A  shipped")
        for r in rows:
            raw, seg = r["raw"], r["segmentation"]
            e = f"{raw['iou_E']:.2f}" if "iou_E" in raw else "  - "
            a = f"{raw['iou_A']:.2f}" if "iou_A" in raw else "  - "
            print(
                f"{r['object']:<14} {r['kind']:<10} {r['points']:>6} {seg['segments']:>4} "
                f"{seg['over_segmented_parts']:>4} {seg['under_segmented_segments']:>5}  "
                f"{e:>5}  {a:>5}  {r['shipped_agreement']:.3f}"
            )
    benchmark.extra_info["table"] = [
        {k: r[k] for k in ("object", "raw", "shipped_agreement")} for r in rows
    ]
