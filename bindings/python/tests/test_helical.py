"""Helical pairs, lead modifications and misalignment through the config dict (docs/model.md §22).

The binding passes the dict through the engine's own spec, so the new keys need no binding code;
these tests check that they arrive and that the per-pair arrays are per tooth pair."""

import math

import numpy as np
import pytest

import gearmesh


def automotive(**model):
    return {
        "pair": {"module_mm": 2.5, "face_width_mm": 20.0, "helix_angle_deg": 25.0},
        "pinion": {"teeth": 23, "bore_radius_mm": 12.0, "lead_crowning": {"amplitude_um": 8.0}},
        "gear": {"teeth": 47, "bore_radius_mm": 25.0},
        "load": {"torque_nm": 150.0},
        "model": model,
        "sweep": {"positions_per_cycle": 24},
    }


def test_helical_keys_reach_the_engine():
    res = gearmesh.run(automotive())
    s = res.summary
    # ε_β = b sin β/(π m_n) = 20 × 0.422618/(π × 2.5) = 1.076189 (hand computation);
    # ε_α = 1.455614 (docs/model.md §22.1 and crates/gearmesh/tests/helical.rs).
    assert s["overlap_ratio"] == pytest.approx(1.076189, abs=1e-6)
    assert s["contact_ratio"] == pytest.approx(1.455614, abs=1e-6)
    assert s["total_contact_ratio"] == pytest.approx(2.531803, abs=1e-6)
    assert s["settings"]["slices"] == 40
    assert s["geometry"]["helix"]["normal_module_mm"] == pytest.approx(2.5)
    assert s["face_load_factor_max"] > 1.0
    # K_Hβ per position over b/20 strips, its largest in the summary; ISO 6336-1 method C beside
    # it (crowned: B2 = 0.5; aligned: F_βx = F_βx,min = 0.005 F_m/b, docs/model.md §22.6).
    assert res.k_h_beta.shape == res.k_mesh.shape
    assert np.all(res.k_h_beta >= 1.0)
    assert s["k_h_beta_max"] == pytest.approx(res.k_h_beta.max(), rel=1e-12)
    iso = s["iso6336"]["method_c_face_load"]
    assert iso["b2"] == 0.5
    assert iso["f_beta_x_um"] == pytest.approx(0.005 * iso["line_load_n_per_mm"], rel=1e-12)
    assert s["iso6336"]["k_h_beta"] == pytest.approx(
        1.0 + iso["f_beta_y_um"] * iso["c_gamma_beta"] / (2.0 * iso["line_load_n_per_mm"]), rel=1e-12)
    # The per-pair arrays are per tooth pair: their forces sum to F = T0/R_bp at every position.
    rbp = s["geometry"]["pinion"]["base_radius_mm"] * 1e-3
    assert np.allclose(res.force.sum(axis=1), 150.0 / rbp, rtol=1e-10)
    assert np.all(np.isfinite(res.k_mesh)) and np.all(res.k_mesh > 0)


def test_a_spur_pair_sliced_equals_the_unsliced_pair():
    cfg = {
        "pair": {"module_mm": 1.0, "face_width_mm": 20.0},
        "pinion": {"teeth": 40, "bore_radius_mm": 6.0},
        "gear": {"teeth": 40, "bore_radius_mm": 6.0},
        "sweep": {"positions_per_cycle": 24},
    }
    spur = gearmesh.run(cfg)
    sliced = gearmesh.run({**cfg, "model": {"slices": 12}})
    np.testing.assert_allclose(sliced.k_mesh, spur.k_mesh, rtol=1e-9)
    np.testing.assert_allclose(sliced.force, spur.force, rtol=1e-9, atol=1e-9)
    assert math.isclose(sliced.summary["overlap_ratio"], 0.0)


def test_bad_helical_input_is_a_keyed_error():
    cfg = automotive(slices=0)
    with pytest.raises(ValueError, match="model.slices"):
        gearmesh.run(cfg)
    cfg = automotive()
    cfg["pair"]["helix_angle_deg"] = 60.0
    with pytest.raises(ValueError, match="pair.helix_angle_deg"):
        gearmesh.run(cfg)


def test_the_high_preset_runs_on_a_helical_pair():
    """fidelity = "high" on a helical pair: the generated transverse tooth (docs/model.md §12.1),
    Weber contact and tip corners on every slice; the forces still sum to F (the corner forces
    are shares of F), and the corners carry load."""
    res = gearmesh.run(automotive(fidelity="high", slices=12))
    s = res.summary
    assert s["settings"]["contact"] == "weber" and s["settings"]["extended_contact"]
    assert s["extended_contact"]["loaded_fraction"] > 0.0
    rbp = s["geometry"]["pinion"]["base_radius_mm"] * 1e-3
    assert np.allclose(res.force.sum(axis=1), 150.0 / rbp, rtol=1e-9)
    assert np.all(np.isfinite(res.k_mesh)) and np.all(res.k_mesh > 0)
    # The generated tooth is stiffer than the paper's form (thicker root), as for spur pairs.
    paper_form = gearmesh.run(automotive(fidelity="high", slices=12, tooth_form="chen_shao"))
    assert s["k_mesh_mean_n_per_m"] > paper_form.summary["k_mesh_mean_n_per_m"]
