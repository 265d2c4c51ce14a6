"""The app's one 3-D viewer: started by `/view` off the UI thread, closed by `/view off` and
when the app exits.

Starting a server takes seconds and happens in a worker thread while the app may be quitting;
the lock makes start, stop and shutdown take turns, so a server that finishes starting after
the app closed is stopped at once instead of outliving the app.
"""

from __future__ import annotations

import threading
from collections.abc import Callable, Sequence

from nlmanip.errors import ConfigError, NlmanipError
from nlmanip.pipeline import Pipeline
from nlmanip.scene import Scene
from nlmanip.stages.view import Viewer
from nlmanip.stages.view_updates import LiveView


class ViewerHandle:
    """Owns at most one running `Viewer` of `pipeline`'s configured kind."""

    def __init__(self, pipeline: Pipeline) -> None:
        self.pipeline = pipeline
        self._lock = threading.Lock()
        self._viewer: Viewer | None = None
        self._shut = False

    @property
    def running(self) -> bool:
        return self._viewer is not None

    def start(self, port: int | None = None) -> str:
        """The viewer's URL, starting it first if needed (blocks: call from a worker)."""
        with self._lock:
            if self._shut:
                raise NlmanipError("the app is closing; no viewer is started")
            if self._viewer is None:
                viewer = self.pipeline.viewer()
                if port is not None:
                    if not hasattr(viewer, "port"):
                        raise ConfigError(
                            f"the {viewer.name} viewer takes no port; say /view without one"
                        )
                    viewer.port = port
                try:
                    _ = viewer.url  # starts the server
                except BaseException:
                    viewer.close()
                    raise
                self._viewer = viewer
            return self._viewer.url

    def stop(self) -> bool:
        """Close the viewer; False when none was running."""
        with self._lock:
            viewer, self._viewer = self._viewer, None
        if viewer is None:
            return False
        viewer.close()
        return True

    def shutdown(self) -> None:
        """At exit: stop the viewer and refuse to start another."""
        with self._lock:
            self._shut = True
        self.stop()

    def draw(self, scene: Scene, arm_q_rad: Sequence[float] | None = None) -> None:
        """Show `scene` with the robot (its arm at `arm_q_rad`) in the running viewer, so a
        viewer opened between runs shows the world as it is, not an empty grid."""
        viewer = self._viewer
        if viewer is None:
            return
        view = LiveView(viewer, self.pipeline, scene)
        try:
            view.draw_scene(arm_q_rad)
        finally:
            view.close()

    def live(self, scene: Scene, on_error: Callable[[str], None]) -> LiveView | None:
        """A `LiveView` drawing one run in the viewer, or None while no viewer runs."""
        viewer = self._viewer
        if viewer is None:
            return None
        return LiveView(viewer, self.pipeline, scene, on_error=on_error)
