"""`/view` in the chat: the real meshcat server on loopback, its URL in the chat, every run
drawn in it, and no server left behind when the app exits."""

from __future__ import annotations

import base64
import re
import socket
import urllib.request
from dataclasses import replace
from pathlib import Path

import pytest
import umsgpack
from pilot import say
from textual.widgets import Static

from nlmanip.config import Settings
from nlmanip.pipeline import Pipeline
from nlmanip.tui.app import NlmanipApp
from nlmanip.tui.widgets.instruction_card import InstructionCard

pytestmark = pytest.mark.slow
URL = re.compile(r"http://127\.0\.0\.1:(\d+)/static/")


def _shown(app: NlmanipApp) -> list[str]:
    return [str(s.render()) for s in app.screen.query(".note, .error").results(Static)]


def _listening(port: int) -> bool:
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        for line in Path(table).read_text().splitlines()[1:]:
            local, state = line.split()[1], line.split()[3]
            if state == "0A" and int(local.rsplit(":", 1)[1], 16) == port:
                return True
    return False


async def test_view_prints_a_loopback_url_and_the_server_stops_at_exit(
    db_pipeline: Pipeline,
) -> None:
    app = NlmanipApp(db_pipeline, scene="two_spoons", execute=False)
    async with app.run_test() as pilot:
        await say(pilot, "/view")
        found = [m for line in _shown(app) if (m := URL.search(line))]
        assert found, _shown(app)
        port = int(found[0].group(1))
        page = urllib.request.urlopen(found[0].group(0), timeout=10).read().decode()
        assert "meshcat" in page.lower()
        server = app.viewer._viewer._server  # type: ignore[union-attr,attr-defined]
        assert server is not None and server.poll() is None
        # before any instruction the page shows the scene the chat is in, not an empty grid
        await app.workers.wait_for_complete()
        tree = app.viewer._viewer.static_html()  # type: ignore[union-attr]
        drawn = {
            c["path"]
            for b in re.findall(r'base64,([A-Za-z0-9+/=]+)"', tree)
            for c in [umsgpack.unpackb(base64.b64decode(b))]
        }
        assert {"/meshcat/scene/objects/spoon_1", "/meshcat/legend"} <= drawn, sorted(drawn)
    assert server.poll() is not None, "the app left its viewer's server running"
    assert not _listening(port)


async def test_view_off_closes_it_and_a_busy_port_is_a_plain_error(
    db_pipeline: Pipeline,
) -> None:
    app = NlmanipApp(db_pipeline, scene="two_spoons", execute=False)
    with socket.socket() as busy:
        busy.bind(("127.0.0.1", 0))
        busy.listen()
        port = busy.getsockname()[1]
        async with app.run_test() as pilot:
            await say(pilot, f"/view {port}")
            assert any(f"is port {port} free?" in line for line in _shown(app)), _shown(app)
            assert not app.viewer.running
            await say(pilot, "/view off")
            assert _shown(app)[-1] == "no viewer runs"
            await pilot.press("f5")
            await app.workers.wait_for_complete()
            await pilot.pause()
            assert app.viewer.running
            await pilot.press("f5")
            await app.workers.wait_for_complete()
            await pilot.pause()
            assert _shown(app)[-1] == "the 3-D viewer is closed" and not app.viewer.running
            assert not any("Traceback" in line for line in _shown(app))


async def test_an_instruction_updates_the_views(tmp_path: Path) -> None:
    settings = Settings.load()  # the real object database; the run's session into tmp_path
    pipeline = Pipeline(replace(settings, paths=replace(settings.paths, sessions=tmp_path)))
    app = NlmanipApp(pipeline, scene="tabletop")
    async with app.run_test(size=(120, 40)) as pilot:
        await say(pilot, "/view")
        await say(pilot, "take the spray")
        card = app.screen.query_one(InstructionCard)
        assert not card.busy
        viewer = app.viewer._viewer  # type: ignore[attr-defined]
        assert viewer is not None
        html = viewer.static_html()
        # the physics outcome is tests/integration's; here no view may have failed to draw
        assert not [line for line in _shown(app) if "view" in line and "not drawn" in line]
    drawn = {base64.b64decode(b)[:400] for b in re.findall(r'base64,([A-Za-z0-9+/=]+)"', html)}
    assert any(b"set_animation" in d for d in drawn), "the run's trajectory was not drawn"
    assert any(b"/meshcat/clouds/spray_bottle_1" in d for d in drawn)
