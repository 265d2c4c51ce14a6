"""Built-in parser plugin: NLTK PCFG + WordNet (paper §3). Registered like any third party's."""

from __future__ import annotations

from typing import TYPE_CHECKING

from nlmanip.config import Settings
from nlmanip.hookspecs import hookimpl

if TYPE_CHECKING:
    from nlmanip.registry import ComponentRegistry


@hookimpl
def nlmanip_register_components(registry: ComponentRegistry) -> None:
    # Imported on registration, not on plugin load: every CLI command loads the plugins, and
    # only those that build a pipeline should pay for importing NLTK.
    from nlmanip_parser_nltk.nltk_import import import_nltk

    import_nltk()
    from nlmanip_parser_nltk.parser import NltkParser

    registry.add_parser("nltk", NltkParser)


@hookimpl
def nlmanip_provision(settings: Settings) -> str:
    from nlmanip.provision import wordnet
    from nlmanip_parser_nltk.lexicon import cache_path, load_lexicon
    from nlmanip_parser_nltk.taxonomy import load_taxonomy

    root = wordnet.provision(settings.paths.cache)
    lexicon = load_lexicon(settings.paths.cache)
    load_taxonomy(settings.paths.cache)
    return (
        f"WordNet {lexicon.wordnet_version} for NLTK in {root}; "
        f"parser lexicon cached in {cache_path(settings.paths.cache)}"
    )
