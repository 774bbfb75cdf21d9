"""Gear units from Python (issue 26): ``import_rexs`` gives the stages of a REXS file as configs
that ``gearmesh.run`` takes, with the warnings; ``run_unit`` gives what ``gearmesh run UNIT.toml``
writes in ``unit_summary.json`` (compared with the CLI), with each stage's Result."""

import json
import math
import subprocess

import pytest

import gearmesh
from conftest import REPO

REXS = REPO / "examples" / "two_stage_unit.rexs"
UNIT = REPO / "examples" / "two_stage_unit.toml"

# Same run, same code path (gearmesh_report::unit): the numbers agree to the last bits; a
# tolerance of 1e-12 relative allows for nothing but printing and reading JSON floats.
REL = 1e-12


def close(a, b, rel=REL):
    return math.isclose(a, b, rel_tol=rel, abs_tol=0.0)


def test_import_rexs_gives_runnable_configs_and_warnings():
    imp = gearmesh.import_rexs(REXS)
    assert len(imp.stages) == 2
    s1, s2 = imp.stages
    assert s1["pair"]["module_mm"] == 2.5 and s1["pinion"]["teeth"] == 19
    assert s2["gear"]["teeth"] == 44
    assert close(s2["load"]["torque_nm"], 85.0 * 43.0 / 19.0, 1e-9)
    assert any("default:" in w and "cylindrical_gear 11" in w for w in imp.warnings), imp.warnings
    res = gearmesh.run(s1)
    assert res.summary["contact_ratio"] > 1.0
    assert imp.unit is not None
    assert imp.unit["unit"]["input_torque_nm"] == 85.0
    assert imp.unit["unit"]["input_speed_rpm"] == 1450.0
    assert [s["name"] for s in imp.unit["stage"]] == ["Stage 1", "Stage 2"]


def test_import_rexs_refuses_a_bad_file(tmp_path):
    bad = tmp_path / "bad.rexs"
    bad.write_text("<model applicationId='x' version='1.4'><components>", encoding="utf-8")
    with pytest.raises(ValueError, match="import_rexs"):
        gearmesh.import_rexs(bad)


def test_run_unit_of_an_import_carries_the_torque():
    imp = gearmesh.import_rexs(REXS)
    u = gearmesh.run_unit(imp.unit)
    assert len(u) == 2
    rows = u.rows
    assert close(rows[1]["pinion_torque_nm"], 85.0 * 43.0 / 19.0)
    assert close(rows[0]["mesh_frequency_hz"], 19.0 * 1450.0 / 60.0)
    assert rows[1]["iso_kv"] is None  # no [dynamics]: K_v absent, not invented
    # Each stage's Result is the single run of its config at the carried torque.
    for row, res in zip(rows, u.stages):
        assert close(res.summary["k_mesh_mean_n_per_m"], row["k_mesh_mean_n_per_m"], 1e-9)
    df = u.to_pandas()
    assert df.shape[0] == 2 and "k_h_beta_max" in df.columns


def test_run_unit_matches_the_hand_calculation_and_the_cli(cli, tmp_path):
    u = gearmesh.run_unit(UNIT)
    st = u.rows
    # 20/40 then 17/51 at 100 N·m, 3000 rpm: stage 2 at 200 N·m, 1500 rpm; f_z 1000 and 425 Hz.
    assert close(st[1]["pinion_torque_nm"], 200.0)
    assert close(st[1]["pinion_speed_rpm"], 1500.0)
    assert close(st[0]["mesh_frequency_hz"], 1000.0)
    assert close(st[1]["mesh_frequency_hz"], 425.0)
    assert close(u.summary["unit"]["output_torque_nm"], 600.0)
    assert all(r["iso_kv"] >= 1.0 for r in st)  # [dynamics] in the example
    out = tmp_path / "u"
    subprocess.run(
        [str(cli), "run", str(UNIT), "-o", str(out), "--no-plots", "-q"], check=True
    )
    cli_summary = json.loads((out / "unit_summary.json").read_text(encoding="utf-8"))
    for mine, theirs in zip(st, cli_summary["stages"]):
        for key, value in theirs.items():
            if isinstance(value, float):
                assert close(mine[key], value), (key, mine[key], value)
            else:
                assert mine[key] == value, key


def test_run_unit_reports_every_stage_problem():
    text = """
[unit]
input_torque_nm = 100.0
[[stage]]
pair = { module_mm = 2.0, face_width_mm = 20.0 }
pinion = { teeth = 5, bore_radius_mm = 8.0 }
gear = { teeth = 40, bore_radius_mm = 15.0 }
[[stage]]
pair = { module_mm = 3.0, face_width_mm = 30.0 }
pinion = { teeth = 17, bore_radius_mm = 9.0 }
gear = { teeth = 51 }
"""
    with pytest.raises(ValueError) as e:
        gearmesh.run_unit(text)
    msg = str(e.value)
    assert "stage[1].pinion.teeth" in msg and "stage[2].gear.bore_radius_mm" in msg, msg
    with pytest.raises(ValueError, match="needs a unit config"):
        gearmesh.run_unit(None)


def test_import_rexs_gives_the_planetary_sets(tmp_path):
    # A hand-made REXS 1.5 file (crates/gearmesh-rexs/tests/data): a 24/36/96 stage, planets at
    # 0/117/240°, the carrier fixed, 400 N·m on the ring, i.e. 400·24/96 = 100 N·m on the sun.
    path = REPO / "crates" / "gearmesh-rexs" / "tests" / "data" / "planetary_24_36_96_1.5.rexs"
    imp = gearmesh.import_rexs(path)
    assert imp.stages == [] and imp.unit is None
    (s,) = imp.planetary
    p = s["planetary"]
    assert (p["sun"]["teeth"], p["planet"]["teeth"], p["ring"]["teeth"]) == (24, 36, 96)
    assert p["fixed"] == "carrier"
    assert p["planet_angles_deg"] == pytest.approx([0.0, 117.0, 240.0])
    assert s["load"]["torque_nm"] == pytest.approx(100.0, rel=1e-9)
    # The same set as the CLI's import writes: it runs.
    r = gearmesh.planetary(s)
    assert r.summary["planetary"]["planets"] == 3
    assert any("planetary set 1" in w for w in imp.warnings)
