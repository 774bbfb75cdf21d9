"""Shared fixtures: the `gearmesh` CLI binary (to compare against) and a non-trivial input."""

import os
import shutil
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[3]

# A case that exercises every deviation kind the binding passes through, linear contact and two
# cycles, kept small (2 × 90 positions) so the CLI comparison is quick.
DEVIATED_TOML = """\
[pair]
module_mm = 2.0
pressure_angle_deg = 20.0
face_width_mm = 15.0

[pinion]
teeth = 25
bore_radius_mm = 10.0
profile_shift = 0.1

[pinion.tip_relief]
amplitude_um = 8.0
length_mm = 0.9
shape = "parabolic"

[gear]
teeth = 37
bore_radius_mm = 15.0

[gear.tip_relief]
amplitude_um = 5.0
length_mm = 0.6
length_measure = "line_of_action"

[profile_error]
harmonics = [{ order = 1, amplitude_um = 1.5, phase_rad = 0.3 }, { order = 3, amplitude_um = 0.4 }]

[load]
torque_nm = 120.0

[model]
contact = "linear"

[sweep]
positions_per_cycle = 90
cycles = 2
"""


def _cli_path() -> Path:
    env = os.environ.get("GEARMESH_CLI")
    if env:
        return Path(env)
    return REPO / "target" / "release" / "gearmesh"


@pytest.fixture(scope="session")
def cli() -> Path:
    """The release CLI (built here when missing and cargo is available; .ci/run builds it)."""
    path = _cli_path()
    if not path.exists():
        if shutil.which("cargo") is None:
            pytest.skip("the gearmesh CLI is not built and cargo is not available")
        subprocess.run(
            ["cargo", "build", "--release", "-p", "gearmesh-cli"], cwd=REPO, check=True
        )
    return path


@pytest.fixture(scope="session")
def deviated_file(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("cfg") / "deviated.toml"
    path.write_text(DEVIATED_TOML, encoding="utf-8")
    return path


def pytest_configure(config):
    # The deviated case is outside the fillet/coupling fits on purpose (its warnings are tested
    # in test_errors.py); keep them out of the report elsewhere.
    config.addinivalue_line("filterwarnings", "ignore::gearmesh.GearmeshWarning")
