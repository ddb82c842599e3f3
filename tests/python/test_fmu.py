"""The FMU (`envsim fmu`) in a real FMI importer, FMPy: validation, the
documented variables, the fixed-axle equivalence with `envsim simulate`,
state rollback, two instances, reset, bad input, and a host-side quarter
car converging to envsim's own quarter-car run."""

from __future__ import annotations

import io
import math
import os
import subprocess
from ctypes import byref
from pathlib import Path

import numpy as np
import pytest

import fmpy  # noqa: E402  (in the venv: the Makefile installs it)
from fmpy.validation import validate_fmu  # noqa: E402
from fmpy.fmi1 import FMICallException  # noqa: E402
from fmpy.fmi2 import FMU2Slave, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE  # noqa: E402

REPO = Path(__file__).resolve().parents[2]
DATA = REPO / "examples" / "data"
ROAD = DATA / "road.csv"
V = 20.0
DX = 0.005

# The documented interface (docs/fmu.md, SPEC section 15): name -> (causality, unit).
DOCUMENTED = {
    "road": ("parameter", None),
    "v_lateral": ("parameter", "m"),
    "model": ("parameter", None),
    "tyre": ("parameter", None),
    "integrator": ("parameter", None),
    "in_plane": ("parameter", None),
    "x": ("input", "m"),
    "vx": ("input", "m/s"),
    "z": ("input", "m"),
    "vz": ("input", "m/s"),
    "omega": ("input", "rad/s"),
    "fz": ("output", "N"),
    "fx": ("output", "N"),
    "my": ("output", "N.m"),
    "w": ("output", "m"),
    "beta": ("output", None),
    "deflection": ("output", "m"),
    "contact": ("output", None),
    "z_static": ("calculatedParameter", "m"),
    "omega_free": ("calculatedParameter", "rad/s"),
}


def envsim() -> str:
    env = os.environ.get("ENVSIM_BIN")
    path = Path(env) if env else REPO / "target" / "release" / "envsim"
    if not path.exists():
        pytest.fail(f"envsim binary not found at {path}: build it or set ENVSIM_BIN")
    return str(path)


@pytest.fixture(scope="module")
def fmu_path(tmp_path_factory) -> str:
    out = tmp_path_factory.mktemp("fmu") / "tyre.fmu"
    subprocess.run(
        [envsim(), "fmu", "--road", str(ROAD), "--model", "dec", "--tir",
         str(DATA / "tno_205_60r15.tir"), "-o", str(out)],
        check=True,
    )
    return str(out)


@pytest.fixture(scope="module")
def unzipped(fmu_path) -> str:
    return fmpy.extract(fmu_path)


class Host:
    """FMPy's low-level API on one instance, its log captured."""

    def __init__(self, fmu_path: str, unzipped: str, name: str = "tyre"):
        self.md = fmpy.read_model_description(fmu_path)
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.log: list[str] = []

        def logger(_env, _name, status, _category, message):
            self.log.append(message.decode())

        self._logger = fmi2CallbackLoggerTYPE(logger)
        self.callbacks = fmi2CallbackFunctions()
        self.callbacks.logger = self._logger
        from fmpy.logging import addLoggerProxy

        addLoggerProxy(byref(self.callbacks))
        self.fmu = FMU2Slave(
            guid=self.md.guid,
            unzipDirectory=unzipped,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=name,
        )
        self.fmu.instantiate(callbacks=self.callbacks)

    def init(self, reals: dict[str, float] | None = None, strings: dict[str, str] | None = None):
        f = self.fmu
        f.setupExperiment(startTime=0.0)
        f.enterInitializationMode()
        for k, v in (strings or {}).items():
            f.setString([self.vr[k]], [v])
        for k, v in (reals or {}).items():
            f.setReal([self.vr[k]], [v])
        f.exitInitializationMode()

    def get(self, *names: str) -> list[float]:
        return self.fmu.getReal([self.vr[n] for n in names])

    def set(self, **values: float):
        self.fmu.setReal([self.vr[k] for k in values], list(values.values()))

    def fixed_axle(self, n: int, start: int = 0) -> list[float]:
        """n steps of dx/V with the wheel centre at x = V t, z = z_static; fz after each."""
        (z0,) = self.get("z_static")
        h = DX / V
        out = []
        for i in range(start, start + n):
            self.set(x=i * DX, z=z0, vx=V)
            self.fmu.doStep(currentCommunicationPoint=i * h, communicationStepSize=h)
            out.append(self.get("fz")[0])
        return out

    def free(self):
        self.fmu.freeInstance()


def simulate_csv(*args: str) -> dict[str, np.ndarray]:
    out = subprocess.run([envsim(), "simulate", *args], check=True, capture_output=True, text=True)
    table = np.genfromtxt(io.StringIO(out.stdout), delimiter=",", names=True)
    return {n: table[n] for n in table.dtype.names}


def test_validate_fmu_reports_no_problem(fmu_path):
    assert validate_fmu(fmu_path) == []


def test_the_description_lists_the_documented_variables(fmu_path):
    md = fmpy.read_model_description(fmu_path)
    got = {v.name: (v.causality, v.unit) for v in md.modelVariables}
    assert got == DOCUMENTED
    assert md.fmiVersion == "2.0"
    assert md.coSimulation.canGetAndSetFMUstate
    starts = {v.name: v.start for v in md.modelVariables}
    assert starts["road"] == "road.csv" and starts["tyre"] == "tno_205_60r15.tir"


def test_fixed_axle_through_fmpy_equals_envsim_simulate(fmu_path):
    # FMPy's own simulation loop with its input table: x = V t, z at rest
    host = Host(fmu_path, fmpy.extract(fmu_path))
    host.init({"vx": V})
    (z0,) = host.get("z_static")
    host.free()
    ref = simulate_csv(str(ROAD), "--model", "dec", "--speed", str(V), "--tir",
                       str(DATA / "tno_205_60r15.tir"))
    n = len(ref["f_axle"])
    h = DX / V
    t_end = (n - 1) * h
    signals = np.array([(0.0, 0.0, V, z0, 0.0, 0.0), (t_end, (n - 1) * DX, V, z0, 0.0, 0.0)],
                       dtype=[("time", float), ("x", float), ("vx", float), ("z", float),
                              ("vz", float), ("omega", float)])
    res = fmpy.simulate_fmu(fmu_path, start_values={"vx": V}, input=signals, step_size=h,
                            output_interval=h, stop_time=t_end,
                            output=["fz", "w", "beta", "contact"])
    assert len(res) == n
    for ours, theirs in (("fz", "f_axle"), ("w", "w"), ("beta", "beta")):
        a, b = res[ours], ref[theirs]
        rel = np.abs(a - b) / np.maximum(np.abs(b), 1.0)
        assert rel.max() <= 1e-9, (ours, rel.max(), int(rel.argmax()))
    # the cleat at 12 m really loads the tyre
    assert res["fz"].max() > 1.2 * res["fz"][0]


def test_fmu_state_rolls_back_exactly(fmu_path, unzipped):
    host = Host(fmu_path, unzipped)
    host.init({"vx": V})
    host.fixed_axle(2300)
    state = host.fmu.getFMUstate()
    first = host.fixed_axle(300, start=2300)
    host.fmu.setFMUstate(state)
    again = host.fixed_axle(300, start=2300)
    host.fmu.freeFMUstate(state)
    assert [x.hex() for x in again] == [x.hex() for x in first]
    host.free()


def test_two_instances_are_independent_and_reset_starts_over(fmu_path, unzipped):
    a = Host(fmu_path, unzipped, "a")
    b = Host(fmu_path, unzipped, "b")
    a.init({"vx": V})
    b.init({"vx": V})
    alone = a.fixed_axle(2600)
    # b stepped on a sine wheel centre in between a's steps changes nothing of a's
    a.fmu.reset()
    a.init({"vx": V})
    (z0,) = b.get("z_static")
    h = DX / V
    mixed = []
    for i in range(2600):
        b.set(x=i * DX, z=z0 + 0.01 * math.sin(40.0 * i * h), vx=V)
        b.fmu.doStep(currentCommunicationPoint=i * h, communicationStepSize=h)
        mixed += a.fixed_axle(1, start=i)
    assert [x.hex() for x in mixed] == [x.hex() for x in alone]
    a.free()
    b.free()


def test_bad_input_is_fmi2error_with_a_logged_message(fmu_path, unzipped):
    host = Host(fmu_path, unzipped)
    with pytest.raises(FMICallException):
        host.init(strings={"road": "/no/such/road.csv"})
    assert any("/no/such/road.csv" in m for m in host.log), host.log
    host.free()

    host = Host(fmu_path, unzipped)
    with pytest.raises(FMICallException):
        host.init(strings={"tyre": "/no/such/tyre.tir"})
    assert any("/no/such/tyre.tir" in m for m in host.log), host.log
    host.free()

    host = Host(fmu_path, unzipped)
    with pytest.raises(FMICallException):
        host.init(strings={"road": str(DATA / "belgian_block.crg")}, reals={"v_lateral": 50.0})
    assert any("outside" in m and "50" in m for m in host.log), host.log
    host.free()

    host = Host(fmu_path, unzipped)
    host.init({"vx": V})
    with pytest.raises(FMICallException):
        host.set(z=float("nan"))
    assert any(m.startswith("fmi2SetReal: z = NaN") for m in host.log), host.log
    with pytest.raises(FMICallException):
        host.fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=-1e-3)
    assert any("communicationStepSize = -0.001" in m for m in host.log), host.log
    # still usable after the errors
    assert math.isfinite(host.fixed_axle(3)[-1])
    host.free()


def quarter_car_cosim(fmu_path, unzipped, toml: Path, h: float, t_end: float):
    """Body and rim masses in the host (RK4 on their own equations, the
    tyre force held over each communication step), the tyre in the FMU."""
    m_b, m_r, k_s, c_s, g = 370.0, 30.0, 22000.0, 1500.0, 9.81
    host = Host(fmu_path, unzipped)
    host.init({"vx": V}, strings={"tyre": str(toml)})
    (z0,) = host.get("z_static")
    y = np.zeros(4)  # z_b, v_b, z_r, v_r from the static equilibrium

    def rhs(y, fz):
        zb, vb, zr, vr = y
        fs = k_s * (zr - zb) + c_s * (vr - vb)
        return np.array([vb, fs / m_b, vr, (fz - g * (m_b + m_r) - fs) / m_r])

    steps = round(t_end / h)
    times, zr = [0.0], [0.0]
    host.set(x=0.0, z=z0, vz=0.0, vx=V)
    (fz,) = host.get("fz")
    for i in range(steps):
        host.set(x=i * h * V, z=z0 + y[2], vz=y[3], vx=V)
        host.fmu.doStep(currentCommunicationPoint=i * h, communicationStepSize=h)
        k1 = rhs(y, fz)
        k2 = rhs(y + 0.5 * h * k1, fz)
        k3 = rhs(y + 0.5 * h * k2, fz)
        k4 = rhs(y + h * k3, fz)
        y = y + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
        (fz,) = host.get("fz")
        times.append((i + 1) * h)
        zr.append(y[2])
    host.free()
    return np.array(times), np.array(zr)


def test_cosimulated_quarter_car_converges_at_first_order(fmu_path, unzipped, tmp_path):
    # The tyre below the quarter car's rim: the preset's belt and contact at
    # the quarter car's weight as the static load.
    g, weight = 9.81, 370.0 + 30.0 + 7.698
    qc = (DATA / "quarter-car.toml").read_text()
    belt = qc[qc.index("[[mass]]\nname = \"belt\""):]
    toml = tmp_path / "tyre-below-rim.toml"
    toml.write_text(
        f'name = "below-rim"\ngravity = {g}\n\n[top]\nkind = "fixed"\n'
        f"static_load = {g * weight!r}\n\n{belt}"
    )
    ref = simulate_csv(str(ROAD), "--model", "dec", "--speed", str(V), "--params",
                       str(DATA / "quarter-car.toml"))
    t_ref, zr_ref = ref["t"], ref["z_rim"]
    t_end = 0.9  # past the cleat at 12 m (0.6 s)
    errors = {}
    for k in (8, 4, 2, 1):
        h = k * DX / V
        t, zr = quarter_car_cosim(fmu_path, unzipped, toml, h, t_end)
        want = np.interp(t, t_ref, zr_ref)
        errors[h] = np.abs(zr - want).max() / np.abs(zr_ref[t_ref <= t_end]).max()
    hs = sorted(errors)
    orders = [math.log2(errors[2 * a] / errors[a]) for a in hs[:-1] if 2 * a in errors]
    print("quarter car co-simulation: max |z_rim error| / max |z_rim| per step h:",
          {f"{h:.2e}": f"{e:.4f}" for h, e in errors.items()}, "orders:", orders)
    # first order once the step is small (the coarsest pair, 2 ms to 1 ms,
    # is not yet asymptotic: about 1.3); 1 % needs h = 2.5e-4 s (dx/V)
    assert all(0.8 < p < 1.2 for p in orders[:2]), (errors, orders)
    assert orders[2] > 0.8, (errors, orders)
    assert errors[hs[0]] < 0.01, errors
