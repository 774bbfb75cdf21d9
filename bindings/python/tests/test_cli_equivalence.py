"""The Python results equal the CLI's for the same input.

mesh.csv is written with 10 significant digits (gearmesh-cli export::num), so arrays are
compared at rtol 1e-9 (the rounding is at most 5e-10 relative). summary.json is written by
serde_json with round-trip float formatting, so the summary dict must equal it exactly.
"""

import csv
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import gearmesh

from conftest import DEVIATED_TOML


def run_cli(cli: Path, out: Path, config: Path = None):
    args = [str(cli), "run", "--quiet", "--out", str(out)]
    if config is not None:
        args.insert(2, str(config))
    subprocess.run(args, check=True)
    with open(out / "mesh.csv", newline="", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    with open(out / "summary.json", encoding="utf-8") as f:
        summary = json.load(f)
    return rows, summary


def column(rows, name, scale=1.0):
    return np.array([float(r[name]) * scale if r[name] != "" else 0.0 for r in rows])


def assert_same_as_cli(res: gearmesh.Result, rows, summary):
    n = len(rows)
    assert res.k_mesh.shape == (n,)
    np.testing.assert_allclose(res.angle_deg, column(rows, "angle_deg"), rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(res.k_mesh, column(rows, "k_mesh_n_per_m"), rtol=1e-9, atol=0)
    np.testing.assert_allclose(res.nste, column(rows, "nste_um", 1e-6), rtol=1e-9, atol=1e-18)
    np.testing.assert_allclose(res.lste, column(rows, "lste_um", 1e-6), rtol=1e-9, atol=1e-18)
    np.testing.assert_array_equal(res.loaded_pairs, column(rows, "loaded_pairs").astype(np.int64))
    p = res.force.shape[1]
    assert f"lsr{p}" in rows[0] and f"lsr{p + 1}" not in rows[0]
    for k in range(p):
        np.testing.assert_allclose(
            res.s[:, k], column(rows, f"s{k + 1}_mm", 1e-3), rtol=1e-9, atol=1e-15
        )
        np.testing.assert_allclose(
            res.force[:, k], column(rows, f"f{k + 1}_n"), rtol=1e-9, atol=1e-9
        )
        np.testing.assert_allclose(
            res.lsr[:, k], column(rows, f"lsr{k + 1}"), rtol=1e-9, atol=1e-12
        )
    assert res.summary == summary


def test_default_case_equals_cli(cli, tmp_path):
    rows, summary = run_cli(cli, tmp_path / "out")
    res = gearmesh.run()
    assert len(rows) == 360
    assert_same_as_cli(res, rows, summary)
    # The default case through a dict is the same case.
    assert_same_as_cli(gearmesh.run(gearmesh.default_config()), rows, summary)


def test_deviated_case_equals_cli_for_every_config_form(cli, deviated_file, tmp_path):
    rows, summary = run_cli(cli, tmp_path / "out", deviated_file)
    assert len(rows) == 180
    assert summary["nste_pp_um"] > 1.0  # the deviations really are in the comparison
    for config in (deviated_file, str(deviated_file), DEVIATED_TOML):
        assert_same_as_cli(gearmesh.run(config), rows, summary)
    if sys.version_info >= (3, 11):
        import tomllib

        as_dict = tomllib.loads(DEVIATED_TOML)
        assert_same_as_cli(gearmesh.run(as_dict), rows, summary)


def test_geometry_equals_cli_summary(cli, deviated_file, tmp_path):
    _, summary = run_cli(cli, tmp_path / "out", deviated_file)
    geometry = gearmesh.GearPair(deviated_file).geometry()
    assert geometry == summary["geometry"]
    # Independent check: centre distance of a shifted pair, a = m (z1 + z2)/2 · cos α0 / cos α_w.
    alpha0 = math.radians(20.0)
    alpha_w = math.radians(geometry["working_pressure_angle_deg"])
    assert geometry["center_distance_mm"] == pytest.approx(
        2.0 * (25 + 37) / 2 * math.cos(alpha0) / math.cos(alpha_w), rel=1e-12
    )


def test_bad_input_message_equals_cli_stderr(cli, tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(
        "[pair]\nmodule_mm = -1.0\nface_width_mm = 20.0\n[pinion]\nteth = 40\n",
        encoding="utf-8",
    )
    proc = subprocess.run(
        [str(cli), "run", str(bad), "--out", str(tmp_path / "o")],
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 2
    assert proc.stderr.startswith("error: ")
    with pytest.raises(ValueError) as info:
        gearmesh.run(bad)
    assert str(info.value) == proc.stderr[len("error: ") :].rstrip("\n")
    assert "pinion.teth" in str(info.value)
