"""The core imports none of the heavy libraries: only stages' plugins and nlmanip.tui may."""

from __future__ import annotations

import pkgutil
import subprocess
import sys

import nlmanip

HEAVY = ("nltk", "open3d", "pybullet", "ompl", "meshcat", "textual")


def _core_modules() -> list[str]:
    names = []
    for info in pkgutil.walk_packages(nlmanip.__path__, "nlmanip."):
        if info.name.startswith("nlmanip.tui") or info.name == "nlmanip.__main__":
            continue
        names.append(info.name)
    return names


def test_core_modules_import_no_heavy_library() -> None:
    modules = _core_modules()
    assert "nlmanip.pipeline" in modules and "nlmanip.cli.parse" in modules
    code = (
        "import importlib, sys\n"
        f"for m in {modules!r}: importlib.import_module(m)\n"
        f"print(','.join(h for h in {HEAVY!r} if h in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "", f"core imported: {out.stdout.strip()}"


def test_only_the_tui_imports_textual() -> None:
    code = "import nlmanip.tui.app, sys; print('textual' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "True"
