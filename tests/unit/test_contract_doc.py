"""docs/CONTRACT.md is the outside contract users and plugin authors read: every command it
fixes, and every option it names, exists in the command line — and the docs point to it."""

from __future__ import annotations

import argparse
import re
from pathlib import Path

from nlmanip.cli import build_parser

ROOT = Path(__file__).resolve().parents[2]
CONTRACT = ROOT / "docs" / "CONTRACT.md"


def _subparser(parser: argparse.ArgumentParser, words: list[str]) -> argparse.ArgumentParser:
    for word in words:
        actions = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
        if not actions or word not in actions[0].choices:
            break
        parser = actions[0].choices[word]
    return parser


def test_every_command_and_option_of_the_contract_exists() -> None:
    headings = re.findall(r"^## `nlmanip ([^`]*)`", CONTRACT.read_text(), re.MULTILINE)
    assert len(headings) >= 7
    for heading in headings:
        words = [w for w in heading.split() if re.fullmatch(r"[a-z]+", w)]
        parser = _subparser(build_parser(), words[:2])
        known = {s for a in parser._actions for s in a.option_strings}
        for option in re.findall(r"--[a-z][a-z-]*", heading):
            assert option in known, f"`nlmanip {heading}`: {option} is not an option"
    synonyms = _subparser(build_parser(), ["objects", "synonyms"])
    assert {a.dest for a in synonyms._actions} >= {"name", "verb", "word"}


def test_the_docs_cite_the_contract_where_it_is() -> None:
    for doc in ("README.md", "plugins/README.md", "objectdb/scenes/README.md"):
        text = (ROOT / doc).read_text()
        for cited in re.findall(r"`([^`]*CONTRACT\.md)`", text):
            assert cited == "docs/CONTRACT.md" and CONTRACT.is_file(), (doc, cited)
