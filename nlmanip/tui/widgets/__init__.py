"""Widgets, filed by the screen region they live in."""
