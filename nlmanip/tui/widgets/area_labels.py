"""A/E/F labels drawn in the paper's Fig. 7 colours: action area blue, environment area purple,
free area grey — so the review table reads like the figure the labels come from."""

from __future__ import annotations

from rich.text import Text

AREA_STYLES = {
    "A": "bold white on blue",
    "E": "bold white on purple",
    "F": "black on grey62",
}
AREA_NAMES = {"A": "action", "E": "environment", "F": "free"}


def area_label(label: str) -> Text:
    """One label as a coloured cell; an unknown label stays plain rather than failing a draw."""
    return Text(f" {label} ", style=AREA_STYLES.get(label, ""))


def legend() -> Text:
    text = Text()
    for label in ("A", "E", "F"):
        text.append_text(area_label(label))
        text.append(f" {AREA_NAMES[label]}   ")
    return text
