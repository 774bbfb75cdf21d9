"""Shapes, dtypes and the physics the arrays must obey, on the default case."""

import math

import numpy as np
import pytest

import gearmesh


@pytest.fixture(scope="module")
def res():
    return gearmesh.run()


def test_shapes_and_dtypes(res):
    n = 360
    for name in ("angle_deg", "k_mesh", "nste", "lste"):
        a = getattr(res, name)
        assert isinstance(a, np.ndarray) and a.dtype == np.float64 and a.shape == (n,), name
    for name in ("loaded_pairs", "pairs_in_zone"):
        a = getattr(res, name)
        assert a.dtype == np.int64 and a.shape == (n,), name
    # ε = 1.7135 → at most two pairs in the zone: two pair columns.
    for name in ("force", "lsr", "s"):
        a = getattr(res, name)
        assert a.dtype == np.float64 and a.shape == (n, 2), name
    assert len(res) == n
    assert isinstance(res.summary, dict)
    assert res.warnings == []


def test_arrays_obey_equilibrium_and_kinematics(res):
    summary = res.summary
    force = summary["mesh_force_n"]
    # F = T0 / R_bp with R_bp = 20 mm · cos 20°.
    assert force == pytest.approx(40.0 / (0.020 * math.cos(math.radians(20.0))), rel=1e-12)
    # Force balance at every position: Σ F_k = F, Σ Lsr_k = 1.
    np.testing.assert_allclose(res.force.sum(axis=1), force, rtol=1e-9)
    np.testing.assert_allclose(res.lsr.sum(axis=1), 1.0, rtol=1e-9)
    # θ_i = i · (360°/z)/N.
    np.testing.assert_allclose(res.angle_deg, np.arange(360) * 9.0 / 360, rtol=0, atol=1e-12)
    # Pairs outside the zone carry nothing; pairs in the zone lie on the path of contact.
    geo = gearmesh.GearPair().geometry()
    s_a, s_e = geo["s_a_mm"] * 1e-3, geo["s_e_mm"] * 1e-3
    for k in range(2):
        inside = res.pairs_in_zone > k
        assert np.all(res.force[~inside, k] == 0.0) and np.all(res.s[~inside, k] == 0.0)
        assert np.all((res.s[inside, k] >= s_a - 1e-12) & (res.s[inside, k] <= s_e + 1e-12))
    assert set(np.unique(res.loaded_pairs)) == {1, 2}
    # No deviations: NSTE is zero and K_mesh = F / LSTE.
    assert np.all(res.nste == 0.0)
    np.testing.assert_allclose(res.k_mesh, force / res.lste, rtol=1e-12)
    # The summary is the arrays' statistics.
    assert summary["k_mesh_mean_n_per_m"] == pytest.approx(res.k_mesh.mean(), rel=1e-12)
    assert summary["lste_pp_um"] == pytest.approx(np.ptp(res.lste) * 1e6, rel=1e-12)


def test_default_config_has_the_input_file_keys():
    cfg = gearmesh.default_config()
    assert set(cfg) == {"pair", "pinion", "gear", "load", "model", "sweep"}
    assert cfg["pinion"]["teeth"] == 40 and cfg["gear"]["bore_radius_mm"] == 6.0
    assert cfg["pair"] == {"module_mm": 1.0, "pressure_angle_deg": 20.0, "face_width_mm": 20.0}
    assert cfg["load"] == {"torque_nm": 40.0}
    assert cfg["sweep"] == {"positions_per_cycle": 360, "cycles": 1, "span": "mesh_cycle"}
    assert gearmesh.GearPair(cfg).config == cfg


def test_numpy_values_in_a_config_dict():
    cfg = gearmesh.default_config()
    cfg["sweep"]["positions_per_cycle"] = np.int64(36)
    cfg["load"]["torque_nm"] = np.float32(40.0)
    cfg["pair"]["center_distance_mm"] = None  # None = absent
    res = gearmesh.run(cfg)
    assert res.k_mesh.shape == (36,)


def test_to_pandas(res):
    pd = pytest.importorskip("pandas")
    df = res.to_pandas()
    assert isinstance(df, pd.DataFrame)
    # The CLI's mesh.csv columns, units in the names.
    assert df.index.name == "angle_deg"
    np.testing.assert_array_equal(df.index.to_numpy(), res.angle_deg)
    assert list(df.columns) == [
        "k_mesh_n_per_m", "nste_um", "lste_um", "loaded_pairs", "face_load_factor",
        "k_h_beta",
        "s1_mm", "f1_n", "lsr1", "s2_mm", "f2_n", "lsr2",
        "pinion_tooth1", "gear_tooth1", "pinion_tooth2", "gear_tooth2",
    ]
    assert len(df) == 360
    np.testing.assert_array_equal(df["k_mesh_n_per_m"].to_numpy(), res.k_mesh)
    np.testing.assert_allclose(df["lste_um"].to_numpy(), res.lste * 1e6, rtol=1e-15)
    # The arrays under the names with their units (issue 28): the same numbers as the table.
    np.testing.assert_array_equal(res.lste_um, df["lste_um"].to_numpy())
    np.testing.assert_array_equal(res.nste_um, df["nste_um"].to_numpy())
    np.testing.assert_array_equal(res.k_mesh_n_per_m, res.k_mesh)
    np.testing.assert_allclose(res.s_mm, res.s * 1e3, rtol=0)
    np.testing.assert_array_equal(res.force_n, res.force)
    inside = res.pairs_in_zone > 1
    np.testing.assert_array_equal(df["lsr2"].to_numpy()[inside], res.lsr[inside, 1])
    assert df["lsr2"][~inside].isna().all()
