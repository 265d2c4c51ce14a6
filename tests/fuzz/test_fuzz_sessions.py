"""Fuzzing the session files `nlmanip sessions list|show` read back: an edited or truncated
`session.json` or `NNNN.json` is a typed error naming the file, never a traceback."""

from __future__ import annotations

import contextlib
import io
import json
import tempfile
from pathlib import Path

import pytest
from budget import budget
from hypothesis import given
from hypothesis import strategies as st

from nlmanip.cli import main

_ROOT = Path(tempfile.mkdtemp(prefix="nlmanip-fuzz-sessions-"))
SESSION_ID = "20260101-120000"
ENTRY = {
    "index": 1, "text": "take the mug", "seed": 0, "at": "2026-01-01T12:00:00+00:00",
    "result": {"error": None, "simulation": {"success": True, "failure": None}},
}  # fmt: skip
json_values = st.recursive(
    st.one_of(st.none(), st.booleans(), st.integers(), st.floats(), st.text(max_size=10)),
    lambda inner: st.one_of(
        st.lists(inner, max_size=4), st.dictionaries(st.text(max_size=8), inner, max_size=4)
    ),
    max_leaves=10,
)
entries = st.one_of(
    st.builds(
        lambda key, value: json.dumps({**ENTRY, "result": {**ENTRY["result"], key: value}}),
        st.sampled_from(["error", "simulation"]),
        json_values,
    ),
    st.builds(lambda value: json.dumps({**ENTRY, "result": value}), json_values),
    json_values.map(json.dumps),
    st.text(max_size=60),
)
metas = st.one_of(
    st.just('{"scene": "tabletop", "created_at": "2026-01-01T12:00:00+00:00"}'),
    json_values.map(json.dumps),
    st.text(max_size=40),
)


@budget(150)
@given(metas, entries)
def test_session_files_are_read_or_refused_with_a_typed_error(meta: str, entry: str) -> None:
    folder = _ROOT / SESSION_ID
    folder.mkdir(exist_ok=True)
    (folder / "session.json").write_text(meta, encoding="utf-8")
    (folder / "0001.json").write_text(entry, encoding="utf-8")
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("NLMANIP_SESSIONS", str(_ROOT))
        for argv in (
            ["sessions", "list", "--json"],
            ["sessions", "show", SESSION_ID, "--json"],
            ["sessions", "show", SESSION_ID],
        ):
            err = io.StringIO()
            with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(err):
                status = main(argv)
            assert status in (0, 2), f"{argv} exited {status}:\n{err.getvalue()}"
            if status == 2:
                assert str(folder) in err.getvalue(), err.getvalue()
