"""The warm path (GearPair.solve / sweep_torque reusing the PreparedPair) against cold runs."""

import copy

import numpy as np
import pytest

import gearmesh

ARRAYS = ("angle_deg", "k_mesh", "nste", "lste", "loaded_pairs", "pairs_in_zone", "force", "lsr", "s")

RELIEF = {
    "pinion": {"tip_relief": {"amplitude_um": 10.0, "length_mm": 0.5, "shape": "parabolic"}},
    "gear": {"tip_relief": {"amplitude_um": 6.0, "length_mm": 0.4}},
    "profile_error": {"harmonics": [{"order": 2, "amplitude_um": 1.0, "phase_rad": 0.5}]},
}


def assert_results_equal(a, b, rtol=1e-12):
    for name in ARRAYS:
        np.testing.assert_allclose(getattr(a, name), getattr(b, name), rtol=rtol, atol=0, err_msg=name)


def small_config(**model):
    cfg = gearmesh.default_config()
    cfg["sweep"]["positions_per_cycle"] = 120
    cfg["model"].update(model)
    return cfg


def test_warm_torque_equals_cold_run():
    cfg = small_config()
    pair = gearmesh.GearPair(cfg)
    warm = pair.solve(torque_nm=85.0)
    cold_cfg = copy.deepcopy(cfg)
    cold_cfg["load"]["torque_nm"] = 85.0
    cold = gearmesh.run(cold_cfg)
    assert_results_equal(warm, cold)
    assert warm.summary == cold.summary
    # Without arguments: the config's own case; the pair keeps its torque.
    assert pair.solve().summary == gearmesh.run(cfg).summary
    assert pair.torque_nm == 40.0


def test_warm_deviations_equal_cold_run():
    cfg = small_config()
    pair = gearmesh.GearPair(cfg)
    warm = pair.solve(torque_nm=60.0, deviations=RELIEF)
    cold_cfg = copy.deepcopy(cfg)
    cold_cfg["load"]["torque_nm"] = 60.0
    cold_cfg["pinion"].update(RELIEF["pinion"])
    cold_cfg["gear"].update(RELIEF["gear"])
    cold_cfg["profile_error"] = RELIEF["profile_error"]
    cold = gearmesh.run(cold_cfg)
    assert_results_equal(warm, cold)
    assert warm.summary == cold.summary
    assert np.ptp(warm.nste) > 1e-6  # the deviations took effect (NSTE p-p > 1 µm)
    # Deviations replace the config's: {} removes them again.
    relieved = gearmesh.GearPair(cold_cfg)
    assert_results_equal(relieved.solve(torque_nm=60.0, deviations={}), pair.solve(torque_nm=60.0))


def test_sweep_torque_equals_solve_and_is_monotonic():
    pair = gearmesh.GearPair(small_config())
    torques = np.array([5.0, 20.0, 40.0, 80.0, 160.0])
    out = pair.sweep_torque(torques)
    assert set(out) == {
        "torque_nm", "k_mesh_mean_n_per_m", "k_mesh_min_n_per_m", "k_mesh_max_n_per_m",
        "lste_mean_um", "lste_pp_um", "nste_pp_um", "multi_contact_fraction",
    }
    for v in out.values():
        assert v.shape == (5,) and v.dtype == np.float64
    for i, t in enumerate(torques):
        s = pair.solve(torque_nm=float(t)).summary
        for key in out:
            if key != "torque_nm":
                assert out[key][i] == s[key], (key, t)
    # Nonlinear Hertzian contact (δ = C_h F^0.9) stiffens with load: K_mesh rises with torque,
    # and so does the LSTE.
    assert np.all(np.diff(out["k_mesh_mean_n_per_m"]) > 0)
    assert np.all(np.diff(out["k_mesh_min_n_per_m"]) > 0)
    assert np.all(np.diff(out["lste_pp_um"]) > 0)
    assert np.all(out["nste_pp_um"] == 0.0)


def test_linear_contact_stiffness_does_not_depend_on_torque():
    # Linear contact and no deviations: the problem is linear in F, so K_mesh = F/LSTE is the
    # same at every torque and LSTE scales with it.
    pair = gearmesh.GearPair(small_config(contact="linear"))
    out = pair.sweep_torque([10.0, 100.0], full=True)
    np.testing.assert_allclose(out["k_mesh"][0], out["k_mesh"][1], rtol=1e-9)
    np.testing.assert_allclose(out["lste"][1], 10.0 * out["lste"][0], rtol=1e-9)
    assert out["k_mesh"].shape == (2, 120) and out["loaded_pairs"].dtype == np.int64


def test_sweep_torque_full_arrays_match_solve():
    pair = gearmesh.GearPair(small_config())
    out = pair.sweep_torque([30.0, 90.0], deviations=RELIEF, full=True)
    for i, t in enumerate((30.0, 90.0)):
        res = pair.solve(torque_nm=t, deviations=RELIEF)
        np.testing.assert_array_equal(out["k_mesh"][i], res.k_mesh)
        np.testing.assert_array_equal(out["lste"][i], res.lste)
        np.testing.assert_array_equal(out["loaded_pairs"][i], res.loaded_pairs)

