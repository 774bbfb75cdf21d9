"""Planetary gear sets from Python (docs/input.md §8, docs/model.md §26).

``planetary(config)`` solves a set file (``[planetary]`` with ``[planetary.sun]``,
``[planetary.planet]``, ``[planetary.ring]``, ``[pair]``, ``[load]``) as ``gearmesh run SET.toml``
does: every mesh by the pair engine at its phase and load, the planet load sharing with pin
errors, the net excitation on sun, ring and carrier, the modes of the lumped model, and with
``[dynamics]`` the set's response over a speed range (docs/model.md §26.6).
"""

from __future__ import annotations

import warnings

from typing import Any, Dict, List, Optional

from ._gearmesh import GearmeshWarning, _planetary
from ._warnings import RunWarning

#: The tables of a set's run (the CSV files of ``gearmesh run``, without ``.csv``).
TABLES = ("meshes", "trace", "planet_loads", "net_excitation", "modes", "load_sharing")
#: The tables of a set's ``[dynamics]`` (``planetary_dynamics.csv``,
#: ``planetary_dynamic_meshes.csv``, ``planetary_dynamic_spectra.csv``).
DYNAMICS_TABLES = ("dynamics", "dynamic_meshes", "dynamic_spectra")


class PlanetaryResult:
    """A planetary set's run: ``summary`` (``summary.json`` as a dict: ``planetary.mesh_phases``,
    ``planetary.load_sharing_factor``, ``planetary.modes``, …), each table as a dict of columns
    (``tables["net_excitation"]["amplitude"]``; with ``[dynamics]`` also ``dynamics``,
    ``dynamic_meshes`` and ``dynamic_spectra``), ``warnings`` (the run's, as strings) and
    :meth:`to_pandas` for a DataFrame."""

    def __init__(self, raw: Dict[str, Any]):
        self.summary: Dict[str, Any] = raw["summary"]
        self.tables: Dict[str, Dict[str, List[Any]]] = {t: raw[t] for t in TABLES}
        for t in DYNAMICS_TABLES:
            if raw.get(t) is not None:
                self.tables[t] = raw[t]
        self.warnings: List[RunWarning] = [RunWarning(w) for w in raw.get("warnings", [])]
        for w in self.warnings:
            warnings.warn(str(w), GearmeshWarning, stacklevel=3)

    @property
    def dynamics(self) -> Optional[Dict[str, Any]]:
        """``summary["planetary"]["dynamics"]`` (largest dynamic factor and load sharing with their
        speeds, speeds with contact loss or without a steady state), or None without
        ``[dynamics]``."""
        return self.summary["planetary"].get("dynamics")

    @property
    def load_sharing_factor(self) -> float:
        """K_γ = largest planet load / mean."""
        return float(self.summary["planetary"]["load_sharing_factor"])

    @property
    def mesh_phases(self) -> List[Dict[str, Any]]:
        """One dict per mesh: ``mesh`` ("sun-planet 2", "planet 2-ring") and ``phase_mesh_cycles``."""
        return list(self.summary["planetary"]["mesh_phases"])

    @property
    def modes(self) -> List[Dict[str, Any]]:
        """One dict per natural frequency: ``frequency_hz``, ``type``, ``multiplicity``."""
        return list(self.summary["planetary"]["modes"])

    def to_pandas(self, table: str = "net_excitation") -> Any:
        """Table ``table`` (one of :data:`TABLES`, or of :data:`DYNAMICS_TABLES` with
        ``[dynamics]``) as a pandas DataFrame."""
        if table not in self.tables:
            raise ValueError(f"table must be one of {', '.join(self.tables)}, not {table!r}")
        try:
            import pandas as pd
        except ImportError as e:  # pragma: no cover - pandas is optional
            raise ImportError(f"to_pandas needs pandas (pip install pandas): {e}") from e
        return pd.DataFrame(self.tables[table])

    def __repr__(self) -> str:
        p = self.summary["planetary"]
        return (
            f"gearmesh.PlanetaryResult({p['sun_teeth']}/{p['planet_teeth']}/{p['ring_teeth']}, "
            f"{p['planets']} planets, K_γ = {p['load_sharing_factor']:.4f})"
        )


def planetary(config: Any) -> PlanetaryResult:
    """Solves a planetary set (a dict with ``planetary``, TOML text, or a path) as ``gearmesh
    run`` does; bad input raises ``ValueError`` with every problem."""
    return PlanetaryResult(_planetary(config))
