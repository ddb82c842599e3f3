"""envsim.vehicle_simulate / vehicle_modes / vehicle_params: static loads from
the weight distribution, modes against scipy.linalg.eigh of M and K written out
here from the car's parameters, the CLI's numbers, the bad input named."""

from __future__ import annotations

import io
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg as sl

import envsim

DATA = Path(__file__).resolve().parents[2] / "examples" / "data"
BELGIAN = DATA / "belgian_block.crg"


def exe() -> str:
    e = os.environ.get("ENVSIM_BIN")
    if e is None:
        pytest.fail("ENVSIM_BIN is not set (make python-test sets it)")
    return e


def cli_csv(*args: str, stdin: bytes | None = None) -> dict[str, np.ndarray]:
    out = subprocess.run([exe(), *args], input=stdin, capture_output=True, check=True)
    a = np.genfromtxt(io.BytesIO(out.stdout), delimiter=",", names=True)
    return {n: np.asarray(a[n], dtype=float) for n in a.dtype.names}


def test_static_loads_are_the_weight_distribution() -> None:
    p = envsim.vehicle_params("sedan")
    t = envsim.tyre_params("tno-205-60-r15")
    g = t["gravity"]
    m, a, b = p["body"]["mass"], p["body"]["a"], p["body"]["b"]
    belt = sum(x["mass"] for x in t["mass"])
    x = np.arange(800) * 0.01
    z = np.zeros_like(x)
    d = envsim.vehicle_simulate((x, z, z), preset="sedan", speed=20.0)
    L = a + b
    front = m * g * b / (2 * L) + g * (p["front"]["unsprung_mass"] + belt)
    rear = m * g * a / (2 * L) + g * (p["rear"]["unsprung_mass"] + belt)
    for key, want in [("fz_fl", front), ("fz_fr", front), ("fz_rl", rear), ("fz_rr", rear)]:
        np.testing.assert_allclose(d[key], want, rtol=1e-9)
    # the first row has the rear axle on the road's start
    assert d["x"][0] == pytest.approx(L)
    assert len(d["t"]) == len(x) - round(L / 0.01)


def mk_full_car(p: dict, t: dict) -> tuple[np.ndarray, np.ndarray]:
    """M and K of the linearised full car on its rigid-ring tyres, from the
    energy: suspension ½k_s(p_i − u_i)², anti-roll bar ½k_a(s_l − s_r)², tyre
    sidewall ½k_b(u_i − b_i)², contact ½k_c b_i², body point p = z + xθ + yφ."""
    body, fr, re = p["body"], p["front"], p["rear"]
    (belt,) = t["mass"]
    kc = t["contact"]["k"]
    corners = [
        (body["a"], body["track_front"] / 2, fr),
        (body["a"], -body["track_front"] / 2, fr),
        (-body["b"], body["track_rear"] / 2, re),
        (-body["b"], -body["track_rear"] / 2, re),
    ]
    n = 3 + 4 + 4
    M = np.diag(
        [body["mass"], body["i_pitch"], body["i_roll"]]
        + [c[2]["unsprung_mass"] for c in corners]
        + [belt["mass"]] * 4
    )
    K = np.zeros((n, n))

    def spring(k: float, a: np.ndarray) -> None:
        K[:, :] += k * np.outer(a, a)

    travel = []
    for i, (x, y, ax) in enumerate(corners):
        s = np.zeros(n)
        s[:3] = [1.0, x, y]
        s[3 + i] = -1.0
        travel.append(s)
        spring(ax["spring"], s)
        side = np.zeros(n)
        side[3 + i], side[7 + i] = 1.0, -1.0
        spring(belt["k"], side)
        c = np.zeros(n)
        c[7 + i] = 1.0
        spring(kc, c)
    spring(fr["anti_roll"], travel[0] - travel[1])
    spring(re["anti_roll"], travel[2] - travel[3])
    return M, K


@pytest.mark.parametrize("preset", ["sedan", "suv"])
def test_modes_match_scipy_eig_of_m_and_k(preset: str) -> None:
    p = envsim.vehicle_params(preset)
    t = envsim.tyre_params(p["tyre"]["preset"])
    M, K = mk_full_car(p, t)
    w2 = sl.eigh(K, M, eigvals_only=True)
    f = np.sort(np.sqrt(w2) / (2 * np.pi))
    d = envsim.vehicle_modes(preset=preset)
    np.testing.assert_allclose(np.sort(d["freq_hz"]), f, rtol=1e-6)
    assert d["label"][:3] == ["bounce", "pitch", "roll"]
    assert sum(lab.startswith("hop") for lab in d["label"]) == 4
    # the seat adds one mode; a dict of the parameters is the preset
    assert len(envsim.vehicle_modes(preset=preset, seat=True)["label"]) == len(f) + 1
    np.testing.assert_array_equal(envsim.vehicle_modes(params=p)["freq_hz"], d["freq_hz"])


def test_cli_and_python_give_the_same_numbers_on_a_crg_road() -> None:
    cli = cli_csv("vehicle", "simulate", str(BELGIAN), "--preset", "sedan", "--speed", "10",
                  "--v", "0.2", "--seat")
    py = envsim.vehicle_simulate(BELGIAN, preset="sedan", speed=10.0, v=0.2, seat=True)
    assert set(cli) == set(py)
    for k in py:
        np.testing.assert_array_equal(py[k], cli[k], err_msg=k)


def test_a_two_track_csv_is_the_same_tracks_in_memory() -> None:
    road = subprocess.run(
        [exe(), "road", "iso8608", "--class", "C", "--tracks", "2", "--track-width", "1.55",
         "--length", "60", "--dx", "0.02", "--seed", "3"],
        capture_output=True, check=True,
    ).stdout
    a = np.genfromtxt(io.BytesIO(road), delimiter=",", names=True)
    x, zl, zr = (np.asarray(a[n], dtype=float) for n in ("x", "z_left", "z_right"))
    assert not np.array_equal(zl, zr)
    # the pair's left/right correlation is the model's at this width (rho < 1)
    assert 0.0 < np.corrcoef(zl, zr)[0, 1] < 1.0
    cli = cli_csv("vehicle", "simulate", "-", "--preset", "suv", "--speed", "25", stdin=road)
    py = envsim.vehicle_simulate((x, list(zl), zr), preset="suv", speed=25.0)
    for k in py:
        np.testing.assert_array_equal(py[k], cli[k], err_msg=k)
    assert np.ptp(py["phi"]) > 0  # the two tracks roll the car


def test_options_reach_the_run() -> None:
    x = np.arange(1500) * 0.01
    zl = 0.01 * np.sin(2.0 * x)
    zr = 0.01 * np.sin(2.0 * x + 0.5)
    base = envsim.vehicle_simulate((x, zl, zr), preset="sedan", speed=20.0)
    for kw in [
        {"model": "scp"},
        {"model": "rwf"},
        {"integrator": "implicit"},
        {"dt": 1e-4},
        {"slope": "none"},
        {"track_width": 1.3},
        {"tir": str(DATA / "tno_205_60r15_bottoming.tir")},
    ]:
        d = envsim.vehicle_simulate((x, zl, zr), preset="sedan", speed=20.0, **kw)
        assert not np.array_equal(d["fz_fl"], base["fz_fl"]), kw


def test_bad_input_is_named() -> None:
    x = np.arange(800) * 0.01
    z = np.zeros_like(x)
    bad = z.copy()
    bad[500] = np.nan
    with pytest.raises(envsim.EnvsimError, match="road sample 500"):
        envsim.vehicle_simulate((x, z, bad), preset="sedan", speed=20.0)
    with pytest.raises(envsim.EnvsimError, match="wheel fl"):
        envsim.vehicle_simulate(BELGIAN, preset="sedan", speed=20.0, v=1.2)
    with pytest.raises(envsim.EnvsimError, match="preset and params"):
        envsim.vehicle_simulate((x, z, z), preset="sedan", params="x.toml", speed=20.0)
    with pytest.raises(envsim.EnvsimError, match="sedan"):
        envsim.vehicle_simulate((x, z, z), speed=20.0)
    with pytest.raises(envsim.EnvsimError, match="^v "):
        envsim.vehicle_simulate((x, z, z), preset="sedan", speed=20.0, v=0.3)
    with pytest.raises(envsim.EnvsimError, match="dec3d"):
        envsim.vehicle_simulate((x, z, z), preset="sedan", speed=20.0, model="dec3d")
    jitter = x.copy()
    jitter[400] += 0.003
    with pytest.raises(envsim.EnvsimError, match="road sample 400: x = .*uniform spacing"):
        envsim.vehicle_simulate((jitter, z, z), preset="sedan", speed=20.0)
    with pytest.raises(envsim.EnvsimError, match="three arrays"):
        envsim.vehicle_simulate((x, z), preset="sedan", speed=20.0)
    with pytest.raises(envsim.EnvsimError, match="speed"):
        envsim.vehicle_simulate((x, z, z), preset="sedan", speed=0.0)
    with pytest.raises(envsim.EnvsimError, match="suv"):
        envsim.vehicle_params("van")


def test_pitch_roll_accelerations_and_points() -> None:
    # bumps at different places left and right: pitch and roll move
    x = np.arange(6000) * 0.002
    zl = np.where((x > 4) & (x < 4.6), 0.01 * (1 - np.cos(2 * np.pi * (x - 4) / 0.6)), 0.0)
    zr = np.where((x > 5) & (x < 5.8), 0.01 * (1 - np.cos(2 * np.pi * (x - 5) / 0.8)), 0.0)
    p = envsim.vehicle_params("sedan")
    a, t = p["body"]["a"], p["body"]["track_front"]
    pts = {"cg": (0.0, 0.0), "front_left": (a, t / 2), "floor": (-0.2, 0.37)}
    d = envsim.vehicle_simulate((x, zl, zr), preset="sedan", speed=20.0, model="scp", points=pts)
    keys = list(d)
    assert keys[keys.index("a_body") : keys.index("a_seat")] == ["a_body", "theta_dd", "phi_dd"]
    assert keys[-6:] == ["z_cg", "a_cg", "z_front_left", "a_front_left", "z_floor", "a_floor"]
    np.testing.assert_array_equal(d["a_cg"], d["a_body"])
    np.testing.assert_array_equal(d["z_cg"], d["z_body"])
    for name, (px, py) in pts.items():
        np.testing.assert_allclose(
            d[f"a_{name}"], d["a_body"] + px * d["theta_dd"] + py * d["phi_dd"], rtol=0, atol=1e-12
        )
        np.testing.assert_allclose(d[f"z_{name}"], d["z_body"] + px * d["theta"] + py * d["phi"], rtol=0, atol=1e-15)
    # the accelerations are the second differences of the angles (dt = 1e-4 s)
    dt = d["t"][1] - d["t"][0]
    for ang, acc in [("theta", "theta_dd"), ("phi", "phi_dd")]:
        q = d[ang]
        fd = (q[2:] - 2 * q[1:-1] + q[:-2]) / dt**2
        peak = np.abs(fd).max()
        assert peak > 0.1, ang
        assert np.abs(fd - d[acc][1:-1]).max() <= 1e-3 * peak, ang
    # without points: the same columns and values, none added
    plain = envsim.vehicle_simulate((x, zl, zr), preset="sedan", speed=20.0, model="scp")
    assert list(plain) == keys[:-6]
    for k in plain:
        np.testing.assert_array_equal(plain[k], d[k])
    # names are checked by the car; the binding names the keyword
    for bad, match in [
        ({"Floor": (0.0, 0.0)}, 'points point "Floor"'),
        ({"seat": (0.0, 0.0)}, "is taken"),
        ({"p": (float("nan"), 0.0)}, "points.p.x"),
        ({"p": (1.0,)}, r"points\[\"p\"\]: expected \(x, y\)"),
    ]:
        with pytest.raises(envsim.EnvsimError, match=match):
            envsim.vehicle_simulate((x, zl, zr), preset="sedan", speed=20.0, points=bad)


def test_cli_points_and_damped_modes_equal_python(tmp_path: Path) -> None:
    cli = cli_csv(
        "vehicle", "simulate", str(BELGIAN), "--preset", "sedan", "--speed", "10",
        "--point", "floor:-0.2:0.37",
    )
    py = envsim.vehicle_simulate(BELGIAN, preset="sedan", speed=10.0, points={"floor": (-0.2, 0.37)})
    assert set(cli) == set(py)
    for k in ["a_floor", "theta_dd", "phi_dd"]:
        np.testing.assert_allclose(cli[k], py[k], rtol=1e-12, atol=1e-12)
    import json

    out = subprocess.run([exe(), "vehicle", "modes", "--preset", "suv", "--damped", "--json"],
                         capture_output=True, check=True, text=True).stdout
    doc = json.loads(out)
    m = envsim.vehicle_modes(preset="suv", damped=True)
    assert [r["label"] for r in doc["modes"]] == m["label"]
    for k in ["freq_hz", "damped_freq_hz", "damping_ratio", "re", "im"]:
        np.testing.assert_allclose([r[k] for r in doc["modes"]], m[k], rtol=1e-14)
