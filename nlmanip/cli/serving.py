"""Serving a viewer until the user interrupts: shared by `nlmanip view` and `plan --view`."""

from __future__ import annotations

import signal
import threading
import time
from types import FrameType


def wait_for_interrupt() -> None:
    """Block until SIGINT or SIGTERM, then return (the caller closes its viewer).

    Both signals are (re)installed here because "serves until interrupted" must hold
    whatever the parent left behind: a process started in the background of a shell without
    job control inherits SIGINT *ignored* and would otherwise sleep forever, and the default
    SIGTERM would end it without closing the viewer's server.
    """
    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGINT, signal.default_int_handler)
        signal.signal(signal.SIGTERM, _interrupt)
    try:
        while True:
            time.sleep(3600)
    except KeyboardInterrupt:
        return


def _interrupt(signum: int, frame: FrameType | None) -> None:
    raise KeyboardInterrupt
