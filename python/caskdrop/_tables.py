"""Tables from the native module's columns: a pandas DataFrame when pandas is installed, else a
:class:`Columns` (a dict of numpy arrays). Numbers arrive as native-endian buffers and are
wrapped without conversion, so every float has the library's own bits."""

from __future__ import annotations

import os
from typing import Any, Dict, Mapping, Optional

import numpy as np

__all__ = ["Columns", "set_table_type", "table_type", "table", "arrays", "to_native"]

_KINDS = ("auto", "pandas", "dict")
_table_type = os.environ.get("CASKDROP_TABLES", "auto")


class Columns(dict):
    """A table as a dict of equal-length numpy arrays (column name, with its unit, to array),
    with ``attrs`` like a DataFrame's: what the table is about (angle, limiter, available
    crush). Returned instead of a DataFrame when pandas is not installed or
    ``caskdrop.set_table_type("dict")`` was called."""

    def __init__(self, *args: Any, attrs: Optional[Mapping[str, Any]] = None, **kw: Any):
        super().__init__(*args, **kw)
        self.attrs: Dict[str, Any] = dict(attrs or {})

    def __len__(self) -> int:  # rows, as a DataFrame's len
        for v in self.values():
            return len(v)
        return 0

    @property
    def columns(self):
        """The column names, in order."""
        return list(self.keys())

    def __repr__(self) -> str:
        return f"Columns({len(self)} rows: {', '.join(self.keys())})"


def set_table_type(kind: str) -> None:
    """How tables are returned: ``"pandas"`` (DataFrames; pandas must be installed), ``"dict"``
    (:class:`Columns`, dicts of numpy arrays) or ``"auto"`` (DataFrames when pandas can be
    imported; the default, also set by the environment variable ``CASKDROP_TABLES``)."""
    global _table_type
    if kind not in _KINDS:
        raise ValueError(f"table type {kind!r}: expected one of {', '.join(_KINDS)}")
    if kind == "pandas":
        import pandas  # noqa: F401  (fail now, not at the first table)
    _table_type = kind


def table_type() -> str:
    """The table type in force: ``"pandas"`` or ``"dict"``."""
    if _table_type == "dict":
        return "dict"
    if _table_type == "pandas":
        return "pandas"
    try:
        import pandas  # noqa: F401
    except ImportError:
        return "dict"
    return "pandas"


def arrays(cols: Mapping[str, Any]) -> Dict[str, np.ndarray]:
    """The native form ``{name: (dtype, buffer | list)}`` as numpy arrays (no copy of the
    buffers; text as object arrays, None where missing)."""
    out: Dict[str, np.ndarray] = {}
    for name, (dtype, data) in cols.items():
        if dtype == "O":
            a = np.empty(len(data), dtype=object)
            a[:] = data
        else:
            a = np.frombuffer(data, dtype=np.dtype(dtype).newbyteorder("="))
        out[name] = a
    return out


def table(cols: Mapping[str, Any], attrs: Optional[Mapping[str, Any]] = None):
    """A DataFrame or a :class:`Columns` of the native columns."""
    a = arrays(cols)
    if table_type() == "pandas":
        import pandas as pd

        df = pd.DataFrame(a)
        df.attrs.update(attrs or {})
        return df
    return Columns(a, attrs=attrs)


def to_native(t: Any) -> Dict[str, Any]:
    """A table (DataFrame, :class:`Columns` or dict of arrays) in the native form, for the native
    module to read back exactly (floats as their bytes)."""
    out: Dict[str, Any] = {}
    for name in list(t.keys()):
        col = t[name]
        a = col.to_numpy() if hasattr(col, "to_numpy") else np.asarray(col)
        if a.dtype == object or a.dtype.kind in "US" or str(a.dtype) in ("str", "string"):
            out[name] = ("O", [None if _missing(v) else str(v) for v in a.tolist()])
        elif a.dtype == np.bool_:
            out[name] = ("?", np.ascontiguousarray(a, dtype=np.bool_).tobytes())
        elif a.dtype.kind in "iu":
            out[name] = ("i8", np.ascontiguousarray(a, dtype="=i8").tobytes())
        else:
            out[name] = ("f8", np.ascontiguousarray(a, dtype="=f8").tobytes())
    return out


def _missing(v: Any) -> bool:
    return v is None or (isinstance(v, float) and v != v)
