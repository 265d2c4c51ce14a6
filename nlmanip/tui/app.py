"""The app itself stays thin (as harlequin's does): screens and widgets do the work."""

from __future__ import annotations

from collections.abc import Iterable
from typing import ClassVar

from textual.app import App, SystemCommand
from textual.screen import Screen

from nlmanip.pipeline import Pipeline
from nlmanip.scene import list_scenes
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

    def get_system_commands(self, screen: Screen[object]) -> Iterable[SystemCommand]:
        """The chat's commands in the palette (Ctrl+P), beside Textual's own."""
        yield from super().get_system_commands(screen)
        chat = next((s for s in self.screen_stack if isinstance(s, ChatScreen)), None)
        if chat is None:
            return
        yield SystemCommand("Help", "keys, commands and examples (F1)", chat.action_help)
        yield SystemCommand("Objects", "the object database (F2)", chat.action_objects)
        yield SystemCommand("Plugins", "installed components (F3)", chat.action_plugins)
        yield SystemCommand("Sessions", "recorded sessions (F4)", chat.action_sessions)
        yield SystemCommand("Views", "3-D views in a browser (F5)", chat.action_view)
        yield SystemCommand("Reset", "the scene back as it was", lambda: chat.command("/reset"))
        yield SystemCommand("Clear", "clear the cards (Ctrl+L)", chat.action_clear)
        for name in list_scenes(self.pipeline.settings.paths.objectdb):
            yield SystemCommand(
                f"Scene {name}",
                f"switch to the {name} scene",
                lambda n=name: chat.command(f"/scene {n}"),
            )

    def on_unmount(self) -> None:
        self.viewer.shutdown()
        self.pipeline.close()
