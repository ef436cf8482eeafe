"""Helpers to compare the Python results with the CLI's CSV and JSON files."""

from __future__ import annotations

import csv
import io
import json
import math
from pathlib import Path
from typing import Any, Dict, List, Sequence

import numpy as np


def read_csv(path: Path) -> Dict[str, List[str]]:
    """A CLI CSV (``#`` comment lines, then a header row) as columns of strings."""
    lines = [l for l in Path(path).read_text().splitlines() if not l.startswith("#")]
    rows = list(csv.reader(io.StringIO("\n".join(lines))))
    head, body = rows[0], rows[1:]
    return {h: [r[i] for r in body] for i, h in enumerate(head)}


def json_form(x: Any) -> Any:
    """A Python result as the CLI's JSON holds it: non-finite floats are null there."""
    if isinstance(x, float):
        return x if math.isfinite(x) else None
    if isinstance(x, dict):
        return {k: json_form(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [json_form(v) for v in x]
    return x


def load_json(path: Path) -> Any:
    return json.loads(Path(path).read_text())


def assert_printed(values, printed: Sequence[str], decimals: int, what: str) -> None:
    """Each value, printed as the CLI prints it (``{:.N}``, ``-`` when not finite), equals the
    CLI's cell; a value on a rounding tie may print either way, so a mismatch is accepted when
    the value is within 1e-9 (relative) of the tie."""
    values = np.asarray(values, dtype=float)
    assert len(values) == len(printed), f"{what}: {len(values)} values, {len(printed)} cells"
    for i, (v, cell) in enumerate(zip(values, printed)):
        if not math.isfinite(v):
            assert cell in ("-", ""), f"{what}[{i}]: {v} against '{cell}'"
            continue
        # the CLI prints each quantity at its own precision (report/table.rs): read the
        # number of decimals off the cell
        if "." in cell and "e" not in cell.lower():
            decimals = len(cell.split(".")[1])
        elif cell.lstrip("-").isdigit():
            decimals = 0
        mine = f"{v:.{decimals}f}"
        if mine == "-0" + mine[2:] and cell == mine[1:]:
            continue
        if mine != cell:
            c = float(cell)
            half = 0.5 * 10.0 ** (-decimals)
            assert abs(abs(v - c) - half) <= 1e-9 * max(1.0, abs(v)), (
                f"{what}[{i}]: {v!r} prints {mine}, the CLI printed {cell}"
            )


def bits_equal(a, b) -> bool:
    """Equal arrays, floats compared by their bits (NaN equal to NaN of the same bits)."""
    a, b = np.asarray(a), np.asarray(b)
    if a.shape != b.shape:
        return False
    if a.dtype.kind == "f" and b.dtype.kind == "f":
        return np.array_equal(
            np.ascontiguousarray(a, dtype="=f8").view(np.uint64),
            np.ascontiguousarray(b, dtype="=f8").view(np.uint64),
        )
    return all(
        (x is None and y is None) or (x != x and y != y) or x == y
        for x, y in zip(a.tolist(), b.tolist())
    )


def assert_tables_bit_equal(t1, t2) -> None:
    """Two tables with the same columns, every value equal (floats by their bits)."""
    assert list(t1.keys()) == list(t2.keys())
    for k in t1.keys():
        a = t1[k].to_numpy() if hasattr(t1[k], "to_numpy") else t1[k]
        b = t2[k].to_numpy() if hasattr(t2[k], "to_numpy") else t2[k]
        assert bits_equal(a, b), f"column {k} differs"
