"""One module per pipeline stage: its frozen output dataclasses and its component's ABC."""
