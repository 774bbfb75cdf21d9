"""The README's Python example and the plotting example run as written."""

import re
import runpy

import pytest

import gearmesh

from conftest import REPO


def test_readme_python_example_runs(tmp_path, monkeypatch):
    pytest.importorskip("pandas")  # the example calls to_pandas()
    # The example saves a result folder and reads examples/: run it in a scratch folder that
    # sees the repository's examples, so it never writes into the repository.
    (tmp_path / "examples").symlink_to(REPO / "examples")
    monkeypatch.chdir(tmp_path)
    text = (REPO / "README.md").read_text(encoding="utf-8")
    blocks = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    assert blocks, "README.md has no python example"
    scope = {}
    exec(compile(blocks[0], "README.md", "exec"), scope)
    assert scope["res"].k_mesh.shape == (360,)
    assert scope["stats"]["lste_pp_um"].shape == (4,)
    # Tip relief lowers the mean mesh stiffness at the same torque (the relieved flank takes load
    # later, so the pair spends longer in single contact).
    relieved = scope["pair"].solve().summary
    bare = scope["bare"].summary
    assert relieved["k_mesh_mean_n_per_m"] < bare["k_mesh_mean_n_per_m"]
    assert relieved["multi_contact_fraction"] < bare["multi_contact_fraction"]
    assert len(scope["df"]) == 360
    assert (tmp_path / "out" / "mesh.parquet").is_file()
    assert isinstance(scope["study"], gearmesh.StudyResult) and len(scope["study"]) == 4
    assert isinstance(scope["tol"], gearmesh.ToleranceResult)
    assert isinstance(scope["unit"], gearmesh.UnitResult) and len(scope["unit"]) == 2


def test_plot_example_writes_a_png(tmp_path):
    pytest.importorskip("matplotlib")
    module = runpy.run_path(str(REPO / "bindings" / "python" / "examples" / "plot_default.py"))
    out = tmp_path / "mesh.png"
    res = module["main"](str(out))
    assert out.stat().st_size > 10_000
    assert res.summary["positions"] == 360


def test_readme_dask_example_is_a_script_with_a_main_guard():
    # Regression (issue 28): the Dask snippet failed as a script (Dask's worker processes import
    # the main module, which then started a client of its own). It must compile, define main()
    # and start nothing when imported.
    text = (REPO / "README.md").read_text(encoding="utf-8")
    block = next(b for b in re.findall(r"```python\n(.*?)```", text, flags=re.S) if "dask" in b)
    assert 'if __name__ == "__main__":' in block
    scope = {"__name__": "imported_by_a_worker"}
    exec(compile(block, "README.md", "exec"), scope)   # imports only; no client is started
    assert callable(scope["main"])
