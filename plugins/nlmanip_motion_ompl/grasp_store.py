"""Grasps that do not depend on the scene, planned once per machine, not once per process.

A grasp of an object along an object-frame direction above a support plane (the integrated
planner's family members, the decoupled planner's database) depends only on the object's
files (cloud and labels, its `object.yaml`), the hand, the support, the direction, the fixed
seed and the grasp planner's code. Both planners memoise them; this store keeps them on disk
too (`<cache>/grasps/<key>.json.z`: typed JSON, compressed, written atomically), so a new
planner worker — the next `nlmanip plan`, each Ray worker of a bench — reads what an earlier
one planned instead of planning it again. The key hashes all of those inputs, the code
included (the sources of the grasp and hand components' packages and of the core code that
plans grasps), so an edit to the planner or a relabelled object plans afresh; a damaged
entry is planned again and rewritten. A grasp read back is the grasp that was planned, to
the last bit (`grasp_codec`: every number with its type and all its bits), so caching
changes no plan.
"""

from __future__ import annotations

import hashlib
import inspect
import json
import zlib
from collections.abc import Callable, Iterable
from functools import cache
from pathlib import Path
from typing import Any, TypeVar

from nlmanip.atomic import write_atomic
from nlmanip.pipeline import Pipeline
from nlmanip.stages.grasp import SupportPlane
from nlmanip_motion_ompl.grasp_codec import decode, encode

T = TypeVar("T")
#: Part of every key: a change to what is stored, or how, invalidates what was stored.
STORE_VERSION = 1


class GraspStore:
    """`get(pipe, name, hand, parts, plan)`: the stored result for object `name`, `hand`
    and the other key `parts`, else `plan()`'s, stored. Results are anything picklable (a
    grasp, a list of grasps, the reason there is none)."""

    def __init__(self, on_disk: bool = True) -> None:
        #: False: remember in this process only, keyed by name (unit tests' stand-in
        #: pipelines have no database to hash)
        self.on_disk = on_disk
        self._memory: dict[str, Any] = {}
        # what an object and hand contribute to a key, hashed once per pipeline (as the
        # grasps were memoised by name before)
        self._prefixes: dict[tuple[str, str], str] = {}
        #: since the store was made: results planned here, and results read back (from
        #: memory or disk) — what lets a timing say how warm it was
        self.planned = 0
        self.reused = 0

    def get(
        self, pipe: Pipeline, name: str, hand: str, parts: tuple[Any, ...], plan: Callable[[], T]
    ) -> T:
        if (name, hand) not in self._prefixes:
            self._prefixes[name, hand] = _prefix(pipe, name, hand) if self.on_disk else name
        text = repr((self._prefixes[name, hand], parts))
        key = hashlib.sha256(text.encode()).hexdigest()[:32]
        if key in self._memory:
            self.reused += 1
            return self._memory[key]
        path = pipe.settings.paths.cache / "grasps" / f"{key}.json.z" if self.on_disk else None
        found = _read(path) if path is not None else None
        if found is None:
            self.planned += 1
            found = (plan(),)
            if path is not None:
                # compressed: the areas' per-point masks are most of a grasp, and they repeat
                text = json.dumps(encode(found), separators=(",", ":"))
                write_atomic(path, zlib.compress(text.encode(), 6))
        else:
            self.reused += 1
        self._memory[key] = found[0]
        return found[0]

    def clear(self) -> None:
        self._memory.clear()
        self._prefixes.clear()


def _read(path: Path) -> tuple[Any] | None:
    try:
        data = decode(json.loads(zlib.decompress(path.read_bytes())))
    except FileNotFoundError:
        return None
    except (OSError, zlib.error, ValueError, TypeError, KeyError):
        return None  # a damaged or stale entry: plan again, rewrite it
    return data if isinstance(data, tuple) and len(data) == 1 else None


def _prefix(pipe: Pipeline, name: str, hand: str) -> str:
    entry = pipe.catalog.get(name)
    files = hashlib.sha256()
    for path in (entry.yaml_path, entry.require_cloud()):
        files.update(path.read_bytes())
    planner, model = pipe.grasp_planner, pipe.hand(hand)
    text = repr(
        (
            STORE_VERSION,
            files.hexdigest(),
            _code_digest(type(planner)),
            _code_digest(type(model)),
            type(planner).__name__,
            pipe.settings.component("grasp"),
            hand,
            repr(model.model()),  # the hand's whole geometry and kinematics, as plain values
        )
    )
    return hashlib.sha256(text.encode()).hexdigest()


@cache
def _code_digest(component: type) -> str:
    """The sources of a component's package and of the core code grasps are planned with
    (the pipeline's `plan_grasp`, the grasp, hand and region stages)."""
    from nlmanip import pipeline
    from nlmanip.stages import grasp, hand, regions

    package = Path(inspect.getfile(component)).parent
    core = [Path(inspect.getfile(m)) for m in (pipeline, grasp, hand, regions)]
    sources = sorted(package.glob("*.py")) + core
    digest = hashlib.sha256()
    for source in sources:
        digest.update(source.read_bytes())
    return digest.hexdigest()


def support_key(support: SupportPlane) -> tuple[float, ...]:
    """A support plane as a key part: its object-frame normal and offset, to the millimetre."""
    return rounded((*support.normal_object, support.offset_m), 3)


def rounded(values: Iterable[float], digits: int) -> tuple[float, ...]:
    """`values` rounded, as a key part: + 0.0 makes -0.0 (a yawed plane's normal) 0.0, which
    a dict key took for equal but the key's text does not."""
    return tuple(round(float(v), digits) + 0.0 for v in values)
