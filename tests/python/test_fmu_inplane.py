"""The FMU's in-plane ring, its implicit integrator and its serialised
state in a real FMI importer, FMPy: the in-plane and the implicit FMU on a
fixed axle equal `envsim simulate --in-plane` / `--integrator implicit`
fed the same motion (FMPy's input table, omega included); a serialised
state continues with the same bits in the same and in a fresh instance; a
truncated buffer is fmi2Error with a logged message."""

from __future__ import annotations

import math
import subprocess
from pathlib import Path

import numpy as np
import pytest

import fmpy  # noqa: E402  (in the venv: the Makefile installs it)
from fmpy.validation import validate_fmu  # noqa: E402
from fmpy.fmi1 import FMICallException  # noqa: E402

from test_fmu import DATA, DX, ROAD, V, Host, envsim, simulate_csv
from tno_tyre import tno_tyre_toml

# The TNO in-plane parameters (InPlaneParams::tno_205_60_r15) with a rim too
# heavy to change its spin (1e30 kg m^2: its spin change per step is below
# the last bit), so the free-rolling fixed-axle run has the rim the FMU is
# driven with: constant at the free-rolling spin.
HEAVY_RIM = (
    """belt_iyy = 0.4889
rim_iyy = 1000000000000000000000000000000.0
freq_long = 76.63
damp_long = 0.04881
freq_windup = 67.73
damp_windup = 0.05157
fnomin = 4000.0
pkx1 = 21.69
pkx2 = 13.774
pkx3 = -0.4119
rolling_radius = 0.3071402394767825
relaxation_length = 0.06587642442782586
slip_model = "linear"

"""
    + tno_tyre_toml("tno-205-60-r15")
    + """
[mf_fx]
pcx1 = 1.579
pdx1 = 1.0422
pdx2 = -0.0827
pdx3 = 0.0
pex1 = 0.11185
pex2 = 0.3127
pex3 = 0.0
pex4 = 0.001603
phx1 = 0.00021585
phx2 = 0.0011538
pvx1 = 0.000015973
pvx2 = 0.0001043

[effective_radius]
unloaded_radius = 0.3135
fnomin = 4000.0
vertical_stiffness = 209651.5
q_re0 = 0.9974
q_v1 = 0.0007724
longvl = 16.7
breff = 8.39
dreff = 0.2587
freff = 0.07355
"""
)


def pack(tmp: Path, name: str, *flags: str) -> str:
    out = tmp / name
    subprocess.run([envsim(), "fmu", "--road", str(ROAD), *flags, "-o", str(out)], check=True)
    return str(out)


@pytest.fixture(scope="module")
def heavy(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("tyre") / "heavy-rim.toml"
    path.write_text(HEAVY_RIM)
    return path


@pytest.fixture(scope="module")
def in_plane_fmu(tmp_path_factory, heavy) -> str:
    return pack(tmp_path_factory.mktemp("fmu"), "inplane.fmu", "--in-plane", "--params", str(heavy))


@pytest.fixture(scope="module")
def implicit_fmu(tmp_path_factory) -> str:
    return pack(tmp_path_factory.mktemp("fmu"), "implicit.fmu", "--integrator", "implicit",
                "--tir", str(DATA / "tno_205_60r15.tir"))


def rest(fmu_path: str) -> tuple[float, float]:
    """z_static and omega_free of the packed FMU at vx = V."""
    host = Host(fmu_path, fmpy.extract(fmu_path))
    host.init({"vx": V})
    z0, omega = host.get("z_static", "omega_free")
    host.free()
    return z0, omega


def fixed_axle_run(fmu_path: str, n: int, outputs: list[str]):
    """FMPy's own loop and input table: x = V t, z at rest, omega at the free spin."""
    z0, omega = rest(fmu_path)
    h = DX / V
    t_end = (n - 1) * h
    signals = np.array([(0.0, 0.0, V, z0, 0.0, omega), (t_end, (n - 1) * DX, V, z0, 0.0, omega)],
                       dtype=[("time", float), ("x", float), ("vx", float), ("z", float),
                              ("vz", float), ("omega", float)])
    res = fmpy.simulate_fmu(fmu_path, start_values={"vx": V}, input=signals, step_size=h,
                            output_interval=h, stop_time=t_end, output=outputs)
    assert len(res) == n
    return res, omega


def worst(pairs) -> float:
    out = 0.0
    for a, b in pairs:
        rel = np.abs(np.asarray(a) - np.asarray(b)) / np.maximum(np.abs(b), 1.0)
        out = max(out, float(rel.max()))
    return out


def test_the_in_plane_and_implicit_fmus_validate(in_plane_fmu, implicit_fmu):
    assert validate_fmu(in_plane_fmu) == []
    assert validate_fmu(implicit_fmu) == []
    md = fmpy.read_model_description(in_plane_fmu)
    assert md.coSimulation.canSerializeFMUstate
    starts = {v.name: v.start for v in md.modelVariables}
    assert starts["in_plane"] == "true" and starts["integrator"] == "rk4"


def test_in_plane_fixed_axle_equals_envsim_simulate_in_plane(in_plane_fmu, heavy):
    ref = simulate_csv(str(ROAD), "--model", "dec", "--speed", str(V), "--in-plane",
                       "--params", str(heavy))
    res, omega_r = fixed_axle_run(in_plane_fmu, len(ref["f_axle"]), ["fz", "fx", "my"])
    # the sidewall's wind-up torque on the rim from the run's wind-up angle
    # and belt spin (k = I_b (2 pi f)^2, c = 2 zeta sqrt(k I_b))
    i_b, f, zeta = 0.4889, 67.73, 0.05157
    k = i_b * (2.0 * math.pi * f) ** 2
    c = 2.0 * zeta * math.sqrt(k * i_b)
    my = k * ref["theta_b"] + c * (ref["omega"] - omega_r)
    assert np.abs(ref["f_axle_x"]).max() > 10.0  # the cleat makes a fore-aft force
    w = worst([(res["fz"], ref["f_axle"]), (res["fx"], ref["f_axle_x"]), (res["my"], my)])
    assert w <= 1e-9, w


def test_implicit_fixed_axle_equals_envsim_simulate_implicit(implicit_fmu):
    ref = simulate_csv(str(ROAD), "--model", "dec", "--speed", str(V), "--integrator",
                       "implicit", "--tir", str(DATA / "tno_205_60r15.tir"))
    res, _ = fixed_axle_run(implicit_fmu, len(ref["f_axle"]), ["fz"])
    assert worst([(res["fz"], ref["f_axle"])]) <= 1e-9


def bounce(host: Host, start: int, n: int) -> list[str]:
    """n steps of a bouncing, braked wheel centre; the outputs' bits."""
    z0, omega = host.get("z_static", "omega_free")
    h = DX / V
    out = []
    for i in range(start, start + n):
        t = i * h
        host.set(x=i * DX, vx=V, z=z0 + 0.002 * math.sin(40.0 * t), vz=0.08 * math.cos(40.0 * t),
                 omega=0.99 * omega)
        host.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        out += [v.hex() for v in host.get("fz", "fx", "my")]
    return out


def test_a_serialised_state_continues_with_the_same_bits(in_plane_fmu):
    unzipped = fmpy.extract(in_plane_fmu)
    a = Host(in_plane_fmu, unzipped, "a")
    a.init({"vx": V})
    bounce(a, 0, 400)
    state = a.fmu.getFMUstate()
    data = a.fmu.serializeFMUstate(state)
    a.fmu.freeFMUstate(state)
    expected = bounce(a, 400, 300)
    # back into the same instance
    state = a.fmu.deSerializeFMUstate(data)
    a.fmu.setFMUstate(state)
    a.fmu.freeFMUstate(state)
    assert bounce(a, 400, 300) == expected
    a.free()
    # into a fresh instance, instantiated only
    b = Host(in_plane_fmu, unzipped, "b")
    state = b.fmu.deSerializeFMUstate(data)
    b.fmu.setFMUstate(state)
    b.fmu.freeFMUstate(state)
    assert bounce(b, 400, 300) == expected
    # a truncated buffer: fmi2Error, logged, the instance still usable
    with pytest.raises(FMICallException):
        b.fmu.deSerializeFMUstate(data[: len(data) // 2])
    assert any(m.startswith("fmi2DeSerializeFMUstate: serialized FMU state: ") for m in b.log), b.log
    with pytest.raises(FMICallException):
        b.fmu.deSerializeFMUstate(b"\0" * len(data))
    assert len(bounce(b, 700, 2)) == 6
    b.free()
