"""nlmanip: from a spoken-style manipulation instruction to a task-constrained grasp and motion.

The public API is `Pipeline` (see `nlmanip.pipeline`); stage outputs are the frozen dataclasses
of `nlmanip.stages`; every error is an `nlmanip.errors.NlmanipError`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

__version__ = "0.1.0"
__all__ = ["STAGES", "NlmanipError", "Pipeline", "Settings"]

if TYPE_CHECKING:
    from nlmanip.config import Settings
    from nlmanip.errors import NlmanipError
    from nlmanip.pipeline import STAGES, Pipeline


def __getattr__(name: str) -> Any:
    # Lazy: `import nlmanip` stays cheap for plugins that only need the hook markers.
    if name in ("Pipeline", "STAGES"):
        from nlmanip import pipeline

        return getattr(pipeline, name)
    if name == "Settings":
        from nlmanip.config import Settings

        return Settings
    if name == "NlmanipError":
        from nlmanip.errors import NlmanipError

        return NlmanipError
    raise AttributeError(f"module 'nlmanip' has no attribute {name!r}")
