"""What every fuzz test shares: a bounded budget and the rule for an acceptable error.

Budgets keep the whole folder near a minute on two cores; `NLMANIP_FUZZ_SCALE=10` runs ten times
as many examples of each test for a longer hunt.
"""

from __future__ import annotations

import os

from hypothesis import HealthCheck, settings

from nlmanip.errors import NlmanipError, StageFailed

SCALE = max(1, int(os.environ.get("NLMANIP_FUZZ_SCALE", "1")))


def budget(examples: int) -> settings:
    # The fixtures fuzz tests take (a catalogue, a scratch folder rewritten by each example)
    # are meant to be shared between examples, which the health check cannot know.
    return settings(
        max_examples=examples * SCALE,
        deadline=None,
        suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
    )


def typed(error: BaseException) -> bool:
    """An error nlmanip raised on purpose; `StageFailed` is how a component's bug surfaces."""
    return isinstance(error, NlmanipError) and not isinstance(error, StageFailed)
