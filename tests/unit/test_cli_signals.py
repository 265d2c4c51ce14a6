"""`kill` exits 143 and Ctrl+C 130 (CONTRACT.md), whatever the library the signal lands in does
with the exception: Ray's blocking `ray.get` swallows the handler's exception and raises a
plain KeyboardInterrupt of its own, which made a `kill`ed Ray bench exit 130 now and then."""

from __future__ import annotations

import argparse
import os
import signal
import time
from collections.abc import Callable, Iterator

import pytest

import nlmanip.cli as cli


def _as_ray_get_does() -> int:
    try:
        os.kill(os.getpid(), signal.SIGTERM)
        time.sleep(5)  # the handler runs here
    except KeyboardInterrupt:
        raise KeyboardInterrupt from None
    return 0


def _ctrl_c() -> int:
    raise KeyboardInterrupt


@pytest.fixture
def default_sigterm() -> Iterator[None]:
    before = signal.signal(signal.SIGTERM, signal.SIG_DFL)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, before)


def _with_command(monkeypatch: pytest.MonkeyPatch, run: Callable[[], int]) -> None:
    def build_parser() -> argparse.ArgumentParser:
        parser = argparse.ArgumentParser(prog="nlmanip")
        parser.add_argument("--traceback", action="store_true")
        sub = parser.add_subparsers(dest="command")
        sub.add_parser("work").set_defaults(run=lambda _args: run())
        return parser

    monkeypatch.setattr(cli, "build_parser", build_parser)


@pytest.mark.usefixtures("default_sigterm")
def test_sigterm_exits_143_though_a_library_turned_it_into_a_plain_interrupt(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    _with_command(monkeypatch, _as_ray_get_does)
    assert cli.main(["work"]) == 143
    assert capsys.readouterr().err == "nlmanip: terminated\n"


@pytest.mark.usefixtures("default_sigterm")
def test_ctrl_c_after_an_earlier_sigterm_in_the_same_process_still_exits_130(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    _with_command(monkeypatch, _as_ray_get_does)
    assert cli.main(["work"]) == 143
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    _with_command(monkeypatch, _ctrl_c)
    capsys.readouterr()
    assert cli.main(["work"]) == 130
    assert capsys.readouterr().err == "nlmanip: interrupted\n"
