"""pybullet without its banner: it prints its build time into C's stdout buffer, which would
land in `--json` output. Importing it (and connecting) here sends that to /dev/null."""

from __future__ import annotations

import os
import sys
from collections.abc import Iterator
from contextlib import contextmanager


@contextmanager
def c_stdout_silenced() -> Iterator[None]:
    """C-level stdout and stderr to /dev/null for the block (Python's own streams untouched)."""
    sys.stdout.flush()
    sys.stderr.flush()
    saved = [os.dup(1), os.dup(2)]
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, 1)
    os.dup2(devnull, 2)
    try:
        yield
    finally:
        _libc_fflush()  # C stdio buffers: flush into /dev/null, not later onto the screen
        os.dup2(saved[0], 1)
        os.dup2(saved[1], 2)
        for fd in (*saved, devnull):
            os.close(fd)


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
