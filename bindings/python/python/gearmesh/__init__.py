"""gearmesh: gear mesh excitations (spur, helical, internal) from Python.

Time-varying mesh stiffness, unloaded and loaded static transmission error (NSTE, LSTE) and
load sharing over the mesh cycle, by the analytical model of Chen, Zhou, Zhai & Wang
(Mech. Mach. Theory 149, 2020, 103838), computed by the Rust engine of the ``gearmesh``
command and returned as numpy arrays (a ``Result``'s arrays in SI units: m, N, N/m, angles in
degrees; its DataFrames and every other name carry their unit: ``lste_um``, ``dte_um``).

>>> import gearmesh
>>> res = gearmesh.run()                       # the built-in default case
>>> res.k_mesh.shape
(360,)
>>> pair = gearmesh.GearPair(gearmesh.default_config())
>>> heavy = pair.solve(torque_nm=80.0)         # reuses the prepared pair
>>> dyn = gearmesh.dynamics(speed_rpm=[3000.0, 16000.0])   # the dynamic mesh model
>>> dyn.dynamic_factor.shape
(2,)

A file with a ``[study]`` or ``[tolerance]`` table gives a :class:`StudyResult` or
:class:`ToleranceResult`; ``run_many(configs, client=None)`` runs many designs on all cores or
on a Dask cluster and keeps every design's result or its error, by index.

Gear units: ``import_rexs(path)`` gives the stages of a REXS file as configs, ``run_unit(config)``
runs a unit (``[unit]`` + ``[[stage]]``) as ``gearmesh run`` does. Planetary sets:
``planetary(config)`` solves a ``[planetary]`` set (docs/input.md §8).

Bad input raises ``ValueError`` with the CLI's message; a solver failure ``RuntimeError``.
"""

from typing import Any, Union

from ._gearmesh import (
    Dynamics,
    GearPair,
    GearmeshWarning,
    Result,
    __version__,
    default_config,
    dynamics,
)
from ._gearmesh import run as _run
from ._many import BatchResult, DesignFailure, run_many
from ._study import StudyResult, ToleranceResult, wrap as _wrap
from ._planetary import PlanetaryResult, planetary
from ._unit import RexsImport, UnitResult, import_rexs, run_unit
from ._warnings import BatchWarning, RunWarning


def run(config: Any = None) -> Union[Result, StudyResult, ToleranceResult]:
    """Solves ``config`` (a dict with the keys of the input file, TOML text, a path, or None for
    the built-in default case) as ``gearmesh run`` does: a :class:`Result`, or for a
    ``[study]`` / ``[tolerance]`` table the study's :class:`StudyResult` /
    :class:`ToleranceResult`."""
    return _wrap(_run(config))


__all__ = [
    "BatchResult",
    "BatchWarning",
    "DesignFailure",
    "Dynamics",
    "GearPair",
    "GearmeshWarning",
    "PlanetaryResult",
    "Result",
    "RunWarning",
    "RexsImport",
    "StudyResult",
    "ToleranceResult",
    "UnitResult",
    "__version__",
    "default_config",
    "dynamics",
    "import_rexs",
    "planetary",
    "run",
    "run_many",
    "run_unit",
]
