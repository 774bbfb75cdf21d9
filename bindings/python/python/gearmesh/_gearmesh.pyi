"""Type stubs of the native module ``gearmesh._gearmesh`` (re-exported by ``gearmesh``)."""

import os
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

Config = Union[Mapping[str, Any], str, "os.PathLike[str]", None]
"""A dict with the keys of the TOML input file, TOML text, a path to a TOML file, or None for
the built-in default case."""

class GearmeshWarning(UserWarning):
    """The model was evaluated outside its fitted ranges or assumptions."""

class Result:
    """A solved sweep over the mesh positions (SI units)."""

    @property
    def angle_deg(self) -> npt.NDArray[np.float64]:
        """Pinion angle θ (degrees), shape (N,)."""
    @property
    def k_mesh(self) -> npt.NDArray[np.float64]:
        """Mesh stiffness K_mesh = F/(δ_LSTE − δ_NSTE) (N/m), shape (N,)."""
    @property
    def nste(self) -> npt.NDArray[np.float64]:
        """Unloaded static transmission error δ_NSTE (m), shape (N,)."""
    @property
    def lste(self) -> npt.NDArray[np.float64]:
        """Loaded static transmission error δ_LSTE (m), shape (N,)."""
    @property
    def loaded_pairs(self) -> npt.NDArray[np.int64]:
        """Tooth pairs carrying load, shape (N,)."""
    @property
    def k_h_beta(self) -> npt.NDArray[np.float64]:
        """ISO 6336-1 K_Hβ over b/20 face strips (–), shape (N,); 1 for an unsliced pair."""
    @property
    def pairs_in_zone(self) -> npt.NDArray[np.int64]:
        """Tooth pairs in the theoretical contact zone, shape (N,)."""
    @property
    def force(self) -> npt.NDArray[np.float64]:
        """Contact force F_k of each tooth pair (N), shape (N, P); 0 outside the zone. A sliced
        (helical) pair's slices are summed; components() has one row per slice."""
    @property
    def lsr(self) -> npt.NDArray[np.float64]:
        """Load-sharing ratio F_k/F, shape (N, P); 0 outside the zone."""
    @property
    def s(self) -> npt.NDArray[np.float64]:
        """Position of each pair on the line of action from N1 (m), shape (N, P); 0 outside. A
        sliced pair's centre of load, Σ F_j s_j / Σ F_j."""
    @property
    def pinion_tooth(self) -> npt.NDArray[np.int64]:
        """Pinion tooth (1 … z_p) of each pair column, shape (N, P); 0 outside the zone."""
    @property
    def gear_tooth(self) -> npt.NDArray[np.int64]:
        """Gear tooth (1 … z_g) of each pair column, shape (N, P); 0 outside the zone."""
    @property
    def summary(self) -> Dict[str, Any]:
        """The CLI's summary.json as a dict (K_mesh statistics in N/m, LSTE/NSTE in µm, orders,
        torque, force, settings, geometry, warnings, input, version)."""
    @property
    def warnings(self) -> List[str]:
        """The warnings of the run: each a ``gearmesh.RunWarning`` (a str, the message) with its
        ``code`` as in summary.json."""
    k_mesh_n_per_m: npt.NDArray[np.float64]
    """K_mesh (N/m), shape (N,) (``k_mesh`` under the name with its unit)."""
    nste_um: npt.NDArray[np.float64]
    """NSTE (µm), shape (N,)."""
    lste_um: npt.NDArray[np.float64]
    """LSTE (µm), shape (N,)."""
    force_n: npt.NDArray[np.float64]
    """Contact force of each pair (N), shape (N, P)."""
    s_mm: npt.NDArray[np.float64]
    """Position of each pair on the line of action (mm from N1), shape (N, P)."""
    def to_pandas(self) -> Any:
        """The CLI's mesh.csv as a pandas.DataFrame (columns with units: angle_deg,
        k_mesh_n_per_m, nste_um, lste_um, loaded_pairs, s{k}_mm, f{k}_n, lsr{k}; NaN outside
        the zone). ImportError without pandas."""
    @property
    def components(self) -> Any:
        """The CLI's components.csv as a pandas.DataFrame indexed by (angle_deg, pair, slice)."""
    def fourier(self, n: int) -> Dict[str, Any]:
        """The first n harmonics of K_mesh, NSTE, LSTE over a mesh cycle with torque_nm and
        mesh_force_n (the CLI's fourier.json entry)."""
    def table(self) -> Any:
        """The CLI's table.csv (uniform grid over a mesh cycle) as a pandas.DataFrame."""
    def save(
        self,
        dir: Union[str, "os.PathLike[str]"],
        format: str = "csv",
        plots: bool = False,
        components: bool = True,
        exports: Sequence[str] = (),
    ) -> List[str]:
        """Writes the output folder of ``gearmesh run`` ("csv", "parquet" or "json" tables);
        returns the file names."""
    def __len__(self) -> int: ...

class GearPair:
    """A gear pair prepared once, then solved for any torque and deviations."""

    def __init__(self, config: Config = None) -> None: ...
    def geometry(self) -> Dict[str, Any]:
        """The geometry (mm, degrees), as in the CLI's summary.json."""
    @property
    def config(self) -> Dict[str, Any]:
        """The configuration, with the keys of the input file."""
    @property
    def torque_nm(self) -> float:
        """Torque on the pinion T0 (N·m) of the configuration."""
    @property
    def positions(self) -> int:
        """Number of positions of the sweep."""
    def solve(
        self,
        torque_nm: Optional[float] = None,
        deviations: Optional[Mapping[str, Any]] = None,
    ) -> Result:
        """Solves the sweep with a new torque and/or deviations (a dict with the keys
        ``pinion``/``gear`` → ``tip_relief``/``profile_deviation`` and ``profile_error`` of the
        input file, replacing the config's deviations), reusing the prepared pair."""
    def sweep_torque(
        self,
        torques: Union[Sequence[float], npt.NDArray[np.floating[Any]]],
        deviations: Optional[Mapping[str, Any]] = None,
        full: bool = False,
    ) -> Dict[str, npt.NDArray[Any]]:
        """Per-torque statistics: torque_nm, k_mesh_mean_n_per_m, k_mesh_min_n_per_m,
        k_mesh_max_n_per_m, lste_mean_um, lste_pp_um, nste_pp_um, multi_contact_fraction;
        with ``full=True`` also k_mesh, lste and loaded_pairs of shape (torques, positions)."""

def default_config() -> Dict[str, Any]:
    """The built-in default case as a dict with the keys of the TOML input file."""

def run(config: Config = None, warn: bool = True) -> Any:
    """Solves ``config`` as ``gearmesh run`` does (a Result, or a dict for a study: see
    ``gearmesh.run``)."""

def _result_from_state(state: Dict[str, Any]) -> Result: ...

class Dynamics:
    """A dynamic run: per-speed arrays of shape (S,) and the time history, shape (T,), of the
    speed ``history_speed_rpm``; every name carries its unit."""

    speed_rpm: npt.NDArray[np.float64]
    """Pinion speeds (rpm)."""
    mesh_frequency_hz: npt.NDArray[np.float64]
    """Mesh frequency f_m = z_p n / 60 (Hz)."""
    dynamic_factor: npt.NDArray[np.float64]
    """Largest dynamic mesh force over the static one, max F_m / F."""
    iso_kv: npt.NDArray[np.float64]
    """ISO 6336-1 method B dynamic factor K_v at the same speeds."""
    dte_mean_um: npt.NDArray[np.float64]
    """Mean dynamic transmission error (µm)."""
    dte_pp_um: npt.NDArray[np.float64]
    """Peak-to-peak dynamic transmission error (µm)."""
    dte_rms_um: npt.NDArray[np.float64]
    """RMS of the dynamic transmission error about its mean (µm)."""
    contact_loss_fraction: npt.NDArray[np.float64]
    """Fraction of the record without drive-side contact."""
    steady: List[bool]
    """Whether each speed reached the steady state before the cap."""
    history_speed_rpm: float
    """The speed of the time history (rpm)."""
    fm0: npt.NDArray[np.float64]
    """FM0 of each speed's DTE: peak-to-peak over the sum of the mesh-harmonic amplitudes."""
    fm4: npt.NDArray[np.float64]
    """FM4: kurtosis of the DTE's difference signal (NaN without a residual)."""
    na4: npt.NDArray[np.float64]
    """NA4: kurtosis of the DTE's residual signal (NaN without a residual)."""
    sideband_level_pinion: npt.NDArray[np.float64]
    """Sum of the pinion-rate sidebands f_m ± k f_r (k ≤ 10) over the amplitude at f_m."""
    sideband_level_gear: npt.NDArray[np.float64]
    """The same for the gear-rate sidebands."""
    time_s: npt.NDArray[np.float64]
    """Time in the recorded steady state (s)."""
    dte_um: npt.NDArray[np.float64]
    """Dynamic transmission error (µm)."""
    lste_um: npt.NDArray[np.float64]
    """Quasi-static LSTE at the same angles (µm)."""
    mesh_force_n: npt.NDArray[np.float64]
    """Dynamic mesh force (N)."""
    dte_residual_um: npt.NDArray[np.float64]
    """The DTE's residual signal (mesh harmonics and shaft orders 1, 2 removed; µm)."""
    dte_difference_um: npt.NDArray[np.float64]
    """The DTE's difference signal (first-order sidebands removed too; µm)."""
    contact: npt.NDArray[np.int8]
    """Contact state: 1 drive side, 0 separated, -1 back side."""
    summary: Dict[str, Any]
    """Model, natural frequencies, resonance speeds, ISO 6336-1 facts, per-speed results."""
    def spectra(self) -> Any:
        """Every speed's order spectra (pandas DataFrame indexed by speed_rpm, order)."""
    def sidebands(self) -> Any:
        """Every speed's sidebands (pandas DataFrame indexed by speed_rpm, shaft, mesh_harmonic, sideband)."""

def dynamics(
    config: Config = None, speed_rpm: Union[float, Sequence[float], None] = None
) -> Dynamics:
    """The dynamic mesh model over the ``[dynamics]`` speeds of ``config`` (or ``speed_rpm``,
    which replaces them and supplies a ``[dynamics]`` table with its defaults when needed)."""


def import_rexs(path: Any) -> Dict[str, Any]:
    """The stages of a REXS file: {"stages": [config, ...], "planetary": [set config, ...],
    "warnings": [...], "unit": config or None}."""
    ...

def _planetary(config: Any = None) -> Dict[str, Any]: ...
def _run_unit(config: Any = None) -> Tuple[Dict[str, Any], List[Dict[str, Any]]]:
    """A unit run: (unit_summary.json as a dict, each stage's config)."""
    ...
