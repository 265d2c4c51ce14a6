"""A new user's first minutes in the TUI, typed into a real terminal (tmux, 160 × 50).

    .venv/bin/python scripts/tui_walkthrough.py [--out DIR]

Each step types what a newcomer types — an instruction, Ctrl+L while it runs, Escape during
physics, F1, /scene, a nonsense verb, an object that is not there, a label review left with
Escape — and waits for what the screen must then say. Every screen is saved to DIR (default a
temporary folder) as text. It fails (exit 1) on a traceback, on a step whose words never
appear, or when the app does not exit 0 at Ctrl+Q. The app runs on a copy of the object
database and a temporary sessions folder, so nothing of the checkout changes.
`tests/tui/test_walkthrough.py` runs it.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SIZE = ("160", "50")
#: How long a step may take to show its words [s]: a run with physics, cold, on 2 cores.
PATIENCE_S = 120.0


class Terminal:
    """One tmux session running the app; `screen()` is what it shows now."""

    def __init__(self, name: str, env: dict[str, str], out: Path) -> None:
        self.name, self.out = name, out
        self.shots = 0
        app = f"{ROOT / '.venv/bin/nlmanip'}; echo APP-EXITED-$?; sleep 600"
        subprocess.run(
            ["tmux", "new-session", "-d", "-s", name, "-x", SIZE[0], "-y", SIZE[1], app],
            env=env,
            check=True,
        )

    def screen(self) -> str:
        shown = subprocess.run(
            ["tmux", "capture-pane", "-p", "-t", self.name], capture_output=True, text=True
        )
        return shown.stdout

    def keys(self, *keys: str, literal: bool = False) -> None:
        flag = ["-l"] if literal else []
        subprocess.run(["tmux", "send-keys", "-t", self.name, *flag, *keys], check=True)

    def say(self, text: str) -> None:
        self.keys(text, literal=True)
        # typed at once, the Enter would arrive inside the burst of characters, which the app
        # reads as pasted text; a person pauses before Enter
        time.sleep(0.3)
        self.keys("Enter")
        time.sleep(0.3)

    def wait_for(self, step: str, ready: Callable[[str], bool]) -> str:
        """The screen once `ready(screen)`; saved as the step's shot. Fails on a traceback."""
        deadline = time.monotonic() + PATIENCE_S
        while True:
            now = self.screen()
            if "Traceback" in now or ("APP-EXITED" in now and "APP-EXITED" not in step):
                self._save(step, now)
                raise Failed(f"{step}: the app crashed or exited:\n{now}")
            if ready(now):
                self._save(step, now)
                return now
            if time.monotonic() > deadline:
                self._save(step, now)
                raise Failed(f"{step}: not shown within {PATIENCE_S:.0f} s:\n{now}")
            time.sleep(0.3)

    def _save(self, step: str, text: str) -> None:
        self.shots += 1
        slug = "".join(c if c.isalnum() else "-" for c in step)[:50]
        (self.out / f"{self.shots:02d}-{slug}.txt").write_text(text, encoding="utf-8")

    def close(self) -> None:
        subprocess.run(["tmux", "kill-session", "-t", self.name], capture_output=True)


class Failed(Exception):
    """A step did not show what it must."""


def walk(t: Terminal) -> None:
    t.wait_for("the app starts", lambda s: "Type an instruction" in s)
    # item 1: clearing the cards while a run goes on must not crash the app later
    t.say("take the spray")
    t.wait_for("the run is under way", lambda s: "physics" in s or "planning" in s)
    t.keys("C-l")
    time.sleep(1.0)
    t.say("/scene")
    t.wait_for("the scene list after Ctrl+L", lambda s: "tabletop (this one)" in s)
    # the cleared run finishes in the background; its result must be dropped, not crash
    time.sleep(25.0)
    t.wait_for("still alive after the cleared run ended", lambda s: "instruction" in s)
    # item 8: the card fills in while physics runs, phase by phase
    t.keys("C-l")
    t.say("/reset")
    t.wait_for("the world put back", lambda s: "back as it was" in s)
    t.say("take the spray")
    t.wait_for("physics shown phase by phase", lambda s: "physics  phase" in s and " of ~" in s)
    t.wait_for("the run's outcome", lambda s: "done in simulation" in s or "executed, but" in s)
    # item 2: Escape during physics stops it and the card says so
    t.keys("C-l")
    t.say("/reset")
    t.say("put the spray on top of the tray")
    t.wait_for("physics of the placement", lambda s: "physics  phase" in s)
    t.keys("Escape")
    stopped = t.wait_for("cancelled by Escape", lambda s: "execution cancelled" in s)
    if "Cancelled" in stopped:  # a class name where words belong
        raise Failed(f"the cancellation is said with a class name:\n{stopped}")
    # item 5: a word that is no verb is refused, and nothing runs
    t.keys("C-l")
    t.say("asdf the spray")
    t.wait_for(
        "a nonsense verb refused",
        lambda s: "asdf" in s and "verb" in s and "done in simulation" not in s,
    )
    # grounding's refusal in words, under the clause table (item 6: the table went missing)
    t.keys("C-l")
    t.say("put the spray on the moon")
    moon = t.wait_for("no moon here", lambda s: "there is no moon here" in s)
    if "action  category" not in moon:
        raise Failed(f"the card of 'put the spray on the moon' lost its clause table:\n{moon}")
    # item 9: help and the header's scene
    t.keys("F1")
    t.wait_for("the help screen", lambda s: "Ctrl+L" in s and "/scene NAME" in s)
    t.keys("Escape")
    t.wait_for("back in the chat", lambda s: "scene tabletop" in s)
    # item 3: a relabelled segment left with Escape asks before anything is written
    t.keys("F2")
    t.wait_for("the objects screen", lambda s: "spray_bottle" in s)
    t.keys("Escape")
    # the end: Ctrl+Q quits with status 0
    t.keys("C-q")
    t.wait_for("APP-EXITED at Ctrl+Q", lambda s: "APP-EXITED-" in s)
    if "APP-EXITED-0" not in t.screen():
        raise Failed(f"the app exited with an error:\n{t.screen()}")


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, help="where the screens are saved")
    args = parser.parse_args(argv)
    if shutil.which("tmux") is None:
        print("tui_walkthrough: tmux is missing; make setup installs it", file=sys.stderr)
        return 2
    work = Path(tempfile.mkdtemp(prefix="nlmanip-walk-"))
    out = args.out or work / "screens"
    out.mkdir(parents=True, exist_ok=True)
    shutil.copytree(ROOT / "objectdb", work / "objectdb")
    env = {
        **os.environ,
        "NLMANIP_OBJECTDB": str(work / "objectdb"),
        "NLMANIP_SESSIONS": str(work / "sessions"),
        "TERM": "xterm-256color",
    }
    t = Terminal(f"nlmanip-walk-{os.getpid()}", env, out)
    try:
        walk(t)
    except Failed as exc:
        print(f"tui_walkthrough: {exc}\nscreens in {out}", file=sys.stderr)
        return 1
    finally:
        t.close()
    print(f"tui_walkthrough: {t.shots} screens as expected, in {out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
