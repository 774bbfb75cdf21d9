"""Python at parity with the CLI: the same tables (units in the column names), exports,
studies, warnings and output folder as `gearmesh run`, pickling, and run_many (serial,
threads and a Dask LocalCluster) equal to single runs in input order."""

import json
import pickle
import subprocess
import warnings
from pathlib import Path

import numpy as np
import pytest

import gearmesh

from conftest import DEVIATED_TOML

pd = pytest.importorskip("pandas")

SMALL = gearmesh.default_config()
SMALL["sweep"]["positions_per_cycle"] = 48


def cli_run(cli: Path, config_text: str, out: Path, *extra: str) -> Path:
    cfg = out.parent / (out.name + ".toml")
    cfg.write_text(config_text, encoding="utf-8")
    subprocess.run([str(cli), "run", str(cfg), "--quiet", "--no-plots", "--out", str(out), *extra], check=True)
    return out


def test_tables_and_exports_equal_the_cli(cli, tmp_path):
    res = gearmesh.run(DEVIATED_TOML)
    out = cli_run(cli, DEVIATED_TOML, tmp_path / "cli", "--export", "fourier:7", "--export", "table")
    # mesh.csv and components.csv: the same columns and numbers (shortest round-trip text).
    # Indexed by angle (components: by angle, pair and slice), as the CLI's first columns.
    for frame, name, index in [
        (res.to_pandas(), "mesh.csv", ["angle_deg"]),
        (res.components, "components.csv", ["angle_deg", "pair", "slice"]),
    ]:
        expected = pd.read_csv(out / name).set_index(index)
        assert list(frame.index.names) == index, name
        assert list(frame.columns) == list(expected.columns), name
        pd.testing.assert_frame_equal(frame, expected, check_dtype=False, rtol=0, atol=0)
    table = res.table()
    pd.testing.assert_frame_equal(table, pd.read_csv(out / "table.csv"), check_dtype=False, rtol=0, atol=0)
    assert {"torque_nm", "mesh_force_n"} <= set(table.columns)
    f = res.fourier(7)
    cli_f = json.loads((out / "fourier.json").read_text(encoding="utf-8"))["variants"][0]
    # The same samples through the same FFT code; the extension and the CLI are separate
    # builds, so the series may differ in the last bit (1e-12 relative of the largest term).
    for k in ("k_mesh_n_per_m", "nste_um", "lste_um"):
        scale = max(abs(h["amplitude"]) for h in cli_f[k]["harmonics"]) + abs(cli_f[k]["mean"])
        assert f[k]["mean"] == pytest.approx(cli_f[k]["mean"], abs=1e-12 * scale), k
        for a, b in zip(f[k]["harmonics"], cli_f[k]["harmonics"]):
            assert a["h"] == b["h"] and a["order_pinion"] == b["order_pinion"]
            for c in ("cos", "sin", "amplitude"):
                assert a[c] == pytest.approx(b[c], abs=1e-12 * scale), (k, c)
    for k in ("torque_nm", "mesh_force_n", "samples"):
        assert f[k] == cli_f[k], k
    assert f["torque_nm"] == 120.0
    with pytest.raises(ValueError, match="fourier"):
        res.fourier(10_000)


def test_warnings_are_every_warning_the_cli_prints(cli, tmp_path):
    # A centre distance above the zero-backlash one: the backlash warning is a run warning.
    cfg = DEVIATED_TOML.replace("face_width_mm = 15.0", "face_width_mm = 15.0\ncenter_distance_mm = 62.3")
    res = gearmesh.run(cfg)
    cfg_file = tmp_path / "c.toml"
    cfg_file.write_text(cfg, encoding="utf-8")
    p = subprocess.run([str(cli), "run", str(cfg_file), "--no-plots", "--out", str(tmp_path / "o")],
                       capture_output=True, text=True, check=True)
    printed = [l[len("warning: "):] for l in p.stderr.splitlines() if l.startswith("warning: ")]
    assert printed and res.warnings == printed
    assert any("backlash" in w for w in res.warnings)


def test_save_writes_the_cli_folder_in_either_format(cli, tmp_path):
    res = gearmesh.run(SMALL)
    files = res.save(tmp_path / "csv")
    assert "mesh.csv" in files and "components.csv" in files and "summary.json" in files
    lean = res.save(tmp_path / "pq", format="parquet", components=False)
    assert "mesh.parquet" in lean and "components.parquet" not in lean
    mesh = pd.read_csv(tmp_path / "csv" / "mesh.csv").set_index("angle_deg")
    pd.testing.assert_frame_equal(res.to_pandas(), mesh, check_dtype=False, rtol=0, atol=0)
    with pytest.raises(ValueError, match="format"):
        res.save(tmp_path / "x", format="xlsx")


def test_a_study_file_returns_the_study(cli, tmp_path):
    text = DEVIATED_TOML + '\n[study]\nkey = "load.torque_nm"\nvalues = [60, 120]\n'
    st = gearmesh.run(text)
    assert isinstance(st, gearmesh.StudyResult)
    assert st.key == "load.torque_nm" and st.values == ["60", "120"] and len(st) == 2
    single = gearmesh.run(DEVIATED_TOML)
    np.testing.assert_array_equal(st.variants[1].k_mesh, single.k_mesh)
    assert st.variants[0].summary["torque_nm"] == 60.0
    out = cli_run(cli, text, tmp_path / "study")
    pd.testing.assert_frame_equal(st.summary, pd.read_csv(out / "study_summary.csv"))


def test_a_tolerance_file_returns_the_samples(cli, tmp_path):
    text = DEVIATED_TOML + (
        "\n[tolerance]\nsamples = 12\nseed = 5\nvary = [\n"
        '  { parameter = "pinion.tip_relief.amplitude_um", distribution = "uniform", low = 6.0, high = 10.0 },\n]\n'
    )
    t = gearmesh.run(text)
    assert isinstance(t, gearmesh.ToleranceResult)
    out = cli_run(cli, text, tmp_path / "tol")
    pd.testing.assert_frame_equal(t.samples, pd.read_csv(out / "tolerance.csv"))
    cli_summary = json.loads((out / "tolerance_summary.json").read_text(encoding="utf-8"))
    assert t.summary["lste_pp_um"] == cli_summary["lste_pp_um"]
    assert list(t.samples.columns)[:2] == ["sample", "pinion.tip_relief.amplitude_um"]


def test_results_pickle_and_keep_working():
    res = gearmesh.run(SMALL)
    back = pickle.loads(pickle.dumps(res))
    np.testing.assert_array_equal(back.lste, res.lste)
    assert back.summary == res.summary and back.warnings == res.warnings
    pd.testing.assert_frame_equal(back.to_pandas(), res.to_pandas())


def _designs():
    out = []
    for i, torque in enumerate([20.0, 40.0, 80.0, 160.0, 30.0]):
        cfg = gearmesh.default_config()
        cfg["sweep"]["positions_per_cycle"] = 36 + 4 * i
        cfg["load"]["torque_nm"] = torque
        out.append(cfg)
    return out


def _same(a, b):
    np.testing.assert_array_equal(a.k_mesh, b.k_mesh)
    np.testing.assert_array_equal(a.lste, b.lste)
    assert a.summary == b.summary


def test_run_many_is_serial_runs_in_order():
    designs = _designs()
    serial = [gearmesh.run(c) for c in designs]
    for got, want in zip(gearmesh.run_many(designs), serial):
        _same(got, want)
    assert gearmesh.run_many([]) == []


def test_run_many_on_a_dask_local_cluster():
    distributed = pytest.importorskip("distributed")
    designs = _designs()
    serial = [gearmesh.run(c) for c in designs]
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, distributed.Client(cluster) as client:
        got = gearmesh.run_many(designs, client=client)
    assert len(got) == len(serial)
    for g, w in zip(got, serial):
        _same(g, w)


def test_run_many_keeps_every_result_and_names_the_failures():
    # Regression (issue 22): one invalid design among many raised and threw the others away,
    # without saying which design failed.
    designs = _designs()
    designs[2]["pinion"]["teeth"] = 40.5
    designs[0]["load"]["torque_nm"] = -1.0
    with pytest.warns(RuntimeWarning, match="2 of 5 designs failed"):
        got = gearmesh.run_many(designs)
    assert len(got) == len(designs)
    assert [f.index for f in got.failures] == [0, 2]
    assert isinstance(got[2], gearmesh.DesignFailure) and not got[2]
    assert isinstance(got[2].error, ValueError)
    assert "pinion.teeth: expected an integer, got 40.5" in got[2].message
    assert "load.torque_nm" in got[0].message
    for i in (1, 3, 4):
        _same(got[i], gearmesh.run(designs[i]))
    assert len(got.results) == 3
    assert "design 2: ValueError: " in got.summary()
    # The option to raise: the first failure by index, named.
    with pytest.raises(ValueError, match=r"(?s)design 0 of 5: .*load\.torque_nm"):
        gearmesh.run_many(designs, on_error="raise")
    with pytest.raises(ValueError, match="on_error"):
        gearmesh.run_many(designs, on_error="ignore")


def test_run_many_keeps_results_on_a_dask_cluster_too():
    distributed = pytest.importorskip("distributed")
    designs = _designs()
    designs[1]["pinion"]["teeth"] = 40.5
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False,
                                  dashboard_address=None) as cluster, distributed.Client(cluster) as client:
        with pytest.warns(RuntimeWarning, match="1 of 5 designs failed"):
            got = gearmesh.run_many(designs, client=client)
    assert [f.index for f in got.failures] == [1]
    assert "pinion.teeth" in got[1].message
    assert len(got.results) == 4

def _warned_designs(deviated_file, n):
    """`n` copies of the deviated case (outside the fillet-foundation fit on purpose)."""
    text = deviated_file.read_text(encoding="utf-8")
    return [text] * n


def test_warnings_carry_their_codes_and_a_batch_warns_once_per_warning(deviated_file):
    # Regression (issue 28): warnings were bare strings, and a batch repeated the same fit-range
    # warning once per design. Each warning is now a str with the code of summary.json, and a
    # batch of 4 raises each distinct warning once, counted ("4 designs of 4").
    res = gearmesh.run(deviated_file)
    codes = [w["code"] for w in res.summary["warnings"]]
    assert [w.code for w in res.warnings] == codes and codes
    assert all(isinstance(w, gearmesh.RunWarning) and isinstance(w, str) for w in res.warnings)
    assert pickle.loads(pickle.dumps(res)).warnings[0].code == codes[0]
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        batch = gearmesh.run_many(_warned_designs(deviated_file, 4))
    mine = [c for c in caught if issubclass(c.category, gearmesh.GearmeshWarning)]
    assert len(mine) == len(set(zip(codes, res.warnings))), [str(c.message) for c in mine]
    assert all("(4 designs) of 4" in str(c.message) for c in mine)
    assert all(f"[{w.code}]" in str(c.message) for w, c in zip(batch.warnings, mine))
    assert [w.count for w in batch.warnings] == [4] * len(batch.warnings)
    assert batch.warnings[0].designs == [0, 1, 2, 3]


def test_a_dask_batch_raises_its_warnings_on_the_client(deviated_file):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, distributed.Client(cluster) as client:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            batch = gearmesh.run_many(_warned_designs(deviated_file, 3), client=client)
    mine = [c for c in caught if issubclass(c.category, gearmesh.GearmeshWarning)]
    assert mine and all("(3 designs) of 3" in str(c.message) for c in mine)
    assert batch.warnings[0].code == batch[0].warnings[0].code
