"""A/E/F labels drawn in the paper's Fig. 7 colours: action area blue, environment area purple,
free area grey — so the review table reads like the figure the labels come from."""

from __future__ import annotations

from rich.text import Text

from nlmanip.stages.view import LABEL_RGB


def _hex(rgb: tuple[float, float, float]) -> str:
    return "#" + "".join(f"{round(255 * v):02x}" for v in rgb)


#: The very colours the 3-D views draw: the terminal's named "blue" and "purple" render as
#: two violets in truecolor, so A and E could not be told apart.
AREA_STYLES = {
    "A": f"bold white on {_hex(LABEL_RGB[1])}",
    "E": f"bold white on {_hex(LABEL_RGB[2])}",
    "F": f"black on {_hex(LABEL_RGB[0])}",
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
