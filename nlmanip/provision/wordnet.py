"""WordNet 3.0 for NLTK, offline: found on the machine, copied into the project's cache.

NLTK normally fetches WordNet with `nltk.download`, which this project never calls. Instead set-up
copies the dictionary files of Debian's `wordnet-base` and `wordnet-sense-index` (or of `WNHOME`)
into `<cache>/nltk_data/corpora/wordnet/` — copies, because NLTK 3.10's path check refuses
symlinks — and writes the `lexnames` file those packages lack. An nltk_data folder that already
has WordNet is accepted as it is. This module only moves files; it does not import NLTK.
"""

from __future__ import annotations

import os
import shutil
import sys
from collections.abc import Mapping
from pathlib import Path

from nlmanip.errors import ResourceMissing

#: Files NLTK's WordNet reader opens; `lexnames` is generated when the source lacks it.
REQUIRED_FILES = tuple(
    f"{kind}.{pos}" for kind in ("data", "index") for pos in ("noun", "verb", "adj", "adv")
) + tuple(f"{pos}.exc" for pos in ("noun", "verb", "adj", "adv"))
OPTIONAL_FILES = ("index.sense", "cntlist.rev", "cntlist", "frames.vrb", "sents.vrb", "sentidx.vrb")

#: WordNet 3.0's 45 lexicographer files, in file-number order (wninput(5WN)).
LEXNAMES = [
    "adj.all",
    "adj.pert",
    "adv.all",
    "noun.Tops",
    "noun.act",
    "noun.animal",
    "noun.artifact",
    "noun.attribute",
    "noun.body",
    "noun.cognition",
    "noun.communication",
    "noun.event",
    "noun.feeling",
    "noun.food",
    "noun.group",
    "noun.location",
    "noun.motive",
    "noun.object",
    "noun.person",
    "noun.phenomenon",
    "noun.plant",
    "noun.possession",
    "noun.process",
    "noun.quantity",
    "noun.relation",
    "noun.shape",
    "noun.state",
    "noun.substance",
    "noun.time",
    "verb.body",
    "verb.change",
    "verb.cognition",
    "verb.communication",
    "verb.competition",
    "verb.consumption",
    "verb.contact",
    "verb.creation",
    "verb.emotion",
    "verb.motion",
    "verb.perception",
    "verb.possession",
    "verb.social",
    "verb.stative",
    "verb.weather",
    "adj.ppl",
]
_SYNTACTIC_CATEGORY = {"noun": 1, "verb": 2, "adj": 3, "adv": 4}

DEBIAN_WORDNET = Path("/usr/share/wordnet")
HOW_TO_GET = (
    "install Debian's WordNet with `sudo apt-get install wordnet-base wordnet-sense-index` and "
    "run `make setup`, or set WNHOME to a WordNet 3.0 folder holding data.noun, index.noun, ... "
    "(its dict/ subfolder is found too), or put WordNet in an nltk_data folder "
    "(NLTK_DATA=<folder> with corpora/wordnet inside)"
)


def lexnames_text() -> str:
    lines = []
    for number, name in enumerate(LEXNAMES):
        lines.append(f"{number:02d}\t{name}\t{_SYNTACTIC_CATEGORY[name.split('.')[0]]}\n")
    return "".join(lines)


def project_nltk_data(cache_dir: Path) -> Path:
    return cache_dir / "nltk_data"


def _is_wordnet_dir(folder: Path) -> bool:
    return all((folder / name).is_file() for name in REQUIRED_FILES)


def find_source(environ: Mapping[str, str] | None = None) -> Path | None:
    """A folder holding WordNet 3.0's dictionary files: `WNHOME` first, then Debian's."""
    env = os.environ if environ is None else environ
    candidates = []
    if env.get("WNHOME"):
        home = Path(env["WNHOME"]).expanduser()
        candidates += [home, home / "dict"]
    candidates.append(DEBIAN_WORDNET)
    return next((c for c in candidates if _is_wordnet_dir(c)), None)


def existing_nltk_data(environ: Mapping[str, str] | None = None) -> Path | None:
    """An nltk_data root that already has WordNet (folder or NLTK's zip), as NLTK searches."""
    env = os.environ if environ is None else environ
    roots = [Path(p) for p in env.get("NLTK_DATA", "").split(os.pathsep) if p]
    roots += [Path.home() / "nltk_data", Path(sys.prefix) / "nltk_data"]
    roots += [Path(p) for p in ("/usr/share/nltk_data", "/usr/local/share/nltk_data")]
    roots += [Path(p) for p in ("/usr/lib/nltk_data", "/usr/local/lib/nltk_data")]
    for root in roots:
        corpus = root / "corpora" / "wordnet"
        has_lexnames = (corpus / "lexnames").is_file()
        if (_is_wordnet_dir(corpus) and has_lexnames) or corpus.with_suffix(".zip").is_file():
            return root
    return None


def provision(cache_dir: Path, environ: Mapping[str, str] | None = None) -> Path:
    """Make `<cache>/nltk_data` hold WordNet; return the nltk_data root to put on NLTK's path.

    Idempotent: a complete copy is left alone. The copy is assembled in a temporary folder and
    renamed into place, so an interrupted set-up never leaves half a WordNet behind.
    """
    root = project_nltk_data(cache_dir)
    target = root / "corpora" / "wordnet"
    if _is_wordnet_dir(target) and (target / "lexnames").is_file():
        return root
    source = find_source(environ)
    if source is None:
        existing = existing_nltk_data(environ)
        if existing is not None:
            return existing
        raise ResourceMissing(f"WordNet 3.0 was not found; {HOW_TO_GET}")
    staging = target.with_name("wordnet.partial")
    shutil.rmtree(staging, ignore_errors=True)
    staging.mkdir(parents=True)
    for name in REQUIRED_FILES + OPTIONAL_FILES:
        if (source / name).is_file():
            shutil.copyfile(source / name, staging / name)
    if (source / "lexnames").is_file():
        shutil.copyfile(source / "lexnames", staging / "lexnames")
    else:
        (staging / "lexnames").write_text(lexnames_text(), encoding="ascii")
    shutil.rmtree(target, ignore_errors=True)
    staging.rename(target)
    return root


def locate(cache_dir: Path, environ: Mapping[str, str] | None = None) -> Path:
    """The nltk_data root to use at run time, without copying anything."""
    root = project_nltk_data(cache_dir)
    target = root / "corpora" / "wordnet"
    if _is_wordnet_dir(target) and (target / "lexnames").is_file():
        return root
    existing = existing_nltk_data(environ)
    if existing is not None:
        return existing
    if find_source(environ) is not None:
        return provision(cache_dir, environ)
    raise ResourceMissing(f"WordNet 3.0 was not found; {HOW_TO_GET}")
