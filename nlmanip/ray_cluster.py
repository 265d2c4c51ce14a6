"""One way into Ray for every batch command (`bench`, `capmap build`, `eval parse`).

Ray is the optional extra `nlmanip[ray]` (`make setup` installs it for development); without
it `--executor ray` is a typed `ResourceMissing` saying how to get it. The cluster is named the
same way everywhere: `--address HOST:PORT`, else `RAY_ADDRESS`, else none — then a private
local Ray starts, bound to 127.0.0.1 with no dashboard (CONTRACT.md: every socket nlmanip opens
itself is on loopback), and is shut down with every process it started when the batch ends,
also on Ctrl+C. Joining a cluster never shuts it down.

Ray ships tasks and actors by reference to this package, not by value: every node of a
cluster needs the project installed at the same path (README, "Batches on a Ray cluster"),
and the driver's absolute data paths must be readable there.
"""

from __future__ import annotations

import contextlib
import importlib
import logging
import os
import signal
import sys
import threading
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from types import ModuleType, TracebackType
from typing import Any, TypeVar

from nlmanip.errors import ResourceMissing

T = TypeVar("T")
#: How long Ray's own processes get to end after `ray.shutdown()` before they are killed [s].
REAP_GRACE_S = 3.0
#: What a user without Ray is told.
INSTALL_HINT = "pip install 'nlmanip[ray]' (make setup installs it), or use --executor local"


#: Ray's switch between a node reachable by others and a machine on its own: off, Ray takes
#: 127.0.0.1 as the node's address and binds its GCS, raylet and workers there instead of on
#: every interface (Ray turns a `_node_ip_address` of 127.0.0.1 into the outward address).
_SINGLE_MACHINE = ("RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER", "0")


def import_ray(private: bool = False) -> ModuleType:
    """The `ray` module, or `ResourceMissing` naming the extra. `private`: for a Ray of this
    machine alone, read by Ray when it is first imported (and inherited by its processes)."""
    if private and "ray" not in sys.modules:
        os.environ.setdefault(*_SINGLE_MACHINE)
    try:
        return importlib.import_module("ray")
    except ImportError as exc:
        raise ResourceMissing(
            f"--executor ray needs Ray, which is optional: {INSTALL_HINT}"
        ) from exc


def cluster_address(address: str | None = None) -> str | None:
    """The cluster to join: `address`, else `RAY_ADDRESS`, else None (a private local Ray)."""
    return address or os.environ.get("RAY_ADDRESS") or None


class RayCluster:
    """A connection for one batch: `with RayCluster(address, cpus) as ray: ...`.

    `cpus` sizes a private local Ray (default: this machine's CPUs) and is ignored when
    joining a cluster. A Ray already initialised in this process (a test, a notebook) is used
    as it is and left running.
    """

    def __init__(self, address: str | None = None, cpus: int | None = None) -> None:
        self.address = cluster_address(address)
        self.ray: Any = import_ray(private=self.address is None)
        self._cpus = cpus
        self._started = False

    def __enter__(self) -> RayCluster:
        ray = self.ray
        if ray.is_initialized():
            return self
        quiet: dict[str, Any] = {
            "include_dashboard": False,
            # workers' own output would land in the middle of `--json` on stdout
            "log_to_driver": False,
            "logging_level": logging.WARNING,
        }
        # ray.init puts in a SIGTERM handler of its own (sys.exit); a caller's handler — the
        # CLI's, which stops a batch as Ctrl+C does — is put back, or `kill` aborts mid-batch
        main = threading.current_thread() is threading.main_thread()
        before = signal.getsignal(signal.SIGTERM) if main else None
        if self.address:
            ray.init(address=self.address, **quiet)
        else:
            ray.init(
                num_cpus=self._cpus or os.cpu_count() or 1,
                _node_ip_address="127.0.0.1",
                **quiet,
            )
        if callable(before):
            signal.signal(signal.SIGTERM, before)
        self._started = True
        return self

    def cpus(self) -> int:
        """CPUs the cluster has (at least 1)."""
        return max(1, int(self.ray.cluster_resources().get("CPU", 1)))

    def map_chunks(
        self,
        fn: Callable[..., list[T]],
        items: Sequence[Any],
        *args: Any,
        chunks: int | None = None,
    ) -> list[T]:
        """`fn(chunk, *args)` as one Ray task per chunk (default one per CPU of the
        cluster), the results joined in the items' order. `fn` must return one result per
        item of its chunk; each task builds what it needs (a pipeline) once per chunk."""
        if not items:
            return []
        size = -(-len(items) // (chunks or self.cpus()))
        parts = [list(items[i : i + size]) for i in range(0, len(items), size)]
        remote = self.ray.remote(fn)
        results = self.ray.get([remote.remote(part, *args) for part in parts])
        return [result for chunk in results for result in chunk]

    def close(self) -> None:
        """Shut down the local Ray this connection started (with all its processes); a
        joined cluster is only disconnected from."""
        if self._started:
            session = _session_dir(self.ray)
            self.ray.shutdown()
            self._started = False
            if session:
                _reap(session)

    def __exit__(
        self,
        kind: type[BaseException] | None,
        error: BaseException | None,
        trace: TracebackType | None,
    ) -> None:
        self.close()


def _session_dir(ray: Any) -> str | None:
    """The private Ray's session folder, which every process it started names on its
    command line (private API: None where this Ray does not have it)."""
    node = getattr(getattr(ray, "_private", None), "worker", None)
    node = getattr(node, "_global_node", None)
    try:
        return str(node.get_session_dir_path()) if node is not None else None
    except Exception:
        return None


def _reap(session: str, grace_s: float = REAP_GRACE_S) -> None:
    """After `ray.shutdown()`, end what of this session is still running: its agents
    outlive the raylet by seconds to minutes (seen: the dashboard agent of a single-machine
    Ray), and a batch must leave no process behind."""
    deadline = time.monotonic() + grace_s
    while (left := _session_processes(session)) and time.monotonic() < deadline:
        time.sleep(0.2)
    for pid in left:
        with contextlib.suppress(OSError):
            os.kill(pid, signal.SIGKILL)


def _session_processes(session: str) -> list[int]:
    found = []
    for entry in Path("/proc").glob("[0-9]*/cmdline"):
        try:
            if session in entry.read_bytes().decode(errors="replace"):
                found.append(int(entry.parent.name))
        except OSError:
            continue
    return [pid for pid in found if pid != os.getpid()]
