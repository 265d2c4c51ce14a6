"""Where the language batch is parsed: in this process, or spread over a Ray cluster.

Ray is optional and not a dependency: `RayExecutor` imports it only when asked for. Without
`RAY_ADDRESS` it starts a local Ray bound to loopback with no dashboard, so a benchmark never
opens a port to the network; with it, it joins the cluster that variable names.
"""

from __future__ import annotations

import importlib
import os
from collections.abc import Sequence
from types import MappingProxyType
from typing import TYPE_CHECKING, Any, Protocol

from nlmanip.benchmark.options import EXECUTORS
from nlmanip.benchmark.stages import TimedCall, parse_batch
from nlmanip.config import DataPaths, Settings
from nlmanip.errors import NlmanipError, ResourceMissing

if TYPE_CHECKING:
    from nlmanip.pipeline import Pipeline


class Executor(Protocol):
    name: str

    def parse(self, pipe: Pipeline, texts: Sequence[str]) -> list[TimedCall]: ...

    def close(self) -> None: ...


class LocalExecutor:
    """Everything in this process, with the caller's warm pipeline."""

    name = "local"

    def parse(self, pipe: Pipeline, texts: Sequence[str]) -> list[TimedCall]:
        return parse_batch(texts, pipe)

    def close(self) -> None:
        pass


class RayExecutor:
    """The batch cut into one chunk per CPU of the cluster, each parsed by a Ray task in its
    own warm pipeline; times are per instruction, as locally."""

    name = "ray"

    def __init__(self) -> None:
        try:
            self._ray: Any = importlib.import_module("ray")
        except ImportError as exc:
            raise ResourceMissing(
                "--executor ray needs Ray, which is optional: pip install ray "
                "(or use --executor local)"
            ) from exc
        self._started = False
        if not self._ray.is_initialized():
            if os.environ.get("RAY_ADDRESS"):
                self._ray.init(include_dashboard=False)
            else:
                self._ray.init(include_dashboard=False, _node_ip_address="127.0.0.1")
            self._started = True

    def parse(self, pipe: Pipeline, texts: Sequence[str]) -> list[TimedCall]:
        if not texts:
            return []
        cpus = max(1, int(self._ray.cluster_resources().get("CPU", 1)))
        size = -(-len(texts) // cpus)
        chunks = [list(texts[i : i + size]) for i in range(0, len(texts), size)]
        remote = self._ray.remote(_parse_chunk)
        settings = pipe.settings
        # Settings hold a mappingproxy, which does not pickle: send its parts
        parts = (settings.paths, dict(settings.components), settings.max_tokens)
        results: list[list[TimedCall]] = self._ray.get([remote.remote(c, *parts) for c in chunks])
        return [call for chunk in results for call in chunk]

    def close(self) -> None:
        if self._started:
            self._ray.shutdown()


def _parse_chunk(
    texts: Sequence[str], paths: DataPaths, components: dict[str, str], max_tokens: int
) -> list[TimedCall]:
    """A Ray task: the driver's settings (absolute paths), a pipeline of its own, warm."""
    from nlmanip.pipeline import Pipeline

    settings = Settings(paths, MappingProxyType(components), max_tokens)
    return parse_batch(texts, Pipeline(settings))


def make_executor(name: str) -> Executor:
    """The executor called `name` (`EXECUTORS`); `ResourceMissing` if Ray is not installed."""
    if name == "local":
        return LocalExecutor()
    if name == "ray":
        return RayExecutor()
    raise NlmanipError(f"there is no executor {name!r}; executors: {', '.join(EXECUTORS)}")
