"""Load every CSV and JSON file of caskdrop output folders as a script would, and check that
they are tidy: one header line after the top comments, units in the headers, numbers where
numbers belong (a column with a unit holds numbers or nothing), no number written with its unit
or two numbers in one field, no NaN, JSON numbers as numbers with a metadata block.

    python3 tidy_check.py DIR [DIR ...]

Prints one line per file and "tidy: N files ok"; exits 1 on the first class of problem found
(all problems are listed). Uses pandas too when it is installed.
"""

import csv
import io
import json
import math
import os
import re
import sys

UNIT = re.compile(r"^(?P<name>.*) \[(?P<unit>[^\]]+)\]$")
# a number followed by a unit, or two numbers in one field: what a tidy file never has
NUMBER_WITH_UNIT = re.compile(r"^[-+]?\d+(\.\d+)?(e[-+]?\d+)? ?(g|in|mm|m|ms|s|kip|kN|psi|MPa|%|deg|C|lb|kg)$")
TWO_NUMBERS = re.compile(r"^[-+]?\d+(\.\d+)? ?/ ?[-+]?\d+(\.\d+)?$")
HEX64 = re.compile(r"^[0-9a-f]{64}$")

problems = []


def bad(path, msg):
    problems.append(f"{path}: {msg}")


def check_csv(path):
    with open(path, newline="", encoding="utf-8") as f:
        text = f.read()
    lines = text.splitlines()
    n_comments = 0
    for line in lines:
        if line.startswith("#"):
            n_comments += 1
        else:
            break
    if n_comments > 12:
        bad(path, f"{n_comments} comment lines at the top (at most 12)")
    if any(line.startswith("#") for line in lines[n_comments:]):
        bad(path, "a comment line below the header")
    rows = list(csv.reader(io.StringIO("\n".join(lines[n_comments:]))))
    if not rows:
        bad(path, "no header")
        return 0
    header, data = rows[0], rows[1:]
    if len(set(header)) != len(header):
        dup = sorted({h for h in header if header.count(h) > 1})
        bad(path, f"repeated column headers {dup}")
    for i, r in enumerate(data):
        if len(r) != len(header):
            bad(path, f"row {i + 1} has {len(r)} fields, the header {len(header)}")
    numeric_cols = 0
    for k, h in enumerate(header):
        m = UNIT.match(h)
        values = [r[k] for r in data if k < len(r)]
        for v in values:
            if v.strip().lower() in ("nan", "inf", "-inf", "+inf"):
                bad(path, f"column '{h}': {v}")
                break
        if m:
            numeric_cols += 1
            for v in values:
                if v == "":
                    continue
                try:
                    float(v)
                except ValueError:
                    bad(path, f"column '{h}' (unit {m.group('unit')}) holds the text '{v}'")
                    break
        else:
            for v in values:
                if NUMBER_WITH_UNIT.match(v.strip()) or TWO_NUMBERS.match(v.strip()):
                    bad(path, f"column '{h}' holds '{v}': a number with its unit, or two numbers")
                    break
    try:
        import pandas  # noqa: F401

        df = pandas.read_csv(path, comment=None, skiprows=n_comments)
        for k, h in enumerate(header):
            if UNIT.match(h) and len(df) and df[h].notna().any():
                if not pandas.api.types.is_numeric_dtype(df[h]):
                    bad(path, f"pandas reads column '{h}' as {df[h].dtype}")
    except ImportError:
        pass
    return numeric_cols


def is_number(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def walk_numbers(path, v, where="$"):
    """No string that is a number with a unit anywhere; no NaN (json would fail to load it)."""
    if isinstance(v, dict):
        for k, x in v.items():
            walk_numbers(path, x, f"{where}.{k}")
    elif isinstance(v, list):
        for i, x in enumerate(v[:2000]):
            walk_numbers(path, x, f"{where}[{i}]")
    elif isinstance(v, str):
        if NUMBER_WITH_UNIT.match(v.strip()) or TWO_NUMBERS.match(v.strip()):
            bad(path, f"{where} = '{v}': a number with its unit, or two numbers, as text")


def check_metadata(path, meta):
    if not isinstance(meta, dict):
        bad(path, "no metadata block")
        return
    # a run on a deck names the deck and its model; an analysis of a record names the record
    what = ("deck", "deck_sha256", "model") if "deck" in meta else ("record", "record_sha256")
    for key in ("caskdrop_version", "command", "units") + what:
        if not meta.get(key):
            bad(path, f"metadata has no {key}")
    if not HEX64.match(str(meta.get(what[1], ""))):
        bad(path, f"metadata {what[1]} is not 64 hex digits")


def check_json(path):
    with open(path, encoding="utf-8") as f:
        text = f.read()
    for word in ("NaN", "Infinity"):
        if re.search(r"[:\[,]\s*-?" + word, text):
            bad(path, f"{word} in the JSON")
    j = json.loads(text)
    walk_numbers(path, j)
    if isinstance(j, dict) and "columns" in j and "rows" in j:
        check_metadata(path, j.get("metadata"))
        cols = j["columns"]
        for i, r in enumerate(j["rows"]):
            if len(r) != len(cols):
                bad(path, f"row {i} has {len(r)} values for {len(cols)} columns")
                break
        for k, c in enumerate(cols):
            if c.get("unit") is None:
                continue
            for r in j["rows"]:
                v = r[k]
                if v is not None and not is_number(v):
                    bad(path, f"column '{c['header']}' (unit {c['unit']}) holds {v!r}")
                    break
        headers = [c["header"] for c in cols]
        if "case" in headers and any(
            isinstance(r[headers.index("case")], int) for r in j["rows"]
        ):
            cases = j.get("cases")
            k = headers.index("case")
            if not isinstance(cases, list) or not cases:
                bad(path, "a 'case' column without the case list it refers to")
            elif any(r[k] is not None and not (0 <= r[k] < len(cases)) for r in j["rows"]):
                bad(path, "a case index outside the case list")
        try:
            import pandas

            pandas.DataFrame(j["rows"], columns=headers)
        except ImportError:
            pass
    elif isinstance(j, dict) and "metadata" in j:
        check_metadata(path, j["metadata"])
        if "units" not in j:
            bad(path, "no units")
        env = j.get("envelope")
        if env is not None:
            cases = j.get("cases")
            if not isinstance(cases, list) or not cases:
                bad(path, "envelope.json: no case list")
            else:
                for p in env["points"]:
                    if not (0 <= p["case"] < len(cases)):
                        bad(path, f"point refers to case {p['case']}, the list has {len(cases)}")
                        break
                for c in cases:
                    if not is_number(c.get("weight_factor")) or not is_number(c.get("temperature")):
                        bad(path, f"case {c} without numeric weight factor and temperature")
                        break
    else:
        bad(path, "neither a table (columns, rows) nor a document with a metadata block")


def main(dirs):
    n = 0
    for d in dirs:
        for name in sorted(os.listdir(d)):
            path = os.path.join(d, name)
            if name.endswith(".csv"):
                cols = check_csv(path)
                print(f"{path}: csv, {cols} columns with units")
                n += 1
            elif name.endswith(".json"):
                check_json(path)
                print(f"{path}: json")
                n += 1
    if problems:
        print("NOT TIDY:")
        for p in problems:
            print("  " + p)
        sys.exit(1)
    print(f"tidy: {n} files ok")


if __name__ == "__main__":
    main(sys.argv[1:])
