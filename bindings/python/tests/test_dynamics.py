"""gearmesh.dynamics: the same numbers as ``gearmesh run`` with a ``[dynamics]`` table, the
mesh-mode formula, the primary resonance where the mesh frequency meets it, and bad input.

dynamics_sweep.csv and dynamics.csv are written with 10 significant digits (export::num), so
arrays are compared at rtol 1e-9 (the rounding is at most 5e-10 relative).
"""

import csv
import math
import subprocess

import numpy as np
import pytest

import gearmesh

TABLE1_DYNAMICS = """\
[pair]
module_mm = 1.0
face_width_mm = 20.0
[pinion]
teeth = 40
bore_radius_mm = 6.0
[gear]
teeth = 40
bore_radius_mm = 6.0
[dynamics]
speed_rpm = [3000.0, 8000.0, 15000.0, 16000.0, 24000.0]
damping_ratio = 0.07
spectrum_speed_rpm = 15000.0
"""


def read_csv(path):
    with open(path, newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


def test_arrays_equal_the_cli_files(cli, tmp_path):
    cfg = tmp_path / "dyn.toml"
    cfg.write_text(TABLE1_DYNAMICS, encoding="utf-8")
    out = tmp_path / "out"
    subprocess.run([str(cli), "run", str(cfg), "-q", "--no-plots", "-o", str(out)], check=True)
    rows = read_csv(out / "dynamics_sweep.csv")
    res = gearmesh.dynamics(cfg)
    assert len(rows) == 5 and res.speed_rpm.shape == (5,)
    for name in [
        "speed_rpm",
        "mesh_frequency_hz",
        "dynamic_factor",
        "iso_kv",
        "dte_mean_um",
        "dte_pp_um",
        "dte_rms_um",
        "contact_loss_fraction",
    ]:
        np.testing.assert_allclose(
            getattr(res, name), [float(r[name]) for r in rows], rtol=1e-9, atol=1e-12, err_msg=name
        )
    hist = read_csv(out / "dynamics.csv")
    assert res.history_speed_rpm == 15000.0
    assert res.dte_um.shape == (len(hist),)
    np.testing.assert_allclose(res.dte_um, [float(r["dte_um"]) for r in hist], rtol=1e-9)
    np.testing.assert_allclose(res.lste_um, [float(r["lste_um"]) for r in hist], rtol=1e-9)
    np.testing.assert_allclose(res.mesh_force_n, [float(r["mesh_force_n"]) for r in hist], rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(
        res.dte_residual_um, [float(r["dte_residual_um"]) for r in hist], rtol=1e-9, atol=1e-12
    )
    # Every speed's spectra and sidebands: the CLI's tables, indexed by speed.
    spectra = read_csv(out / "dynamics_spectra.csv")
    df = res.spectra()
    assert list(df.index.names) == ["speed_rpm", "order"]
    assert len(df) == len(spectra)
    np.testing.assert_allclose(
        df["dte_amplitude_um"].to_numpy(), [float(r["dte_amplitude_um"]) for r in spectra], rtol=1e-9
    )
    side = read_csv(out / "dynamics_sidebands.csv")
    assert len(res.sidebands()) == len(side)
    for name in ["fm0", "sideband_level_pinion"]:
        np.testing.assert_allclose(
            getattr(res, name), [float(r[name]) for r in rows], rtol=1e-9, err_msg=name
        )
    codes = {"drive": 1, "separated": 0, "back": -1}
    assert res.contact.tolist() == [codes[r["contact"]] for r in hist]


def test_mesh_mode_and_primary_resonance():
    # f_n = sqrt(k_mean/m_e)/(2π) exactly as reported; with ζ = 0.1 (no contact loss) the DTE RMS
    # over 0.85–1.10 of the primary speed 60 f_n/z_p peaks within 4 % of it (the damped,
    # ripple-softened peak lies ~3 % below; the engine's tests state the case).
    cfg = TABLE1_DYNAMICS.replace("damping_ratio = 0.07", "damping_ratio = 0.1")
    first = gearmesh.dynamics(cfg, speed_rpm=1000.0)
    s = first.summary
    f_n = math.sqrt(s["k_mean_n_per_m"] / s["equivalent_mass_kg"]) / (2 * math.pi)
    assert s["mesh_mode_frequency_hz"] == pytest.approx(f_n, rel=1e-12)
    n_r = 60.0 * f_n / 40.0
    assert s["resonance_speeds"][0]["speed_rpm"] == pytest.approx(n_r, rel=1e-12)
    speeds = n_r * np.linspace(0.85, 1.10, 26)
    res = gearmesh.dynamics(cfg, speed_rpm=speeds.tolist())
    assert all(res.steady)
    assert np.all(res.contact_loss_fraction == 0.0)
    peak = res.speed_rpm[int(np.argmax(res.dte_rms_um))]
    assert abs(peak / n_r - 1.0) < 0.04, (peak, n_r)


def test_speed_rpm_supplies_the_table():
    res = gearmesh.dynamics(None, speed_rpm=[2000.0, 4000.0])
    assert res.speed_rpm.tolist() == [2000.0, 4000.0]
    assert res.summary["model"]["damping_ratio"] == 0.05
    assert "Dynamics(2 speeds" in repr(res)


def test_bad_input_raises_value_error_naming_the_key():
    with pytest.raises(ValueError, match="no \\[dynamics\\] table"):
        gearmesh.dynamics(None)
    with pytest.raises(ValueError, match=r"dynamics\.speed_rpm\[1\] = -1"):
        gearmesh.dynamics(None, speed_rpm=[1000.0, -1.0])
    with pytest.raises(ValueError, match="speed_rpm: expected a number"):
        gearmesh.dynamics(None, speed_rpm="fast")
    bad = TABLE1_DYNAMICS.replace("damping_ratio = 0.07", "damping_ratio = -0.1")
    with pytest.raises(ValueError, match=r"dynamics\.damping_ratio = -0\.1: must be a finite number in \[0, 1\]"):
        gearmesh.dynamics(bad)
    with pytest.raises(ValueError, match=r"dynamics\.speed_rpm = 0\.01: too slow to integrate"):
        gearmesh.dynamics(None, speed_rpm=0.01)


def test_chunks_keep_the_continuation_and_the_history(cli, tmp_path):
    # 12 speeds (two chunks of the binding's 8 between Ctrl-C checks), run-up continuation and
    # the history at the 11th speed: the same numbers as the CLI's single serial sweep.
    speeds = [12000.0 + 500.0 * i for i in range(12)]
    text = TABLE1_DYNAMICS.replace(
        "speed_rpm = [3000.0, 8000.0, 15000.0, 16000.0, 24000.0]",
        "speed_rpm = [" + ", ".join(str(s) for s in speeds) + ']\nstart = "continuation"',
    ).replace("spectrum_speed_rpm = 15000.0", "spectrum_speed_rpm = 17000.0")
    cfg = tmp_path / "chunks.toml"
    cfg.write_text(text, encoding="utf-8")
    out = tmp_path / "out"
    subprocess.run([str(cli), "run", str(cfg), "-q", "--no-plots", "-o", str(out)], check=True)
    rows = read_csv(out / "dynamics_sweep.csv")
    res = gearmesh.dynamics(cfg)
    np.testing.assert_allclose(res.dte_pp_um, [float(r["dte_pp_um"]) for r in rows], rtol=1e-9)
    np.testing.assert_allclose(
        res.dynamic_factor, [float(r["dynamic_factor"]) for r in rows], rtol=1e-9
    )
    assert res.history_speed_rpm == 17000.0
    hist = read_csv(out / "dynamics.csv")
    np.testing.assert_allclose(res.dte_um, [float(r["dte_um"]) for r in hist], rtol=1e-9)
