"""`nlmanip setup`: provision every plugin's offline data (`make setup` runs it)."""

from __future__ import annotations

import argparse
from typing import Any


def register(sub: Any) -> None:
    p = sub.add_parser("setup", help="provision offline data (WordNet, caches); idempotent")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from nlmanip.config import Settings
    from nlmanip.plugins import make_plugin_manager

    settings = Settings.load()
    reports = make_plugin_manager().hook.nlmanip_provision(settings=settings)
    for report in reports:
        if report:
            print(f"setup: {report}")
    return 0
