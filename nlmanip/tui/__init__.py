"""The Textual terminal app. Only this package may import Textual."""

from __future__ import annotations


def run_app() -> int:
    from nlmanip.tui.app import NlmanipApp

    app = NlmanipApp()
    app.run()
    # an app that died of an exception says so in its return code: never exit 0 after it
    return app.return_code or 0
