"""The app itself stays thin (as harlequin's does): screens and widgets do the work."""

from __future__ import annotations

from typing import ClassVar

from textual.app import App

from nlmanip.pipeline import Pipeline
from nlmanip.tui.screens.chat import ChatScreen
from nlmanip.tui.viewer_handle import ViewerHandle


class NlmanipApp(App[None]):
    """nlmanip's terminal app: chat-style instruction entry over one `Pipeline`."""

    TITLE = "nlmanip"
    SUB_TITLE = "language → grasp → motion"
    CSS_PATH = "app.tcss"
    BINDINGS: ClassVar = [("ctrl+q", "quit", "quit")]

    def __init__(
        self, pipeline: Pipeline | None = None, scene: str = "tabletop", execute: bool = True
    ) -> None:
        super().__init__()
        self.pipeline = pipeline or Pipeline()
        self.viewer = ViewerHandle(self.pipeline)
        self.scene_name = scene
        self.execute = execute

    def on_mount(self) -> None:
        self.push_screen(ChatScreen(self.scene_name, self.execute))

    def on_unmount(self) -> None:
        self.viewer.shutdown()
        self.pipeline.close()
