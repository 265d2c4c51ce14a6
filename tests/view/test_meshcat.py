"""The meshcat view: served on loopback only, and a real browser really draws the scene."""

from __future__ import annotations

import shutil
import signal
import socket
import subprocess
import sys
import urllib.request
from pathlib import Path

import numpy as np
import pytest

NLMANIP = [sys.executable, "-m", "nlmanip"]
pytestmark = pytest.mark.slow


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@pytest.fixture(scope="module")
def served() -> tuple[subprocess.Popen[str], str, int]:  # type: ignore[misc]
    port = free_port()
    proc = subprocess.Popen(
        [*NLMANIP, "view", "--scene", "tabletop", "--port", str(port)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    assert proc.stdout is not None
    url = proc.stdout.readline().strip()
    yield proc, url, port
    proc.send_signal(signal.SIGINT)
    proc.wait(timeout=15)


def listening_addresses(port: int) -> set[str]:
    """Local addresses with a listening TCP socket on `port` (from /proc/net/tcp{,6})."""
    found = set()
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        for line in Path(table).read_text().splitlines()[1:]:
            local, state = line.split()[1], line.split()[3]
            address, hex_port = local.rsplit(":", 1)
            if state == "0A" and int(hex_port, 16) == port:
                found.add(address)
    return found


def test_the_url_is_the_first_line_and_on_loopback(
    served: tuple[subprocess.Popen[str], str, int],
) -> None:
    _, url, port = served
    assert url == f"http://127.0.0.1:{port}/static/"
    page = urllib.request.urlopen(url, timeout=10).read().decode()
    assert "meshcat" in page.lower()
    assert listening_addresses(port) == {"0100007F"}, "the viewer must listen on 127.0.0.1 only"


def test_a_headless_browser_draws_the_scene(
    served: tuple[subprocess.Popen[str], str, int], tmp_path: Path
) -> None:
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    assert chromium, "make setup installs Debian's chromium"
    _, url, _ = served
    shot = tmp_path / "view.png"
    subprocess.run(
        [
            chromium, "--headless", "--no-sandbox", "--enable-unsafe-swiftshader",
            "--window-size=900,700", "--virtual-time-budget=10000", f"--screenshot={shot}", url,
        ],
        capture_output=True, timeout=120, check=False,
    )  # fmt: skip
    assert shot.is_file()
    from PIL import Image

    pixels = np.asarray(Image.open(shot).convert("RGB")).astype(int)
    r, g, b = pixels[..., 0], pixels[..., 1], pixels[..., 2]
    # meshcat's background is a blue gradient: the table (tan), the drill (orange) and the
    # tray (brown) are the warm pixels, and they must be there — a blank canvas has none
    warm = (r > b + 40) & (r > 90)
    assert warm.mean() > 0.02, f"only {warm.mean():.3%} of the screenshot shows the scene"
    drill = (r > 200) & (g > 80) & (g < 160) & (b < 80)
    assert drill.sum() > 50, "the orange drill is not drawn"


def test_html_export_is_self_contained(tmp_path: Path) -> None:
    page = tmp_path / "scene.html"
    out = subprocess.run(
        [*NLMANIP, "view", "--scene", "kitchen", "--html", str(page)],
        capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert out.returncode == 0, out.stderr
    text = page.read_text()
    assert "<html" in text.lower() and len(text) > 100_000 and "http://" not in text[:2000]
