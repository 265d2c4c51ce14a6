"""Import NLTK without its optional SciPy statistics: a second of start-up saved.

`nltk/__init__` imports `nltk.metrics.association`, which tries `from scipy.stats import
fisher_exact` and falls back to a stub when SciPy is absent. With SciPy installed (the grasp
stage needs it) that one import costs ~1 s, half the cold-start budget of `nlmanip parse`, for
a collocation statistic we never use. While NLTK loads, `scipy.stats` is made to look absent;
afterwards it imports normally for whoever needs it.
"""

from __future__ import annotations

import sys


def import_nltk() -> None:
    if "nltk" in sys.modules:
        return
    hide = "scipy.stats" not in sys.modules
    if hide:
        sys.modules["scipy.stats"] = None  # type: ignore[assignment]  # ImportError on import
    try:
        import nltk  # noqa: F401
    finally:
        if hide and sys.modules.get("scipy.stats", 0) is None:
            del sys.modules["scipy.stats"]
