"""Reads the study results table of interfaces.md ("Study results").

`DIR/results.csv` is preferred; `DIR/results.json` (a list of row objects, or an
object holding such a list under "rows" or "results") is read when no CSV exists.
Every row is checked: the columns exist, numbers are numbers, levels are unique
within a series. Errors may be NaN (a formula undefined for a kernel, e.g. the
basic Laplacian with spiky's singular lapW(0)); such rows are kept and reported,
but never fitted.
"""
import csv
import json
import math
import os
from dataclasses import dataclass, field

from .errors import InputError

COLUMNS = ("study", "case", "operator", "formula", "kernel", "field", "layout", "jitter", "path",
           "level", "n_particles", "dx", "h", "h_over_dx", "region", "norm", "error",
           "observed_order")
TEXT_COLUMNS = ("study", "case", "operator", "formula", "kernel", "field", "layout", "path",
                "region", "norm")
FLOAT_COLUMNS = ("jitter", "dx", "h", "h_over_dx", "error")
INT_COLUMNS = ("level", "n_particles")
# observed_order is empty on a series' first level (interfaces.md).
OPTIONAL_FLOAT_COLUMNS = ("observed_order",)

# Columns sphv verify adds after the 18 of interfaces.md (results.hpp); read
# when present, "" otherwise: the dimension and whether a boundary band was used.
EXTRA_TEXT_COLUMNS = ("dim", "band")
# What identifies one refinement series: everything but the level and its numbers.
SERIES_KEY = ("study", "case", "operator", "formula", "kernel", "field", "layout", "jitter", "path",
              "region", "norm", "dim", "band")


@dataclass
class Series:
    """One case's errors over its refinement levels, for one region and norm."""
    key: dict
    levels: list = field(default_factory=list)      # rows sorted by level

    def __getattr__(self, name):
        key = self.__dict__.get("key", {})
        if name in key:
            return key[name]
        raise AttributeError(name)

    def column(self, name):
        return [r[name] for r in self.levels]

    @property
    def ratio(self):
        """h/dx when it is the same on every level (fixed-ratio paths), else None."""
        ratios = self.column("h_over_dx")
        if ratios and max(ratios) - min(ratios) <= 1e-9 * max(abs(max(ratios)), 1.0):
            return ratios[0]
        return None


def _parse_float(value, path, line, column, allow_empty=False):
    if value is None:
        raise InputError(f"{path}: row {line}: column '{column}' is missing")
    text = str(value).strip()
    if text == "":
        if allow_empty:
            return None
        raise InputError(f"{path}: row {line}: column '{column}' is empty")
    try:
        return float(text)
    except ValueError:
        raise InputError(f"{path}: row {line}: column '{column}' is not a number: {text!r}") from None


def _parse_int(value, path, line, column):
    number = _parse_float(value, path, line, column)
    if not math.isfinite(number) or number != int(number):
        raise InputError(f"{path}: row {line}: column '{column}' is not an integer: {value!r}")
    return int(number)


def _typed_row(raw, path, line):
    row = {}
    for c in TEXT_COLUMNS:
        value = raw.get(c)
        if value is None:
            raise InputError(f"{path}: row {line}: column '{c}' is missing")
        row[c] = str(value).strip()
    for c in EXTRA_TEXT_COLUMNS:
        value = raw.get(c, "")
        row[c] = str(value).lower() if isinstance(value, bool) else str(value).strip()
    for c in FLOAT_COLUMNS:
        row[c] = _parse_float(raw.get(c), path, line, c)
    for c in INT_COLUMNS:
        row[c] = _parse_int(raw.get(c), path, line, c)
    for c in OPTIONAL_FLOAT_COLUMNS:
        row[c] = _parse_float(raw.get(c, ""), path, line, c, allow_empty=True)
    for c in ("dx", "h"):
        if not (math.isfinite(row[c]) and row[c] > 0):
            raise InputError(f"{path}: row {line}: '{c}' must be finite and positive, got {row[c]}")
    if not math.isnan(row["error"]) and not row["error"] >= 0:
        raise InputError(f"{path}: row {line}: 'error' must be non-negative (errors are absolute), "
                         f"got {row['error']}")
    return row


def _read_csv(path):
    with open(path, newline="", encoding="utf-8") as f:
        lines = [l for l in f if not l.lstrip().startswith("#")]
    reader = csv.DictReader(lines)
    if reader.fieldnames is None:
        raise InputError(f"{path}: empty file (no header row)")
    missing = [c for c in COLUMNS if c not in reader.fieldnames]
    if missing:
        raise InputError(f"{path}: missing column(s) {', '.join(missing)} "
                         f"(interfaces.md 'Study results' lists the columns)")
    rows = []
    for line, raw in enumerate(reader, start=2):
        if None in raw:
            raise InputError(f"{path}: row {line}: more fields than header columns")
        rows.append(_typed_row(raw, path, line))
    return rows


def _read_json(path):
    try:
        with open(path, encoding="utf-8") as f:
            doc = json.load(f)
    except json.JSONDecodeError as e:
        raise InputError(f"{path}: not valid JSON: {e}") from None
    if isinstance(doc, dict):
        doc = doc.get("rows", doc.get("results"))
    if not isinstance(doc, list):
        raise InputError(f"{path}: expected a list of rows (or an object with 'rows')")
    rows = []
    for i, raw in enumerate(doc, start=1):
        if not isinstance(raw, dict):
            raise InputError(f"{path}: row {i}: not an object")
        missing = [c for c in COLUMNS if c not in raw]
        if missing:
            raise InputError(f"{path}: row {i}: missing column(s) {', '.join(missing)}")
        raw = {k: ("" if v is None else v) for k, v in raw.items()}
        rows.append(_typed_row(raw, path, i))
    return rows


def find_table(directory):
    """The results file in a study output directory; InputError when there is none."""
    if not os.path.isdir(directory):
        raise InputError(f"results directory {directory!r} does not exist "
                         f"(run `sphv verify --out {directory}` first)")
    for name in ("results.csv", "results.json"):
        candidate = os.path.join(directory, name)
        if os.path.isfile(candidate):
            return candidate
    raise InputError(f"{directory}: no results.csv or results.json (run `sphv verify --out {directory}`)")


def build_info(directory):
    """The build record sphv verify keeps in results.json ("build": commit, time, ...), or {}."""
    try:
        with open(os.path.join(directory, "results.json"), encoding="utf-8") as f:
            doc = json.load(f)
    except (OSError, json.JSONDecodeError):
        return {}
    build = doc.get("build") if isinstance(doc, dict) else None
    return build if isinstance(build, dict) else {}


def load_rows(directory):
    path = find_table(directory)
    rows = _read_csv(path) if path.endswith(".csv") else _read_json(path)
    if not rows:
        raise InputError(f"{path}: the table has a header but no rows")
    return path, rows


def group_series(rows, source="results table"):
    """Rows grouped into refinement series, each sorted by level; duplicate levels are an error."""
    groups = {}
    for r in rows:
        k = tuple(r[c] for c in SERIES_KEY)
        groups.setdefault(k, []).append(r)
    series = []
    for k, members in groups.items():
        members.sort(key=lambda r: r["level"])
        levels = [r["level"] for r in members]
        if len(set(levels)) != len(levels):
            raise InputError(f"{source}: case '{k[1]}' (region {k[9]}, norm {k[10]}) has duplicate "
                             f"levels {sorted(levels)}")
        series.append(Series(key=dict(zip(SERIES_KEY, k)), levels=members))
    series.sort(key=lambda s: tuple(str(s.key[c]) for c in SERIES_KEY))
    return series
