"""Grasps as plain JSON data and back, to the last bit, for the grasp store's files.

Files nlmanip reads are data, never pickles (tests/security/test_files_are_data.py), yet a
grasp read back must be the grasp that was planned: a plan's digest hashes the `repr` of its
numbers, so a numpy float must come back a numpy float of the same value. Each value is written
with its type: floats as `float.hex`, numpy scalars and arrays as their dtype and bytes, tuples
apart from lists, and only the dataclasses named in `TYPES` — decoding builds nothing else.
"""

from __future__ import annotations

import base64
from collections.abc import Mapping
from dataclasses import fields, is_dataclass
from typing import Any

import numpy as np

from nlmanip.geometry import Pose
from nlmanip.stages.grasp import Contact, Grasp, GraspRegions

#: The dataclasses a stored value may hold.
TYPES: dict[str, type] = {cls.__name__: cls for cls in (Grasp, Contact, GraspRegions, Pose)}


class CodecError(ValueError):
    """A stored value holds something the codec does not write or read."""


def encode(value: Any) -> Any:
    """`value` as JSON-ready data that `decode` turns back into an equal, same-typed value."""
    if value is None or isinstance(value, (bool, str)):
        return value
    if isinstance(value, np.ndarray):
        data = np.ascontiguousarray(value).tobytes()
        return {"ndarray": [value.dtype.str, list(value.shape), _b64(data)]}
    if isinstance(value, np.generic):
        return {"scalar": [value.dtype.str, _b64(value.tobytes())]}
    if isinstance(value, float):
        return {"float": value.hex()}
    if isinstance(value, int):
        return value
    if isinstance(value, tuple):
        return {"tuple": [encode(v) for v in value]}
    if isinstance(value, list):
        return [encode(v) for v in value]
    if isinstance(value, Mapping):
        return {"map": [[encode(k), encode(v)] for k, v in value.items()]}
    name = type(value).__name__
    if is_dataclass(value) and TYPES.get(name) is type(value):
        return {
            "dataclass": name,
            "fields": {f.name: encode(getattr(value, f.name)) for f in fields(value)},
        }
    raise CodecError(f"cannot store a {name}")


def decode(data: Any) -> Any:
    if data is None or isinstance(data, (bool, str, int)):
        return data
    if isinstance(data, list):
        return [decode(v) for v in data]
    if not isinstance(data, dict) or len(data) not in (1, 2):
        raise CodecError(f"not a stored value: {str(data)[:60]}")
    if "float" in data:
        return float.fromhex(data["float"])
    if "tuple" in data:
        return tuple(decode(v) for v in data["tuple"])
    if "map" in data:
        return {decode(k): decode(v) for k, v in data["map"]}
    if "scalar" in data:
        dtype, raw = data["scalar"]
        return np.frombuffer(base64.b64decode(raw), dtype=_dtype(dtype))[0]
    if "ndarray" in data:
        dtype, shape, raw = data["ndarray"]
        array = np.frombuffer(base64.b64decode(raw), dtype=_dtype(dtype)).reshape(shape)
        return array.copy()  # writable, as the planned array was
    if "dataclass" in data and data["dataclass"] in TYPES:
        values = {k: decode(v) for k, v in data["fields"].items()}
        return TYPES[data["dataclass"]](**values)
    raise CodecError(f"not a stored value: {str(data)[:60]}")


def _dtype(text: str) -> np.dtype[Any]:
    dtype = np.dtype(text)
    if dtype.hasobject:  # numbers only: an object array would be a pickle in disguise
        raise CodecError(f"not a numeric dtype: {text}")
    return dtype


def _b64(data: bytes) -> str:
    return base64.b64encode(data).decode("ascii")
