"""Language-stage benchmarks (`make bench`; never part of `make test`).

Targets from the issue: warm parse median <= 10 ms per instruction; `nlmanip parse` cold start
<= 2 s; 500 lines through `--jsonl` well under 20 s including start-up.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from nlmanip.pipeline import Pipeline

EVAL = Path(__file__).resolve().parent.parent / "tests" / "data" / "eval"
TEXTS = [
    json.loads(line)["text"]
    for name in ("paper_instructions.jsonl", "dev_external.jsonl")
    for line in (EVAL / name).read_text().splitlines()
    if line.strip()
]


@pytest.fixture(scope="module")
def pipeline() -> Pipeline:
    pipe = Pipeline()
    pipe.parse("warm up")  # builds the parser and loads the lexicon
    return pipe


def test_warm_parse_one_paper_instruction(benchmark, pipeline: Pipeline) -> None:  # type: ignore[no-untyped-def]
    text = "Take the mug that is behind the plate and put it on the tray"
    result = benchmark(pipeline.parse, text)
    assert len(result.clauses) == 2


def test_warm_parse_corpus_per_instruction(benchmark, pipeline: Pipeline) -> None:  # type: ignore[no-untyped-def]
    """One round parses all 65 corpus instructions; the stats are divided per instruction."""

    def corpus() -> None:
        for text in TEXTS:
            pipeline.parse(text)

    benchmark.pedantic(corpus, rounds=10, warmup_rounds=1)
    benchmark.extra_info["instructions"] = len(TEXTS)
    benchmark.extra_info["median_ms_per_instruction"] = benchmark.stats["median"] / len(TEXTS) * 1e3


def test_cold_start_nlmanip_parse(benchmark) -> None:  # type: ignore[no-untyped-def]
    cmd = [sys.executable, "-m", "nlmanip", "parse", "--json", "put the spray on top of the tray"]
    out = benchmark.pedantic(lambda: subprocess.run(cmd, capture_output=True, check=True), rounds=5)
    assert json.loads(out.stdout)["error"] is None


def test_jsonl_500_lines(benchmark) -> None:  # type: ignore[no-untyped-def]
    lines = "\n".join((TEXTS * 10)[:500]) + "\n"
    cmd = [sys.executable, "-m", "nlmanip", "parse", "--jsonl"]
    out = benchmark.pedantic(
        lambda: subprocess.run(cmd, input=lines, capture_output=True, text=True, check=True),
        rounds=3,
    )
    assert len(out.stdout.splitlines()) == 500
