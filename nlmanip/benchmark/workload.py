"""What the benchmark runs: the paper's six instructions, the eval corpora, the layouts."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from nlmanip.benchmark.layouts import LayoutGenerator
from nlmanip.evaluation import load_gold
from nlmanip.scene import Scene

#: The instructions the paper tested on its tabletop (section 5).
PAPER_INSTRUCTIONS = (
    "take the spray",
    "clean with the spray",
    "put the spray on top of the tray",
    "use the drill",
    "grab the drill",
    "put the drill to the right of the spray",
)
#: The gold corpora shipped with the project, parsed by the language benchmark.
EVAL_CORPORA = Path(__file__).resolve().parents[2] / "tests" / "data" / "eval"


@dataclass(frozen=True)
class Layout:
    """One benchmark case: a random scene, the instruction to carry out in it and the seed
    for goal sampling and the planners' RNG (the same for every planner)."""

    index: int
    scene: Scene
    instruction: str
    seed: int


def instruction_for(seed: int, index: int) -> str:
    """A paper instruction for layout `index`: each block of six layouts takes the six in a
    seeded random order, so every instruction gets a near-equal share of the layouts."""
    block, offset = divmod(index, len(PAPER_INSTRUCTIONS))
    order = np.random.default_rng([seed, block, 6]).permutation(len(PAPER_INSTRUCTIONS))
    return PAPER_INSTRUCTIONS[int(order[offset])]


def layouts(generator: LayoutGenerator, seed: int, count: int) -> list[Layout]:
    return [
        Layout(
            index=i,
            scene=generator.layout(seed, i),
            instruction=instruction_for(seed, i),
            seed=int(np.random.default_rng([seed, i, 1]).integers(2**31 - 1)),
        )
        for i in range(count)
    ]


def corpus_texts(folder: Path = EVAL_CORPORA) -> list[str]:
    """Every instruction of every `*.jsonl` corpus in `folder`, in file then line order."""
    return [r.text for path in sorted(folder.glob("*.jsonl")) for r in load_gold(path)]
