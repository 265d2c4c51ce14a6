"""Where the gold corpora live (shipped with the project so a clean clone can test them)."""

from pathlib import Path

EVAL = Path(__file__).resolve().parent / "data" / "eval"
