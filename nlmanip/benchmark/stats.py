"""Order statistics of measured times; what a summary says when there is nothing to say."""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class TimeSummary:
    """How many times were measured and their median and 90th percentile [s] (None: none)."""

    count: int
    median_s: float | None
    p90_s: float | None

    @classmethod
    def of(cls, times_s: Iterable[float]) -> TimeSummary:
        values = np.asarray(list(times_s), float)
        if values.size == 0:
            return cls(0, None, None)
        return cls(int(values.size), float(np.median(values)), float(np.quantile(values, 0.9)))


def ratio(numerator: float | None, denominator: float | None) -> float | None:
    if numerator is None or denominator is None or denominator <= 0:
        return None
    return numerator / denominator
