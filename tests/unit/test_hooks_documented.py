"""Every hook in hookspecs.py is documented in plugins/README.md, and every kind too."""

from __future__ import annotations

import ast
import inspect
import re
from pathlib import Path

from nlmanip import hookspecs
from nlmanip.registry import COMPONENT_KINDS

README = Path(__file__).resolve().parents[2] / "plugins" / "README.md"


def test_every_hook_is_in_the_plugin_docs() -> None:
    hooks = [
        n for n, f in inspect.getmembers(hookspecs, inspect.isfunction) if n.startswith("nlmanip_")
    ]
    assert len(hooks) >= 5
    text = README.read_text()
    missing = [h for h in hooks if f"### `{h}(" not in text]
    assert not missing, f"hooks missing from plugins/README.md: {missing}"


def test_every_component_kind_and_its_registration_method_is_documented() -> None:
    text = README.read_text()
    for kind, base in COMPONENT_KINDS.items():
        assert f"`{base.__name__}`" in text, f"interface {base.__name__} undocumented"
        assert f"add_{kind}" in text, f"registry.add_{kind} undocumented"


def test_the_worked_examples_are_valid_python_and_the_example_packages_exist() -> None:
    text = README.read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, re.S)
    assert len(blocks) >= 8
    for block in blocks:
        ast.parse(block)
    for package in ("nlmanip_parser_keyword", "nlmanip_spatial_box"):
        assert f"examples/{package}" in text
        assert (README.parent / "examples" / package / "pyproject.toml").is_file()
