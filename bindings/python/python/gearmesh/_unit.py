"""Gear units from Python (docs/input.md §7, docs/rexs.md).

``import_rexs(path)`` returns the cylindrical stages of a REXS file as configs (dicts, as
:func:`gearmesh.run` takes them) with the warnings of the import and the stages as one unit
config; ``run_unit(config)`` solves a unit as ``gearmesh run UNIT.toml`` does: every stage at its
own torque and speed, carried through the ratios without losses, and the unit summary
(``unit_summary.json``) with its rows as a DataFrame.
"""

from __future__ import annotations

from typing import Any, Dict, List, NamedTuple, Optional

from ._gearmesh import _run_unit
from ._gearmesh import import_rexs as _import_rexs


class RexsImport(NamedTuple):
    """What :func:`import_rexs` read: ``stages`` (one config per cylindrical stage, input
    first), ``warnings`` (defaults used, placeholders refused, components skipped), ``unit``
    (the stages inline as one unit config for :func:`run_unit`, without their load-spectrum
    studies; None when the stages do not form one chain or there are none) and ``planetary``
    (one set config per planetary stage, as :func:`gearmesh.planetary` takes it)."""

    stages: List[Dict[str, Any]]
    warnings: List[str]
    unit: Optional[Dict[str, Any]]
    planetary: List[Dict[str, Any]] = []


def import_rexs(path: Any) -> RexsImport:
    """Imports the cylindrical and planetary stages of a REXS file (``.rexs`` XML or ``.rexsj``
    JSON) as ``gearmesh import`` does; every stage and set is validated by the engine
    (``ValueError`` with every problem otherwise)."""
    raw = _import_rexs(path)
    return RexsImport(
        list(raw["stages"]), list(raw["warnings"]), raw["unit"], list(raw["planetary"])
    )


class UnitResult:
    """A gear unit's run: ``summary`` (the CLI's ``unit_summary.json`` as a dict), ``stages``
    (one :class:`gearmesh.Result` per stage, at its carried torque), ``configs`` (each stage's
    config with that torque, and speed in its ``dynamics``) and :meth:`to_pandas` (the rows of
    ``unit_summary.csv``)."""

    def __init__(self, summary: Dict[str, Any], configs: List[Dict[str, Any]], stages: List[Any]):
        self.summary: Dict[str, Any] = summary
        self.configs: List[Dict[str, Any]] = configs
        self.stages: List[Any] = stages

    @property
    def rows(self) -> List[Dict[str, Any]]:
        """One dict per stage (the columns of ``unit_summary.csv``; None where absent)."""
        return list(self.summary["stages"])

    @property
    def notes(self) -> List[str]:
        """Notes of the loading (a stage file's own torque replaced, its study not run)."""
        return list(self.summary["notes"])

    def to_pandas(self) -> Any:
        """The unit summary's rows as a pandas DataFrame, one row per stage."""
        try:
            import pandas as pd
        except ImportError as e:  # pragma: no cover - pandas is optional
            raise ImportError(f"to_pandas needs pandas (pip install pandas): {e}") from e
        return pd.DataFrame(self.rows)

    def __len__(self) -> int:
        return len(self.stages)

    def __repr__(self) -> str:
        u = self.summary["unit"]
        return f"gearmesh.UnitResult({len(self.stages)} stages, input {u['input_torque_nm']} N·m)"


def run_unit(config: Any) -> UnitResult:
    """Solves a gear unit (a dict with ``unit`` and ``stage``, TOML text, or a path; a stage
    file's ``input`` is relative to the unit file, or to the working folder for a dict or text)
    as ``gearmesh run`` does. The unit summary comes from the CLI's unit path; each stage's
    arrays from :func:`gearmesh.run` of its config (so a stage's sweep is solved twice)."""
    from . import run

    summary, configs = _run_unit(config)
    configs = list(configs)
    stages = [run(c) for c in configs]
    return UnitResult(summary, configs, stages)
