"""pybullet without its banner: it prints its build time into C's stdout buffer, which would
land in `--json` output. Importing it (and connecting) here sends that to /dev/null."""

from __future__ import annotations

import os
import sys
from collections.abc import Iterator
from contextlib import contextmanager


@contextmanager
def c_stdout_silenced() -> Iterator[None]:
    sys.stdout.flush()
    saved = os.dup(1)
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, 1)
    try:
        yield
    finally:
        _libc_fflush()  # C stdio buffers: flush into /dev/null, not later onto the screen
        os.dup2(saved, 1)
        os.close(saved)
        os.close(devnull)


def _libc_fflush() -> None:
    import ctypes

    ctypes.CDLL(None).fflush(None)


def connect() -> int:
    """A new DIRECT physics client (no window), quietly."""
    with c_stdout_silenced():
        client: int = pb.connect(pb.DIRECT)
    return client


with c_stdout_silenced():
    import pybullet as pb

__all__ = ["c_stdout_silenced", "connect", "pb"]
