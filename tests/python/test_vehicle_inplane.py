"""envsim.vehicle_simulate / vehicle_modes with in_plane=True: the CLI's numbers
to the last digit, the options reach the run, free rolling on a flat road, the
belt's in-plane modes labelled, the bad input named."""

from __future__ import annotations

import io
import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

import envsim

DATA = Path(__file__).resolve().parents[2] / "examples" / "data"
BELGIAN = DATA / "belgian_block.crg"
WHEELS = ["fl", "fr", "rl", "rr"]


def exe() -> str:
    e = os.environ.get("ENVSIM_BIN")
    if e is None:
        pytest.fail("ENVSIM_BIN is not set (make python-test sets it)")
    return e


def cli_csv(*args: str) -> dict[str, np.ndarray]:
    out = subprocess.run([exe(), *args], capture_output=True, check=True)
    a = np.genfromtxt(io.BytesIO(out.stdout), delimiter=",", names=True)
    return {n: np.asarray(a[n], dtype=float) for n in a.dtype.names}


@pytest.mark.parametrize(
    ("flags", "options"),
    [([], None), (["--slip-model", "mf", "--axle-k", "2e5"], {"slip_model": "mf", "axle_k": 2e5})],
)
def test_cli_and_python_give_the_same_numbers(flags: list[str], options: dict | None) -> None:
    cli = cli_csv("vehicle", "simulate", str(BELGIAN), "--preset", "sedan", "--speed", "10",
                  "--v", "0.2", "--in-plane", *flags)
    py = envsim.vehicle_simulate(BELGIAN, preset="sedan", speed=10.0, v=0.2, in_plane=True,
                                 in_plane_options=options)
    assert set(cli) == set(py)
    for w in WHEELS:
        assert {f"fx_{w}", f"slip_{w}", f"omega_{w}"} <= set(py)
    for k in py:
        np.testing.assert_array_equal(py[k], cli[k], err_msg=k)
    # the Belgian block loads the tyres fore-aft
    assert np.abs(py["fx_fl"]).max() > 100.0


def test_options_change_the_run_and_the_vertical_car_has_no_fx() -> None:
    base = envsim.vehicle_simulate(BELGIAN, preset="sedan", speed=10.0, in_plane=True)
    for opts in [{"slip_model": "mf"}, {"rolling_radius": "constant"},
                 {"axle_compliance": True}, {"axle_c": 900.0}]:
        other = envsim.vehicle_simulate(BELGIAN, preset="sedan", speed=10.0, in_plane=True,
                                        in_plane_options=opts)
        assert not np.array_equal(other["fx_fl"], base["fx_fl"]), opts
    vertical = envsim.vehicle_simulate(BELGIAN, preset="sedan", speed=10.0)
    assert "fx_fl" not in vertical


def test_flat_road_rolls_freely_at_the_static_loads() -> None:
    x = np.arange(0.0, 20.0, 0.01)
    z = np.zeros_like(x)
    d = envsim.vehicle_simulate((x, z, z), preset="sedan", speed=20.0, in_plane=True)
    p = envsim.vehicle_params("sedan")
    b, L = p["body"], p["body"]["a"] + p["body"]["b"]
    g = 9.81
    fz = b["mass"] * g * b["b"] / (2 * L)
    # the sprung share plus the unsprung and tyre weight below the suspension
    below = d["fz_fl"][0] - fz
    assert 0.0 < below < 1000.0
    for w in WHEELS:
        np.testing.assert_allclose(d[f"fx_{w}"], 0.0, atol=1e-9)
        assert np.ptp(d[f"omega_{w}"]) <= 1e-12 * d[f"omega_{w}"][0]
    # the spin is V / r_e, r_e a little below the 0.3135 m free radius
    r_e = 20.0 / d["omega_fl"][0]
    assert 0.29 < r_e < 0.3135


def test_modes_list_the_belt_in_plane_modes_as_the_cli() -> None:
    m = envsim.vehicle_modes(preset="sedan", in_plane=True, speed=20.0)
    for label in ["bounce", "tyre belt fore-aft front", "tyre belt wind-up rear",
                  "tyre rim spin front"]:
        assert label in m["label"], m["label"]
    out = subprocess.run(
        [exe(), "vehicle", "modes", "--preset", "sedan", "--in-plane", "--speed", "20", "--json"],
        capture_output=True, check=True, text=True).stdout
    doc = json.loads(out)
    assert [r["label"] for r in doc["modes"]] == m["label"]
    for k in ["freq_hz", "damped_freq_hz", "damping_ratio", "re", "im"]:
        np.testing.assert_array_equal([r[k] for r in doc["modes"]], m[k])
    vertical = envsim.vehicle_modes(preset="sedan", damped=True)
    assert len(m["label"]) == len(vertical["label"]) + 12


def test_bad_input_is_named() -> None:
    with pytest.raises(envsim.EnvsimError, match="in_plane_options needs in_plane=True"):
        envsim.vehicle_simulate(BELGIAN, preset="sedan", speed=10.0,
                                in_plane_options={"slip_model": "mf"})
    with pytest.raises(envsim.EnvsimError, match=r"in_plane_options\[\"quarter_car\"\]"):
        envsim.vehicle_simulate(BELGIAN, preset="sedan", speed=10.0, in_plane=True,
                                in_plane_options={"quarter_car": True})
    x = np.arange(0.0, 10.0, 0.01)
    z = np.zeros_like(x)
    zr = z.copy()
    zr[400] = np.nan
    with pytest.raises(envsim.EnvsimError, match="400"):
        envsim.vehicle_simulate((x, z, zr), preset="sedan", speed=20.0, in_plane=True)
