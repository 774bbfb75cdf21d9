"""Internal gears (a planet–ring mesh) through the Python module (docs/model.md §24).

The binding passes the dict or file through the engine's own spec, so the internal-gear keys need
no binding code; these tests check that they arrive and what the engine makes of them."""

import math
from pathlib import Path

import numpy as np
import pytest

import gearmesh

EXAMPLE = Path(__file__).resolve().parents[3] / "examples" / "internal_planetary.toml"


def ring(**gear):
    return {
        "pair": {"module_mm": 1.0, "face_width_mm": 20.0},
        "pinion": {"teeth": 40, "bore_radius_mm": 6.0},
        "gear": {"internal": True, "teeth": 80, "addendum_coeff": 0.8,
                 "rim_outer_radius_mm": 48.0, **gear},
        "sweep": {"positions_per_cycle": 36},
    }


def test_the_planetary_example_runs_with_the_textbook_contact_ratio():
    res = gearmesh.run(str(EXAMPLE))
    s = res.summary
    # ε = [√(r_a1² − r_b1²) − √(r_a2² − r_b2²) + a sin α_w]/(π m cos α0) with r_a1 = 23 + 1.25·2,
    # r_a2 = 77 − (0.9 − 0.25)·2, a = 54 mm, α_w = α0 = 20° (x1 + x2 = 0).
    c = math.cos(math.radians(20.0))
    ra1, rb1, ra2, rb2 = 25.5, 23.0 * c, 75.7, 77.0 * c
    eps = (math.sqrt(ra1**2 - rb1**2) - math.sqrt(ra2**2 - rb2**2)
           + 54.0 * math.sin(math.radians(20.0))) / (math.pi * 2.0 * c)
    assert s["contact_ratio"] == pytest.approx(eps, abs=1e-9)
    g = s["geometry"]
    assert g["center_distance_mm"] == pytest.approx(54.0, abs=1e-9)
    assert g["gear"]["internal"] is True
    assert g["gear"]["rim_outer_radius_mm"] == pytest.approx(88.0)
    assert "bore_radius_mm" not in g["gear"]
    rbp = g["pinion"]["base_radius_mm"] * 1e-3
    assert np.allclose(res.force.sum(axis=1), 150.0 / rbp, rtol=1e-9)
    assert np.all(np.isfinite(res.k_mesh)) and np.all(res.k_mesh > 0)


def test_a_helical_ring_is_sliced():
    cfg = ring()
    cfg["pair"]["helix_angle_deg"] = 15.0
    res = gearmesh.run(cfg)
    assert res.summary["overlap_ratio"] > 0.0
    assert res.summary["settings"]["slices"] == 40
    assert np.all(res.k_mesh > 0)


def test_bad_internal_input_is_a_keyed_error():
    with pytest.raises(ValueError, match="gear.bore_radius_mm"):
        gearmesh.run(ring(bore_radius_mm=6.0))
    with pytest.raises(ValueError, match="gear.rim_outer_radius_mm"):
        gearmesh.run(ring(rim_outer_radius_mm=30.0))
