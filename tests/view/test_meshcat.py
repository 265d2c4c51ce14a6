"""The meshcat view: served on loopback only, and a real browser really draws the scene."""

from __future__ import annotations

import shutil
import signal
import socket
import subprocess
import sys
import time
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


def test_plan_view_keeps_serving_the_run_and_stdout_stays_one_json_object() -> None:
    import json

    proc = subprocess.Popen(
        [*NLMANIP, "plan", "--scene", "tabletop", "--json", "--seed", "1", "--view",
         "take the spray"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )  # fmt: skip
    assert proc.stdout is not None and proc.stderr is not None
    try:
        first = proc.stderr.readline()
        assert first.startswith("views at http://127.0.0.1:"), first
        url = first.split()[-1]
        data = json.loads(proc.stdout.readline())
        assert data["error"] is None and data["simulation"]["success"], data["simulation"]
        assert "serving" in proc.stderr.readline()
        assert proc.poll() is None, "the server stays up after the plan"
        page = urllib.request.urlopen(url, timeout=10).read().decode()
        assert "meshcat" in page.lower()
    finally:
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=30)
    assert proc.returncode == 0 and out == "" and "Traceback" not in err, err


def test_a_killed_parent_takes_its_viewer_server_with_it() -> None:
    code = (
        "from nlmanip.pipeline import Pipeline\n"
        "v = Pipeline().viewer(); print(v.url, v._server.pid, flush=True)\n"
        "import time; time.sleep(60)\n"
    )
    parent = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True)
    assert parent.stdout is not None
    url, pid = parent.stdout.readline().split()
    parent.kill()  # no finally, no atexit: only the closed pipe tells the server
    parent.wait(timeout=10)
    for _ in range(50):
        if not Path(f"/proc/{pid}").exists() or "zombie" in _state(int(pid)):
            break
        time.sleep(0.1)
    else:
        pytest.fail(f"the server {pid} outlived its killed parent")
    port = int(url.split(":")[2].split("/")[0])
    # the kernel drops the listening socket a moment after the process is reaped
    for _ in range(50):
        if not listening_addresses(port):
            break
        time.sleep(0.1)
    assert listening_addresses(port) == set()


def _state(pid: int) -> str:
    try:
        return Path(f"/proc/{pid}/status").read_text().lower()
    except FileNotFoundError:
        return "zombie"


def _ignore_sigint() -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)


@pytest.mark.parametrize("stop", [signal.SIGINT, signal.SIGTERM])
def test_view_stops_on_interrupt_even_started_with_sigint_ignored(stop: signal.Signals) -> None:
    """A background job of a shell without job control inherits SIGINT ignored: the viewer
    must still stop on it (and on SIGTERM), closing its server, not sleep forever."""
    proc = subprocess.Popen(
        [*NLMANIP, "view", "--scene", "tabletop", "--port", str(free_port())],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        preexec_fn=_ignore_sigint,
    )
    assert proc.stdout is not None
    url = proc.stdout.readline().strip()
    port = int(url.split(":")[2].split("/")[0])
    assert listening_addresses(port)
    proc.send_signal(stop)
    try:
        _, err = proc.communicate(timeout=15)
    except subprocess.TimeoutExpired:
        proc.kill()
        pytest.fail(f"the viewer ignored {stop.name}")
    assert proc.returncode == 0 and "Traceback" not in err, err
    for _ in range(50):
        if not listening_addresses(port):
            break
        time.sleep(0.1)
    assert listening_addresses(port) == set()
