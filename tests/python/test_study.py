"""The reference study from Python: same files as the CLI, committed tables current, scipy oracle."""

from __future__ import annotations

import csv
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest
from scipy import ndimage

import envsim

REPO = Path(__file__).resolve().parents[2]
COMMITTED = REPO / "docs" / "study"


def envsim_bin() -> str:
    """The CLI binary: $ENVSIM_BIN, else target/release/envsim of this repo (fails clearly if absent)."""
    path = os.environ.get("ENVSIM_BIN") or str(REPO / "target" / "release" / "envsim")
    if not Path(path).is_file():
        pytest.fail(f"envsim binary not found at {path}: build it (cargo build --release) or set ENVSIM_BIN")
    return path


def run_cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([envsim_bin(), *args], capture_output=True, text=True, timeout=600)


def all_files(d: Path) -> dict[str, bytes]:
    return {str(p.relative_to(d)): p.read_bytes() for p in sorted(d.rglob("*")) if p.is_file()}


def read_csv(path: Path) -> list[dict[str, str]]:
    with path.open(newline="") as f:
        return list(csv.DictReader(f))


@pytest.mark.parametrize(
    ("py_opts", "cli_opts"),
    [
        ({}, []),
        (
            {"speed": 15.0, "classes": ["B", "D"], "seeds": [1, 2], "cam": "tno", "params": "quarter-car",
             "integrator": "implicit"},
            ["--speed", "15", "--classes", "B,D", "--seeds", "1,2", "--cam", "tno", "--preset", "quarter-car",
             "--integrator", "implicit"],
        ),
        (
            {"tir": str(REPO / "examples" / "data" / "tno_205_60r15.tir"), "threads": 1},
            ["--tir", str(REPO / "examples" / "data" / "tno_205_60r15.tir"), "--threads", "2"],
        ),
    ],
)
def test_python_writes_the_same_files_as_the_cli(tmp_path: Path, py_opts: dict, cli_opts: list[str]) -> None:
    py_dir, cli_dir = tmp_path / "py", tmp_path / "cli"
    written = envsim.study(py_dir, reduced=True, **py_opts)
    assert (py_dir / "report.md").is_file()
    assert sorted(Path(p).relative_to(py_dir).as_posix() for p in written) == sorted(all_files(py_dir))
    proc = run_cli("study", "--out", str(cli_dir), "--reduced", *cli_opts)
    assert proc.returncode == 0, proc.stderr
    py_files, cli_files = all_files(py_dir), all_files(cli_dir)
    assert py_files.keys() == cli_files.keys()
    for name in py_files:
        assert py_files[name] == cli_files[name], name
    assert any(name.endswith(".svg") for name in py_files)


def test_committed_tables_match(tmp_path: Path) -> None:
    """CI check: docs/study holds exactly the tables that `envsim study` (defaults) writes now."""
    proc = run_cli("study", "--out", str(tmp_path))
    assert proc.returncode == 0, proc.stderr
    committed = sorted(COMMITTED.glob("*.csv"))
    assert committed, f"no committed tables in {COMMITTED}"
    fresh = sorted(p.name for p in tmp_path.glob("*.csv"))
    assert [p.name for p in committed] == fresh
    for path in committed:
        assert path.read_text() == (tmp_path / path.name).read_text(), (
            f"{path.relative_to(REPO)} is stale: rerun `make study` (envsim study --out docs/study) and commit"
        )


def test_rwf_attenuation_matches_scipy_grey_dilation(tmp_path: Path) -> None:
    """attenuation.csv's RWF rows against scipy.ndimage.grey_dilation on the same sine road."""
    envsim.study(tmp_path, reduced=True)
    rows = [r for r in read_csv(tmp_path / "attenuation.csv") if r["model"] == "rwf"]
    assert rows
    dx, r0, margin = 0.001, 0.3135, 1.0  # verify_dx, R0, the ignored end margin
    half = int(np.floor(r0 / dx + 1e-9))
    xj = np.arange(-half, half + 1) * dx
    structure = np.sqrt(np.maximum(r0**2 - xj**2, 0.0))
    for row in rows[:: max(1, len(rows) // 6)]:
        a, lam = float(row["amplitude_m"]), float(row["wavelength_m"])
        n = int(round((max(4 * lam, 4.0) + 2 * margin) / dx)) + 1
        z = a * np.sin(2 * np.pi / lam * np.arange(n) * dx)
        w = ndimage.grey_dilation(z, structure=structure, footprint=np.ones_like(structure),
                                  mode="constant", cval=-np.inf) - r0
        m = int(round(margin / dx))
        inner = w[m : n - m]
        expected = (inner.max() - inner.min()) / (2 * a)
        assert float(row["attenuation"]) == pytest.approx(expected, rel=1e-5), (a, lam)


def test_tables_are_consistent(tmp_path: Path) -> None:
    envsim.study(tmp_path, reduced=True)
    force = read_csv(tmp_path / "iso_force.csv")
    diffs = {r["class"]: r for r in read_csv(tmp_path / "dec_vs_rwf.csv")}
    for cls, d in diffs.items():
        dec = next(r for r in force if r["class"] == cls and r["model"] == "dec")
        rwf = next(r for r in force if r["class"] == cls and r["model"] == "rwf")
        for col in ["fz_rms_dyn_n", "mode_hz", "band_60_100_n"]:
            expect = 100 * (float(dec[col]) - float(rwf[col])) / float(rwf[col])
            key = {"fz_rms_dyn_n": "fz_rms_dyn_diff_pct", "mode_hz": "mode_freq_diff_pct",
                   "band_60_100_n": "band_60_100_diff_pct"}[col]
            # both inputs carry 6 significant digits: ~1e-5 relative each, so ~2e-3 percentage points
            assert float(d[key]) == pytest.approx(expect, rel=1e-4, abs=2e-3)
    for r in force:
        assert float(r["fz_min_n"]) >= 0.0  # the tyre never pulls
        assert float(r["liftoff_s"]) >= 0.0
        assert float(r["fz_rms_dyn_n"]) > 0.0


def test_bad_options_raise(tmp_path: Path) -> None:
    with pytest.raises(envsim.EnvsimError, match="class"):
        envsim.study(tmp_path, classes="B,X")
    with pytest.raises(envsim.EnvsimError, match="seeds"):
        envsim.study(tmp_path, classes="B,D,F", seeds=[1, 2])
    with pytest.raises(envsim.EnvsimError):
        envsim.study(tmp_path, params="no-such-preset")
    with pytest.raises(envsim.EnvsimError, match="speed"):
        envsim.study(tmp_path, speed=-3.0)
    with pytest.raises(ValueError):  # EnvsimError is a ValueError
        envsim.study(tmp_path, cam="round")
    with pytest.raises(envsim.EnvsimError, match="threads"):
        envsim.study(tmp_path, threads=0)
    with pytest.raises(FileNotFoundError, match="no-such.tir"):
        envsim.study(tmp_path, reduced=True, tir=tmp_path / "no-such.tir")
    proc = run_cli("study", "--out", str(tmp_path), "--classes", "Q")
    assert proc.returncode == 2 and "class" in proc.stderr
    proc = run_cli("study", "--out", str(tmp_path), "--speed=-1")
    assert proc.returncode == 2 and "speed" in proc.stderr
