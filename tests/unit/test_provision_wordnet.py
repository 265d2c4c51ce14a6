from __future__ import annotations

from pathlib import Path

import pytest

from nlmanip.errors import ResourceMissing
from nlmanip.provision import wordnet

DEBIAN = Path("/usr/share/wordnet")


def _fake_wordnet(folder: Path) -> Path:
    folder.mkdir(parents=True)
    for name in wordnet.REQUIRED_FILES:
        (folder / name).write_text("x\n")
    return folder


def test_lexnames_lists_the_45_lexicographer_files() -> None:
    lines = wordnet.lexnames_text().splitlines()
    assert len(lines) == 45
    assert lines[6] == "06\tnoun.artifact\t1"
    assert lines[29].split("\t")[1:] == ["verb.body", "2"]


def test_provision_copies_files_not_links_and_writes_lexnames(tmp_path: Path) -> None:
    source = _fake_wordnet(tmp_path / "wn" / "dict")
    root = wordnet.provision(tmp_path / "cache", environ={"WNHOME": str(tmp_path / "wn")})
    corpus = root / "corpora" / "wordnet"
    assert root == tmp_path / "cache" / "nltk_data"
    assert (corpus / "lexnames").read_text() == wordnet.lexnames_text()
    for name in wordnet.REQUIRED_FILES:
        assert (corpus / name).is_file() and not (corpus / name).is_symlink()
    # idempotent: a second call leaves the copy alone
    (source / "data.noun").write_text("changed\n")
    wordnet.provision(tmp_path / "cache", environ={"WNHOME": str(tmp_path / "wn")})
    assert (corpus / "data.noun").read_text() == "x\n"


def test_missing_wordnet_says_how_to_get_it(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(wordnet, "DEBIAN_WORDNET", tmp_path / "nowhere")
    monkeypatch.setattr(wordnet, "existing_nltk_data", lambda environ=None: None)
    with pytest.raises(ResourceMissing) as info:
        wordnet.provision(tmp_path / "cache", environ={})
    assert "apt-get install wordnet-base wordnet-sense-index" in info.value.message
    assert "WNHOME" in info.value.message


def test_an_existing_nltk_data_wordnet_is_accepted(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(wordnet, "DEBIAN_WORDNET", tmp_path / "nowhere")
    data = tmp_path / "nltk_data"
    corpus = _fake_wordnet(data / "corpora" / "wordnet")
    (corpus / "lexnames").write_text(wordnet.lexnames_text())
    assert wordnet.locate(tmp_path / "cache", environ={"NLTK_DATA": str(data)}) == data


def test_debian_wordnet_installed_by_setup_is_complete() -> None:
    assert wordnet.find_source(environ={}) == DEBIAN
