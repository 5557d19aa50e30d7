"""The Result object: a solve's JSON with attribute access and NumPy arrays."""

from __future__ import annotations

import copy
import json
from collections.abc import Mapping
from typing import Any, Iterator

import numpy as np

# Lists that hold point indices: int arrays even when empty.
_INDEX_KEYS = frozenset({"inliers", "planted_inliers", "true_fixes", "wrong_fixes"})


def _is_number(v: Any) -> bool:
    return v is None or (isinstance(v, (int, float)) and not isinstance(v, bool))


def _convert(key: str, value: Any) -> Any:
    """JSON value -> Python value: objects become Fields, numeric lists NumPy arrays."""
    if isinstance(value, dict):
        return Fields(value)
    if not isinstance(value, list):
        return value
    if key in _INDEX_KEYS and all(isinstance(v, int) and not isinstance(v, bool) for v in value):
        return np.asarray(value, dtype=np.int64).reshape(-1)
    if all(_is_number(v) for v in value):
        if not value:
            return np.empty(0)
        if all(isinstance(v, int) for v in value) and key.endswith("inliers"):
            return np.asarray(value, dtype=np.int64)
        # null is how the CLI writes a non-finite number.
        return np.asarray([np.nan if v is None else v for v in value], dtype=np.float64)
    # A matrix: a list of equally long numeric rows (R, K, eigenvalue blocks...).
    if all(isinstance(r, list) and r and all(_is_number(v) for v in r) for r in value):
        if len({len(r) for r in value}) == 1:
            return np.asarray([[np.nan if v is None else v for v in r] for r in value],
                              dtype=np.float64)
    return [_convert(key, v) for v in value]


class Fields(Mapping):
    """A JSON object whose fields read as attributes or items (``r.model.R``, ``r["model"]``).

    Numeric lists come out as NumPy arrays (float64, null as NaN; index lists such as
    ``inliers`` as int64), nested objects as Fields.  ``to_dict()`` gives the plain JSON data.
    """

    __slots__ = ("_data",)

    def __init__(self, data: dict):
        object.__setattr__(self, "_data", data)

    def __getitem__(self, key: str) -> Any:
        return _convert(key, self._data[key])

    def __iter__(self) -> Iterator[str]:
        return iter(self._data)

    def __len__(self) -> int:
        return len(self._data)

    def __getattr__(self, name: str) -> Any:
        if name.startswith("__"):
            raise AttributeError(name)
        try:
            return self[name]
        except KeyError:
            raise AttributeError(
                f"{type(self).__name__} has no field {name!r} (fields: {', '.join(self._data)})"
            ) from None

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError(f"{type(self).__name__} is read-only")

    def __dir__(self):
        return sorted(set(super().__dir__()) | set(self._data))

    def __reduce__(self):  # pickle / copy (e.g. a Result returned from a Ray task)
        return (type(self), (self._data,))

    def to_dict(self) -> dict:
        """A deep copy of the JSON data (lists, dicts, numbers; non-finite numbers as None)."""
        return copy.deepcopy(self._data)

    def __repr__(self) -> str:
        return f"{type(self).__name__}({json.dumps(self._data)[:200]})"


class Result(Fields):
    """The outcome of one solve, with every field of the CLI's JSON (``certigeo solve --json``).

    Besides the fields: ``outcome`` ("certified", "uncertified" or "bad_input"),
    ``certified`` (outcome == "certified"), ``exit_code`` (0/1/2, the CLI's), ``json`` (the
    result as the C++ side wrote it) and ``to_dict()``.
    """

    __slots__ = ("_outcome", "_json", "_extra")

    def __init__(self, outcome: str, result_json: str, extra: dict | None = None):
        data = json.loads(result_json) if result_json else {}
        super().__init__(data)
        object.__setattr__(self, "_outcome", outcome)
        object.__setattr__(self, "_json", result_json)
        object.__setattr__(self, "_extra", extra or {})

    def __reduce__(self):
        return (type(self), (self._outcome, self._json, self._extra))

    @property
    def outcome(self) -> str:
        return self._outcome

    @property
    def certified(self) -> bool:
        return self._outcome == "certified"

    @property
    def exit_code(self) -> int:
        return {"certified": 0, "uncertified": 1}.get(self._outcome, 2)

    @property
    def json(self) -> str:
        return self._json

    def __getattr__(self, name: str) -> Any:
        extra = object.__getattribute__(self, "_extra")
        if name in extra:
            return extra[name]
        return super().__getattr__(name)

    def __dir__(self):
        return sorted(set(super().__dir__()) | set(self._extra))

    def __repr__(self) -> str:
        keys = [k for k in ("kind", "status", "num_inliers", "upper_bound", "cost",
                            "lower_bound", "primal_objective") if k in self._data]
        body = ", ".join(f"{k}={self._data[k]!r}" for k in keys)
        return f"Result(outcome={self._outcome!r}{', ' if body else ''}{body})"
