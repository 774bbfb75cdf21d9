"""gearmesh.planetary: a planetary set solved as `gearmesh run SET.toml` solves it (issue 27)."""

import json
import math
import subprocess
from pathlib import Path

import pytest

import gearmesh

REPO = Path(__file__).resolve().parents[3]
EXAMPLE = REPO / "examples" / "planetary.toml"


def test_the_example_set_follows_the_contract():
    r = gearmesh.planetary(EXAMPLE)
    p = r.summary["planetary"]
    assert [m["mesh"] for m in r.mesh_phases][:4] == [
        "sun-planet 1",
        "sun-planet 2",
        "sun-planet 3",
        "planet 1-ring",
    ]
    assert all(0.0 <= m["phase_mesh_cycles"] < 1.0 for m in r.mesh_phases)
    # z_s/N = 24/3 = 8: the sun meshes are in phase.
    assert [m["phase_mesh_cycles"] for m in r.mesh_phases[:3]] == [0.0, 0.0, 0.0]
    # 3(N + 3) = 18 modes in all, every one typed.
    assert sum(m["multiplicity"] for m in r.modes) == 18
    assert {m["type"] for m in r.modes} == {"rotational", "translational"}
    # Fixed sun, e_1 = 15 µm: K_γ = 1 + k_eq 2e cos α/(N F̄) (docs/model.md §26.3).
    ks, kr = p["k_sun_planet_mean_n_per_m"], p["k_planet_ring_mean_n_per_m"]
    k_eq = ks * kr / (ks + kr)
    f_bar = 300.0 / (3 * 0.024 * math.cos(math.radians(20.0)))
    want = 1.0 + k_eq * 2 * 15e-6 * math.cos(math.radians(20.0)) / (3 * f_bar)
    assert r.load_sharing_factor == pytest.approx(want, rel=1e-9)
    net = r.to_pandas("net_excitation")
    assert list(net.columns[:4]) == ["member", "direction", "mesh_order", "amplitude"]
    assert set(net["member"]) == {"sun", "ring", "carrier"}
    assert set(net["direction"]) == {"torque", "x", "y"}
    assert len(r.to_pandas("planet_loads")) == 3


def test_the_same_numbers_as_the_cli(tmp_path, cli):
    out = tmp_path / "out"
    subprocess.run(
        [str(cli), "run", str(EXAMPLE), "-o", str(out), "--no-plots", "-q"],
        check=True,
    )
    cli = json.loads((out / "summary.json").read_text())
    py = gearmesh.planetary(EXAMPLE.read_text()).summary
    assert py["planetary"]["load_sharing_factor"] == cli["planetary"]["load_sharing_factor"]
    assert py["planetary"]["modes"] == cli["planetary"]["modes"]


def test_a_bad_set_raises_with_every_problem():
    text = EXAMPLE.read_text().replace("planets = 3", "planets = 7").replace(
        'fixed = "ring"', 'fixed = "case"'
    )
    with pytest.raises(ValueError) as e:
        gearmesh.planetary(text)
    assert "planetary.fixed" in str(e.value)
    assert "(24 + 96)/7" in str(e.value)


def test_a_sets_dynamics_match_the_cli_and_balance_the_sun_torque(tmp_path, cli):
    # The run-up example at three speeds: Python's tables are the CLI's files, and the mean
    # sun-planet forces add up to the sun torque over its base radius (equilibrium of the time
    # averages over a steady record; 1e-6 as the steady tolerance; docs/model.md §26.6).
    text = (REPO / "examples" / "planetary_runup.toml").read_text()
    start = text.index("speed_rpm = [")
    end = text.index("]", start) + 1
    text = text[:start] + "speed_rpm = [1500.0, 3000.0, 4500.0]" + text[end:]
    path = tmp_path / "set.toml"
    path.write_text(text)
    r = gearmesh.planetary(path)
    d = r.dynamics
    assert d["speeds_rpm"] == [1500.0, 3000.0, 4500.0]
    assert d["unsteady_speeds_rpm"] == []
    table = r.to_pandas("dynamic_meshes")
    at = table[table["speed_rpm"] == 3000.0]
    sun = at[at["mesh"].str.startswith("sun-planet")]
    r_bs = 0.024 * math.cos(math.radians(20.0))
    assert sun["mean_force_n"].sum() == pytest.approx(300.0 / r_bs, rel=1e-6)
    assert d["dynamic_factor_max"] == pytest.approx(r.to_pandas("dynamics")["dynamic_factor"].max())
    spectra = r.to_pandas("dynamic_spectra")
    assert set(spectra["member"]) == {"sun", "ring", "carrier"}
    assert set(spectra[spectra["member"] == "ring"]["direction"]) == {"x", "y", "torque"}
    out = tmp_path / "out"
    subprocess.run(
        [str(cli), "run", str(path), "-o", str(out), "--no-plots", "-q"],
        check=True,
    )
    cli = json.loads((out / "summary.json").read_text())["planetary"]["dynamics"]
    assert cli == d
    assert (out / "planetary_dynamic_spectra.csv").exists()
    # Without [dynamics] the dynamics tables are absent.
    assert gearmesh.planetary(EXAMPLE).dynamics is None
