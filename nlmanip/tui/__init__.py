"""The Textual terminal app. Only this package may import Textual."""

from __future__ import annotations


def run_app() -> int:
    from nlmanip.tui.app import NlmanipApp

    NlmanipApp().run()
    return 0
