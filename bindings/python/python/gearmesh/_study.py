"""Results of a ``[study]`` or ``[tolerance]`` input, as ``gearmesh run`` writes them.

``gearmesh.run(config)`` returns a :class:`StudyResult` for a file with a ``[study]`` table and
a :class:`ToleranceResult` for one with a ``[tolerance]`` table (a table is never ignored).
"""

from __future__ import annotations

import io
from typing import Any, Dict, List


def _read_csv(text: str) -> Any:
    try:
        import pandas as pd
    except ImportError as e:  # pragma: no cover - pandas is optional
        raise ImportError(f"this table needs pandas (pip install pandas): {e}") from e
    return pd.read_csv(io.StringIO(text))


class StudyResult:
    """A parameter study: one :class:`gearmesh.Result` per variant, in the order of the values.

    ``summary`` is the CLI's ``study_summary.csv`` as a pandas DataFrame (units in the column
    names: ``k_mesh_mean_n_per_m``, ``lste_pp_um``, ...).
    """

    def __init__(self, raw: Dict[str, Any]) -> None:
        self.key: str = raw["key"]
        """The varied input key (``load.torque_nm``)."""
        self.values: List[str] = list(raw["values"])
        """The study values as written in TOML."""
        self.variants: List[Any] = list(raw["variants"])
        """One ``Result`` per value."""
        self._summary_csv: str = raw["summary_csv"]

    @property
    def summary(self) -> Any:
        """``study_summary.csv`` as a pandas DataFrame, one row per variant."""
        return _read_csv(self._summary_csv)

    @property
    def warnings(self) -> List[str]:
        """Every distinct warning of the variants, in order (each a ``RunWarning``: a str with
        its ``code``)."""
        out: List[str] = []
        for r in self.variants:
            for w in r.warnings:
                if w not in out:
                    out.append(w)
        return out

    def __len__(self) -> int:
        return len(self.variants)

    def __repr__(self) -> str:
        return f"gearmesh.StudyResult({self.key}: {len(self.variants)} variants)"


class ToleranceResult:
    """A Monte Carlo tolerance study: the nominal :class:`gearmesh.Result`, the samples (the
    CLI's ``tolerance.csv`` as a DataFrame) and their statistics (``tolerance_summary.json``)."""

    def __init__(self, raw: Dict[str, Any]) -> None:
        self.nominal: Any = raw["nominal"]
        """The nominal design (the deviations as written in the file)."""
        self.summary: Dict[str, Any] = raw["summary"]
        """Mean, std, min, p5, p50, p95, max of lste_pp_um, k_mesh_mean_n_per_m and
        k_mesh_ripple_n_per_m over the samples."""
        self._samples_csv: str = raw["samples_csv"]

    @property
    def samples(self) -> Any:
        """``tolerance.csv`` as a pandas DataFrame: sample, the varied parameters (dotted keys, in
        their units), lste_pp_um, k_mesh_mean_n_per_m, k_mesh_ripple_n_per_m."""
        return _read_csv(self._samples_csv)

    @property
    def warnings(self) -> List[str]:
        """The warnings of the nominal run."""
        return list(self.nominal.warnings)

    def __repr__(self) -> str:
        return f"gearmesh.ToleranceResult({self.summary['samples']} samples)"


def wrap(raw: Any) -> Any:
    """The native ``run``'s answer as a result object."""
    if isinstance(raw, dict):
        if raw.get("kind") == "study":
            return StudyResult(raw)
        if raw.get("kind") == "tolerance":
            return ToleranceResult(raw)
    return raw
