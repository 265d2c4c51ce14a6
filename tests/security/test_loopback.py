"""Every socket nlmanip opens is on loopback (CONTRACT.md): the viewer's web and ZMQ ports, for
every registered viewer in process and for `nlmanip view` as a command, child processes
included.

Sockets are attributed to processes through their inodes (`/proc/<pid>/fd` → `socket:[n]`) and
looked up in `/proc/net/{tcp,tcp6,udp,udp6}`; where `ss` is installed its view of the same
processes' listening sockets is checked too.
"""

from __future__ import annotations

import os
import re
import shutil
import signal
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import pytest

from nlmanip.pipeline import Pipeline

VIEWERS = Pipeline().registry.names("viewer")
_IPV6_LOOPBACK = "00000000000000000000000001000000"  # ::1 as /proc/net/tcp6 prints it
_IPV4_MAPPED = "0000000000000000FFFF0000"  # ::ffff:a.b.c.d


def _is_loopback(hex_address: str) -> bool:
    """127.0.0.0/8, ::1 or ::ffff:127.x, in /proc/net's hex (IPv4 words little-endian, so
    127.x.y.z ends in 7F)."""
    address = hex_address.upper()
    if len(address) == 8:
        return address.endswith("7F")
    return address == _IPV6_LOOPBACK or (
        address.startswith(_IPV4_MAPPED) and address.endswith("7F")
    )


def _tree(pid: int) -> set[int]:
    """`pid` and all its descendants."""
    parents: dict[int, int] = {}
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        parents[int(stat.parent.name)] = int(fields[1])
    found, frontier = {pid}, [pid]
    while frontier:
        parent = frontier.pop()
        children = [p for p, pp in parents.items() if pp == parent and p not in found]
        found.update(children)
        frontier += children
    return found


def _socket_inodes(pids: set[int]) -> set[str]:
    inodes = set()
    for pid in pids:
        with_fds = Path(f"/proc/{pid}/fd")
        try:
            links = [os.readlink(fd) for fd in with_fds.iterdir()]
        except OSError:
            continue
        inodes.update(link[8:-1] for link in links if link.startswith("socket:["))
    return inodes


def _inet_sockets(pids: set[int]) -> list[tuple[str, str, int, str]]:
    """(table, local address hex, local port, state) of every IP socket the processes own."""
    inodes = _socket_inodes(pids)
    out = []
    for table in ("tcp", "tcp6", "udp", "udp6"):
        for line in Path(f"/proc/net/{table}").read_text().splitlines()[1:]:
            cols = line.split()
            if cols[9] in inodes:
                address, port = cols[1].rsplit(":", 1)
                out.append((table, address, int(port, 16), cols[3]))
    return out


def _assert_loopback_only(pids: set[int]) -> None:
    sockets = _inet_sockets(pids)
    assert any(state == "0A" for table, _, _, state in sockets if table.startswith("tcp")), (
        f"no listening socket found for processes {sorted(pids)}: the check would be vacuous"
    )
    outside = [s for s in sockets if not _is_loopback(s[1])]
    assert not outside, f"sockets not on loopback: {outside}"
    if shutil.which("ss"):
        listing = subprocess.run(
            ["ss", "-Hltnup"], capture_output=True, text=True, timeout=10, check=True
        ).stdout
        for line in listing.splitlines():
            owners = {int(p) for p in re.findall(r"pid=(\d+)", line)}
            if owners & pids:
                local = line.split()[4]
                assert local.startswith(("127.", "[::1]", "[::ffff:127.")), line


def test_the_loopback_check_knows_loopback_from_the_rest() -> None:
    assert _is_loopback("0100007F") and _is_loopback("0200007F")
    assert _is_loopback("00000000000000000000000001000000")
    assert _is_loopback("0000000000000000FFFF00000100007F")
    assert not _is_loopback("00000000") and not _is_loopback("0100A8C0")  # 0.0.0.0, 192.168.0.1
    assert not _is_loopback("00000000000000000000000000000000")  # ::


@pytest.mark.parametrize("name", VIEWERS)
def test_a_viewer_in_process_listens_on_loopback_only(name: str) -> None:
    pipe = Pipeline()
    pipe.settings = pipe.settings.with_components(viewer=name)
    viewer = pipe.viewer()
    try:
        viewer.show_scene(pipe.scene("tabletop"))
        assert viewer.url.startswith(("http://127.0.0.1:", "http://localhost:"))
        _assert_loopback_only(_tree(os.getpid()))
    finally:
        viewer.close()


@pytest.fixture()
def view_command() -> Iterator[subprocess.Popen[str]]:
    proc = subprocess.Popen(
        [sys.executable, "-m", "nlmanip", "view", "--scene", "tabletop"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )  # fmt: skip
    try:
        yield proc
    finally:
        proc.send_signal(signal.SIGINT)
        try:
            proc.wait(timeout=15)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait(timeout=5)


def test_nlmanip_view_and_its_children_listen_on_loopback_only(
    view_command: subprocess.Popen[str],
) -> None:
    assert view_command.stdout is not None
    url = view_command.stdout.readline().strip()
    assert url.startswith("http://127.0.0.1:"), url
    _assert_loopback_only(_tree(view_command.pid))


def test_nlmanip_view_leaves_no_process_behind(view_command: subprocess.Popen[str]) -> None:
    assert view_command.stdout is not None
    view_command.stdout.readline()
    family = _tree(view_command.pid)
    assert len(family) > 1, "the viewer runs its server as a child process"
    view_command.send_signal(signal.SIGINT)
    view_command.wait(timeout=15)
    deadline = time.monotonic() + 10
    while (alive := [p for p in family if not _gone(p)]) and time.monotonic() < deadline:
        time.sleep(0.2)
    assert not alive, f"left behind: {alive}"


def _gone(pid: int) -> bool:
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0] == "Z"
    except OSError:
        return True


def test_a_private_local_ray_listens_on_loopback_only() -> None:
    """`--executor ray` without an address starts its own Ray: the GCS, the raylet, its
    agents and workers must not listen beyond this machine."""
    from nlmanip.ray_cluster import RayCluster

    def _pids(items: list[int]) -> list[int]:  # nested: Ray ships it by value
        return [os.getpid() for _ in items]

    with RayCluster(cpus=1) as cluster:
        assert cluster.map_chunks(_pids, [0]) != [os.getpid()]  # a worker really started
        _assert_loopback_only(_tree(os.getpid()))
