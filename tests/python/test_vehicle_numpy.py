"""envsim's vehicle (crates/vehicle on crates/ringmodel's tyre) against an
independent numpy model of the same equations (benches/vehicle_numpy.py)
integrated by scipy's solve_ivp at rtol 1e-10: static loads, the linearised
M, C, K, and RK4 runs on a bumpy two-track road in contact and through
lift-off and bottoming.

envsim's side is the example `crates/vehicle/examples/vehicle_run.rs`
(built here with cargo unless ENVSIM_VEHICLE_RUN names the binary), which
drives the vehicle with the same analytic road as `vehicle_numpy.road_profile`.
"""

import io
import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest
from scipy.integrate import solve_ivp

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "benches"))
import vehicle_numpy as vn  # noqa: E402
from tno_tyre import tno_tyre_toml  # noqa: E402

SPEED = 20.0

# the sedan with a seat and an MF-law tyre (Q_FZ2, k_cr, bottoming)
MF_TOML = (
    """
[body]
mass = 1300.0
i_pitch = 1800.0
i_roll = 450.0
a = 1.1
b = 1.6
track_front = 1.55
track_rear = 1.54

[front]
spring = 28000.0
damper = 2200.0
unsprung_mass = 35.0
anti_roll = 12000.0

[rear]
spring = 24000.0
damper = 2000.0
unsprung_mass = 32.0
anti_roll = 4000.0

[seat]
x = 0.4
y = 0.35
mass = 80.0
stiffness = 60000.0
damping = 900.0

"""
    + tno_tyre_toml("tno-mf", k_cr=150000.0)
    + """
[tyre.vertical]
q_fz2 = 15.0
unloaded_radius = 0.3135
rim_radius = 0.19
bottom_offst = 0.0935
bottom_stiff = 2000000.0
"""
)


@pytest.fixture(scope="module")
def runner():
    exe = os.environ.get("ENVSIM_VEHICLE_RUN")
    if not exe:
        subprocess.run(
            ["cargo", "build", "--release", "--locked", "-p", "envsim-vehicle", "--example", "vehicle_run"],
            cwd=ROOT, check=True,
        )
        exe = str(ROOT / "target" / "release" / "examples" / "vehicle_run")
    return exe


@pytest.fixture(scope="module")
def mf_toml(tmp_path_factory):
    p = tmp_path_factory.mktemp("veh") / "mf.toml"
    p.write_text(MF_TOML)
    return str(p)


def params_arg(name, mf_toml):
    return mf_toml if name == "mf" else name


def rust_run(runner, params, layout, dt, t_end, amp, bump, integrator="rk4"):
    every = int(round(1e-3 / dt))
    out = subprocess.run(
        [runner, "run", params, layout, repr(dt), repr(t_end), repr(SPEED), repr(amp), repr(bump), str(every),
         integrator],
        capture_output=True, text=True, check=True,
    ).stdout
    head = out.split("\n", 1)[0].split(",")
    return head, np.loadtxt(io.StringIO(out), delimiter=",", skiprows=1)


def rust_linear(runner, params, layout):
    out = subprocess.run([runner, "linear", params, layout], capture_output=True, text=True, check=True).stdout
    lines = out.strip().split("\n")
    names = lines[0].split(",")[2:]
    mats = {}
    for line in lines[1:]:
        f = line.split(",")
        mats.setdefault(f[0], []).append([float(v) for v in f[2:]])
    return names, {k: np.array(v) for k, v in mats.items()}


@pytest.mark.parametrize("params,layout", [("sedan", "full"), ("suv", "full"), ("sedan", "half"), ("mf", "full")])
def test_static_loads_are_the_weight_distribution(runner, mf_toml, params, layout):
    p = vn.load_params(params_arg(params, mf_toml))
    car = vn.Car(p, layout)
    b, g = p["body"], 9.81
    L = b["a"] + b["b"]
    m = b["mass"] * (0.5 if layout == "half" else 1.0)
    per_wheel = 1.0 if layout == "half" else 0.5
    tyre_mass = 7.698
    expect = []
    for axle, lever in [(p["front"], b["b"]), (p["rear"], b["a"])]:
        body = per_wheel * m * g * lever / L
        for _ in range(2 if layout == "full" else 1):
            expect.append(body + g * (axle["unsprung_mass"] + tyre_mass))
    expect = np.array(expect)
    seat = p.get("seat")
    if seat:
        # the seat's weight by the lever rule front/rear, then left/right
        ms, sx, sy = seat["mass"], seat["x"], seat["y"]
        tr = [b["track_front"], b["track_front"], b["track_rear"], b["track_rear"]]
        lev = [(b["b"] + sx) / L] * 2 + [(b["a"] - sx) / L] * 2
        side = [0.5 + sy / tr[0], 0.5 - sy / tr[1], 0.5 + sy / tr[2], 0.5 - sy / tr[3]]
        expect = expect + ms * g * np.array(lev) * np.array(side)
    total = sum(expect)
    weight = g * (m + (seat["mass"] if seat else 0.0)) + g * len(expect) * tyre_mass + g * (
        (p["front"]["unsprung_mass"] + p["rear"]["unsprung_mass"]) * (2 if layout == "full" else 1))
    assert total == pytest.approx(weight, rel=1e-14)
    np.testing.assert_allclose(car.f0, expect, rtol=1e-14)
    # the numpy car is in equilibrium there (gravity against the preloads)
    assert np.abs(car.rhs(0.0, np.zeros(2 * car.n))).max() < 1e-10
    # envsim's road forces at rest
    _, data = rust_run(runner, params_arg(params, mf_toml), layout, 1e-4, 0.0, 0.0, 0.0)
    fz = np.atleast_2d(data)[0, -car.nc:]
    np.testing.assert_allclose(fz, expect, rtol=1e-12)


@pytest.mark.parametrize("params,layout", [("sedan", "full"), ("suv", "half"), ("mf", "full"), ("mf", "half")])
def test_linearised_mck_equal_the_numpy_jacobian(runner, mf_toml, params, layout):
    names, mats = rust_linear(runner, params_arg(params, mf_toml), layout)
    car = vn.Car(params_arg(params, mf_toml), layout)
    assert names == car.dof_names()
    M, C, K = car.linear_mck()
    np.testing.assert_array_equal(mats["M"], M)
    for tag, mine in [("C", C), ("K", K)]:
        err = np.abs(mats[tag] - mine).max() / np.abs(mine).max()
        assert err < 1e-7, (tag, err)
    # and the eigenvalues of the undamped system (the modes' frequencies)
    w_rust = np.sort(np.linalg.eigvals(np.linalg.solve(mats["M"], mats["K"])).real)
    w_np = np.sort(np.linalg.eigvals(np.linalg.solve(M, K)).real)
    np.testing.assert_allclose(w_rust, w_np, rtol=1e-7)


def reference(car, t_eval):
    """solve_ivp (DOP853, rtol 1e-10) on the numpy equations."""
    sol = solve_ivp(car.rhs, (0.0, t_eval[-1]), np.zeros(2 * car.n), method="DOP853",
                    rtol=1e-10, atol=1e-12, t_eval=t_eval, max_step=1e-3)
    assert sol.status == 0
    return sol.y.T


def road_forces(car, t, y, dt):
    """The numpy road force with envsim's road velocity at a sample: the
    secant over the last step (the RK4 road is linear in time over a step),
    so that its O(dt) differs from the true ẇ are not counted as errors."""
    road = car.road
    out = []
    for ti, yi in zip(t, y):
        w, wdot, beta = road(ti)
        if ti >= dt:
            w_prev = road(ti - dt)[0]
            wdot = (w - w_prev) / dt
        car.road = lambda _t, w=w, wdot=wdot, beta=beta: (w, wdot, beta)
        out.append(car.road_force(ti, yi))
        car.road = road
    return np.array(out)


def errors(car, data, y_ref, dt):
    n = car.n
    q, u, fz = data[:, 1 : 1 + n], data[:, 1 + n : 1 + 2 * n], data[:, 1 + 2 * n :]
    fz_ref = road_forces(car, data[:, 0], y_ref, dt)
    rel = lambda a, b: (np.abs(a - b).max(axis=0) / np.maximum(np.abs(b).max(axis=0), 1e-300)).max()  # noqa: E731
    return rel(q, y_ref[:, :n]), rel(u, y_ref[:, n:]), rel(fz, fz_ref), fz


@pytest.mark.parametrize("params,layout,integrator", [
    ("sedan", "full", "rk4"), ("mf", "full", "rk4"), ("mf", "half", "rk4"),
    ("sedan", "full", "implicit"), ("mf", "full", "implicit"),
])
def test_rk4_and_trapezoidal_equal_solve_ivp_in_contact(runner, mf_toml, params, layout, integrator):
    """A 3 mm two-sine road on both tracks: every wheel stays on the road.
    envsim's error is O(dt²) (RK4: its road's linear interpolation over a
    step; the trapezoidal rule: its own order): halving the step quarters it."""
    pa = params_arg(params, mf_toml)
    car = vn.Car(pa, layout)
    car.road = vn.two_track_road(car, SPEED, 0.003, 0.0)
    res = {}
    for dt in (2e-5, 1e-5):
        head, data = rust_run(runner, pa, layout, dt, 0.35, 0.003, 0.0, integrator)
        assert head[1 : 1 + car.n] == [f"q_{nm}" for nm in car.dof_names()]
        if dt == 2e-5:
            y_ref = reference(car, data[:, 0])
        res[dt] = errors(car, data, y_ref, dt)
    eq, eu, ef, fz = res[1e-5]
    print(params, layout, integrator, "in contact", {k: v[:3] for k, v in res.items()})
    assert fz.min() > 1000.0  # in contact throughout
    tol_q, tol_u = (1e-6, 2e-6) if integrator == "rk4" else (3e-6, 3e-6)
    assert eq < tol_q and eu < tol_u and ef < 1e-6, res[1e-5][:3]
    for k in range(3):
        ratio = res[2e-5][k] / res[1e-5][k]
        assert 3.5 < ratio < 4.5, (k, ratio)


@pytest.mark.parametrize("params,layout", [("mf", "full"), ("sedan", "half")])
def test_rk4_equals_solve_ivp_through_lift_off_and_bottoming(runner, mf_toml, params, layout):
    """10 mm sines and a 60 mm bump on the left track at 20 m/s: wheels
    leave the road and land; the MF tyre bottoms on its rim."""
    pa = params_arg(params, mf_toml)
    car = vn.Car(pa, layout)
    car.road = vn.two_track_road(car, SPEED, 0.01, 0.06)
    dt = 1e-5
    _, data = rust_run(runner, pa, layout, dt, 0.35, 0.01, 0.06)
    y_ref = reference(car, data[:, 0])
    eq, eu, ef, fz = errors(car, data, y_ref, dt)
    print(params, layout, "lift-off", (eq, eu, ef), "fz==0 per wheel", (fz == 0.0).sum(axis=0))
    lifted = (fz == 0.0).any(axis=0)
    assert lifted[0], "the front-left wheel lifts off"
    if car.btm is not None:
        # the rim coordinate of each corner
        nb = car.n - car.nc * car.nm
        z_rim = y_ref[:, nb + car.rim : car.n : car.nm]
        rho = car.rho0 + np.array([car.road(t)[0] for t in data[:, 0]]) - z_rim
        assert (rho > car.btm["rho"]).any(), "the bump bottoms the tyre"
    assert eq < 3e-5 and eu < 1e-4 and ef < 5e-5, (eq, eu, ef)


@pytest.mark.parametrize("params,layout", [("sedan", "full"), ("suv", "full"), ("sedan", "half"), ("mf", "full")])
def test_damped_modes_are_the_eigenvalues_of_the_numpy_state_matrix(runner, mf_toml, params, layout):
    import scipy.linalg

    pa = params_arg(params, mf_toml)
    out = subprocess.run([runner, "damped", pa, layout], capture_output=True, text=True, check=True).stdout
    rows = [line.split(",") for line in out.strip().split("\n")[1:]]
    car = vn.Car(pa, layout)
    lam = scipy.linalg.eig(car.jacobian(), right=False)
    lam = lam[lam.imag >= 0]  # one of each conjugate pair (all modes here oscillate)
    lam = lam[np.argsort(np.abs(lam))]
    assert len(rows) == len(lam) == car.n
    for r, lm in zip(rows, lam):
        f, fd, zeta, re, im = (float(v) for v in r[1:6])
        w = abs(lm)
        assert f == pytest.approx(w / (2 * np.pi), rel=1e-7)
        assert fd == pytest.approx(lm.imag / (2 * np.pi), rel=1e-7)
        assert zeta == pytest.approx(-lm.real / w, rel=1e-6)
        assert re == pytest.approx(lm.real, rel=1e-6)
    labels = [r[0] for r in rows]
    assert labels[:2] == ["bounce", "pitch"]
    assert sorted(labels) == sorted(r[6] for r in rows)


@pytest.mark.parametrize("params,layout", [("sedan", "full"), ("suv", "full"), ("mf", "full")])
def test_python_damped_modes_are_scipy_eig_of_the_numpy_state_matrix(mf_toml, params, layout):
    """``envsim.vehicle_modes(damped=True)`` against scipy.linalg.eig of the
    state matrix of the car written out in benches/vehicle_numpy.py."""
    import scipy.linalg

    import envsim

    pa = params_arg(params, mf_toml)
    kw = {"params": pa} if params == "mf" else {"preset": pa}
    m = envsim.vehicle_modes(**kw, damped=True)
    car = vn.Car(pa, layout)
    lam = scipy.linalg.eig(car.jacobian(), right=False)
    lam = lam[lam.imag >= 0]  # one of each conjugate pair (all modes here oscillate)
    lam = lam[np.argsort(np.abs(lam))]
    assert len(m["label"]) == len(lam) == car.n
    w = np.abs(lam)
    np.testing.assert_allclose(m["freq_hz"], w / (2 * np.pi), rtol=1e-7)
    np.testing.assert_allclose(m["damped_freq_hz"], lam.imag / (2 * np.pi), rtol=1e-7)
    np.testing.assert_allclose(m["damping_ratio"], -lam.real / w, rtol=1e-6)
    np.testing.assert_allclose(m["re"], lam.real, rtol=1e-6)
    np.testing.assert_allclose(m["im"], lam.imag, rtol=1e-7)
    assert m["label"][:2] == ["bounce", "pitch"]
    # the undamped call gives the undamped modes: other frequencies
    u = envsim.vehicle_modes(**kw)
    assert sorted(u["label"]) == sorted(m["label"])
    assert not np.allclose(u["freq_hz"], m["freq_hz"], rtol=1e-9)
