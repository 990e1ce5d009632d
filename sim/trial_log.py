"""One append-only log of trial rows (JSON lines) for every long job: benchmarks and dataset generation.

A row is a flat dict written as one line the moment its trial ends, so an interrupted job loses at most the
trial in flight; a rerun reads the log and skips the keys already there (:meth:`TrialLog.done`). A last line
cut short by a kill is ignored on reading (and overwritten by the next append). :func:`aggregate` and
:func:`aggregate_by` give the rates that the tables report (the paper's "prediction", "grasp success" and the
strict success; lift success and robust success with Wilson 95% intervals) overall, by object class and by size,
and :func:`family_counts` how many executed grasps were of each grasp family (:mod:`sim.grasp_family`).
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterable, Sequence
from pathlib import Path

import numpy as np

__all__ = ["INTERVAL_KEYS", "RATE_KEYS", "TrialLog", "aggregate", "aggregate_by", "family_counts", "wilson"]

RATE_KEYS = {
    "prediction": "prediction_rate",
    "success": "success_rate",
    "strict_success": "strict_success_rate",
    "robust_success": "robust_success_rate",
}
#: The rates reported with a Wilson 95% interval (``<rate>_ci``): lift success (the paper's) and robust success.
INTERVAL_KEYS = ("success", "robust_success")


def wilson(successes: int, trials: int, z: float = 1.96) -> tuple[float, float]:
    """The Wilson score interval of a success rate (95% with the default ``z``); (nan, nan) without trials."""
    if trials <= 0:
        return float("nan"), float("nan")
    p = successes / trials
    denom = 1 + z * z / trials
    centre = (p + z * z / (2 * trials)) / denom
    half = z * math.sqrt(p * (1 - p) / trials + z * z / (4 * trials * trials)) / denom
    return max(0.0, centre - half), min(1.0, centre + half)


class TrialLog:
    """Rows of one job, keyed by the values of ``key_fields`` (e.g. ``("seed", "method")``). ``stamp``: fields
    written into every appended row that does not set them itself (a runner's ``{"commit": ...}``, so that a log
    resumed at another commit says which trials ran where)."""

    def __init__(self, path, key_fields: Sequence[str], stamp: dict | None = None):
        self.path = Path(path)
        self.key_fields = tuple(key_fields)
        self.stamp = dict(stamp or {})
        self.rows: list[dict] = []
        if self.path.is_file():
            text = self.path.read_text()
            lines = text.splitlines()
            good = []
            for i, line in enumerate(lines):
                try:
                    self.rows.append(json.loads(line))
                    good.append(line)
                except json.JSONDecodeError:
                    if i != len(lines) - 1:
                        raise ValueError(f"{self.path}: line {i + 1} is not JSON; the log is damaged") from None
            if len(good) != len(lines) or (text and not text.endswith("\n")):
                self.path.write_text("".join(g + "\n" for g in good))  # drop a line cut short by a kill
        self._keys = {self.key(r) for r in self.rows}

    def key(self, row: dict) -> tuple:
        return tuple(row.get(k) for k in self.key_fields)

    def done(self, **key) -> bool:
        """Whether a row with these key values is in the log."""
        return tuple(key.get(k) for k in self.key_fields) in self._keys

    def append(self, row: dict) -> None:
        """Write ``row`` with the log's ``stamp`` (one line, flushed) and keep it."""
        row = {**row, **{k: v for k, v in self.stamp.items() if k not in row}}
        self.path.parent.mkdir(parents=True, exist_ok=True)
        with open(self.path, "a") as fh:
            fh.write(json.dumps(row, default=_json_default) + "\n")
            fh.flush()
        self.rows.append(row)
        self._keys.add(self.key(row))

    def select(self, **values) -> list[dict]:
        """The rows whose fields equal ``values``."""
        return [r for r in self.rows if all(r.get(k) == v for k, v in values.items())]


def _json_default(x):
    if isinstance(x, np.generic):
        return x.item()
    if isinstance(x, np.ndarray):
        return x.tolist()
    raise TypeError(f"not JSON serialisable: {type(x).__name__}")


def family_counts(rows: Iterable[dict]) -> dict[str, int]:
    """How many rows executed a grasp of each family: the count per non-empty ``grasp_family``
    (:attr:`sim.trial.TrialOutcome.grasp_family`), by name. Rows without one (nothing executed, an older log, or
    a trial that ended before closing) are not counted; no such row: an empty dict."""
    out: dict[str, int] = {}
    for r in rows:
        f = r.get("grasp_family")
        if f:
            out[str(f)] = out.get(str(f), 0) + 1
    return dict(sorted(out.items()))


def aggregate(rows: Iterable[dict]) -> dict:
    """``trials``, the mean of each boolean of :data:`RATE_KEYS` present in the rows (NaN without rows), for
    :data:`INTERVAL_KEYS` the count (``<field>_count``) and the Wilson interval (``<rate>_ci``), and where the
    rows name grasp families ``families`` (:func:`family_counts`)."""
    rows = list(rows)
    out: dict = {"trials": len(rows)}
    for field, name in RATE_KEYS.items():
        vals = [bool(r[field]) for r in rows if field in r]
        out[name] = float(np.mean(vals)) if vals else float("nan")
        if field in INTERVAL_KEYS and vals:
            out[f"{field}_count"] = int(sum(vals))
            out[f"{name}_ci"] = list(wilson(int(sum(vals)), len(vals)))
    families = family_counts(rows)
    if families:
        out["families"] = families
    return out


def aggregate_by(rows: Iterable[dict], field: str, order: Sequence[str] | None = None) -> dict[str, dict]:
    """:func:`aggregate` per value of ``field`` (in ``order`` first, then as met; values in ``order`` with no
    row are left out)."""
    rows = list(rows)
    seen = list(dict.fromkeys(str(r[field]) for r in rows if field in r))
    names = [v for v in (order or []) if v in seen] + [v for v in seen if v not in (order or [])]
    return {v: aggregate(r for r in rows if str(r.get(field)) == v) for v in names}
