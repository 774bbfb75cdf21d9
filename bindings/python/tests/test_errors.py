"""Error mapping: bad input → ValueError naming the key; unreadable file → FileNotFoundError."""

from pathlib import Path

import pytest

import gearmesh


def test_out_of_range_value_names_key_value_and_range():
    cfg = gearmesh.default_config()
    cfg["pinion"]["teeth"] = 3
    with pytest.raises(ValueError) as info:
        gearmesh.run(cfg)
    msg = str(info.value)
    assert msg.startswith("invalid input (1 problem):")
    assert "pinion.teeth = 3: must be an integer in [6, 10000]" in msg
    # Dict inputs carry no line/column (they would point into generated text).
    assert "line " not in msg


def test_every_problem_reported_at_once():
    cfg = gearmesh.default_config()
    cfg["pair"]["module_mm"] = -1.0
    cfg["gear"]["poisson_ratio"] = 0.7
    with pytest.raises(ValueError) as info:
        gearmesh.GearPair(cfg)
    msg = str(info.value)
    assert "invalid input (2 problems)" in msg
    assert "pair.module_mm = -1" in msg and "gear.poisson_ratio = 0.7" in msg


def test_unknown_key_suggests_the_nearest():
    cfg = gearmesh.default_config()
    cfg["pinion"]["bore_radius"] = 6.0
    with pytest.raises(ValueError, match=r"pinion\.bore_radius: unknown key \(did you mean `pinion\.bore_radius_mm`\?\)"):
        gearmesh.run(cfg)


def test_toml_syntax_error_has_location():
    with pytest.raises(ValueError, match=r"line 2, column \d+"):
        gearmesh.run("[pair]\nmodule_mm = = 1\n")


def test_wrong_type_in_dict():
    cfg = gearmesh.default_config()
    cfg["pinion"]["teeth"] = "forty"
    with pytest.raises(ValueError, match=r"pinion\.teeth: expected an integer, got \"forty\""):
        gearmesh.run(cfg)
    cfg["pinion"]["teeth"] = object()
    with pytest.raises(ValueError, match=r"pinion\.teeth"):
        gearmesh.run(cfg)
    with pytest.raises(ValueError, match="config"):
        gearmesh.run(42)


def test_missing_file(tmp_path):
    with pytest.raises(FileNotFoundError, match="cannot read input file"):
        gearmesh.run(tmp_path / "absent.toml")
    with pytest.raises(FileNotFoundError):
        gearmesh.run(str(tmp_path / "absent.toml"))


def test_bad_torque_and_deviations_in_the_warm_path():
    pair = gearmesh.GearPair()
    with pytest.raises(ValueError, match=r"load\.torque_nm = -5: must be a finite number in \[0\.000001, 1000000000\] N·m"):
        pair.solve(torque_nm=-5.0)
    with pytest.raises(ValueError, match=r"load\.torque_nm = NaN|load\.torque_nm = nan"):
        pair.sweep_torque([10.0, float("nan")])
    with pytest.raises(ValueError, match=r"pinion\.tip_relief\.amplitude_um = -1"):
        pair.solve(deviations={"pinion": {"tip_relief": {"amplitude_um": -1.0, "length_mm": 0.5}}})
    with pytest.raises(ValueError, match=r"gear\.tip_relief\.lenght_mm: unknown key"):
        pair.solve(deviations={"gear": {"tip_relief": {"amplitude_um": 5.0, "lenght_mm": 0.5}}})
    with pytest.raises(ValueError, match=r"deviations\.pinion\.teeth: not a deviation key"):
        pair.solve(deviations={"pinion": {"teeth": 30}})
    with pytest.raises(ValueError, match=r"deviations\.load: not a deviation key"):
        pair.solve(deviations={"load": {"torque_nm": 3.0}})
    # The pair is unchanged by a rejected call.
    assert pair.solve().summary == gearmesh.run().summary


def test_type_error_in_dict_names_the_key():
    cfg = gearmesh.default_config()
    cfg["gear"]["youngs_modulus_mpa"] = "steel"
    with pytest.raises(ValueError) as info:
        gearmesh.run(cfg)
    assert "gear.youngs_modulus_mpa: expected a number, got \"steel\"" in str(info.value)


def test_fit_range_warning_is_a_python_warning(deviated_file):
    with pytest.warns(gearmesh.GearmeshWarning, match="outside the fillet-foundation fit"):
        pair = gearmesh.GearPair(deviated_file)
    res = pair.solve()
    assert any("fillet-foundation fit" in w for w in res.warnings)
    assert res.warnings == [w["message"] for w in res.summary["warnings"]]


def test_engine_failures_map_to_runtime_error():
    # No valid input makes the solver fail, so a real engine failure (zero transmitted force,
    # refused by the solver) is produced by a private hook and goes through errors.rs.
    from gearmesh import _gearmesh

    with pytest.raises(RuntimeError) as info:
        _gearmesh._raise_engine_error("solve")
    # Position 7 of 360 over the 9° mesh cycle: 7 · 9°/360 = 0.175°.
    assert str(info.value) == (
        "solving the mesh: position 7 (pinion angle 0.175000°): invalid equilibrium problem: "
        "transmitted force must be positive"
    )
    with pytest.raises(ValueError) as info:
        _gearmesh._raise_engine_error("input")
    assert str(info.value) == (
        "invalid input (1 problem):\n  - load.torque_nm = -1: must be a finite number in [0.000001, 1000000000] N·m"
    )


def test_self_referential_and_deeply_nested_configs_are_value_errors():
    # Formerly a segfault (unbounded recursion in the conversion).
    cfg = gearmesh.default_config()
    cfg["pinion"]["loop"] = cfg
    with pytest.raises(ValueError, match=r"pinion\.loop: the config refers to itself"):
        gearmesh.run(cfg)
    lst = []
    lst.append(lst)
    cfg = gearmesh.default_config()
    cfg["profile_error"] = {"harmonics": lst}
    with pytest.raises(ValueError, match="refers to itself"):
        gearmesh.run(cfg)
    deep = {}
    node = deep
    for _ in range(20_000):
        node["x"] = {}
        node = node["x"]
    cfg = gearmesh.default_config()
    cfg["study"] = deep
    with pytest.raises(ValueError, match=r"nested more than 32 levels deep"):
        gearmesh.run(cfg)
    deep_list = [1.0]
    for _ in range(20_000):
        deep_list = [deep_list]
    with pytest.raises(ValueError, match=r"nested more than 32 levels deep"):
        gearmesh.run({"pair": {"module_mm": deep_list}})
    # The same dict used twice side by side is not a self-reference.
    shared = {"amplitude_um": 10.0, "length_mm": 0.3}
    cfg = gearmesh.default_config()
    cfg["pinion"]["tip_relief"] = shared
    cfg["gear"]["tip_relief"] = shared
    assert gearmesh.run(cfg).k_mesh.size > 0


def test_a_table_given_as_a_list_says_expected_a_table():
    cfg = gearmesh.default_config()
    cfg["pinion"] = [1, 2]
    with pytest.raises(ValueError) as info:
        gearmesh.run(cfg)
    msg = str(info.value)
    assert "pinion = [1, 2]: expected a table ([pinion] with keys such as teeth" in msg, msg
    assert "did you mean" not in msg


def test_impossible_designs_are_refused_not_returned():
    # z = 400 on a 6 mm bore (K ≈ 1e7 N/m, 33× below ISO 6336-1): refused by the guards.
    cfg = gearmesh.default_config()
    cfg["gear"]["teeth"] = 400
    with pytest.raises(ValueError, match=r"0\.030 × ISO 6336-1 method B"):
        gearmesh.run(cfg)
    # A profile deviation of 1e20 µm (formerly K = inf in every row).
    cfg = gearmesh.default_config()
    cfg["profile_error"] = {"harmonics": [{"order": 2, "amplitude_um": 600.0, "phase_rad": 0.0}]}
    with pytest.raises(ValueError, match=r"at most 0\.5·m"):
        gearmesh.run(cfg)
    # Every accepted run returns finite arrays.
    import numpy as np

    r = gearmesh.run(gearmesh.default_config())
    for a in (r.k_mesh, r.nste, r.lste, r.force, r.lsr):
        assert np.isfinite(a).all()


def test_shared_lists_cannot_expand_without_bound():
    # Regression (issue 22): 21 levels of a list shared twice took 5.4 s and 2.3 GB (2^21 leaves),
    # 22 levels aborted the interpreter. Now refused after at most two million values.
    node = [1.0]
    for _ in range(24):
        node = [node, node]
    cfg = gearmesh.default_config()
    cfg["profile_error"] = {"harmonics": node}
    with pytest.raises(ValueError, match="more than 2000000 values"):
        gearmesh.run(cfg)


def test_a_dict_key_with_a_dot_is_refused_not_dropped():
    # Regression (issue 22): cfg["load.torque_nm"] ran at the default 40 N·m without a word.
    cfg = gearmesh.default_config()
    cfg["load.torque_nm"] = 400.0
    with pytest.raises(ValueError, match="name contains a dot"):
        gearmesh.run(cfg)
    cfg = gearmesh.default_config()
    cfg["pinion"]["tip_relief.amplitude_um"] = 10.0
    with pytest.raises(ValueError, match=r"pinion\.tip_relief\.amplitude_um"):
        gearmesh.run(cfg)
