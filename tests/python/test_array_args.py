"""Every array argument of every public function takes what
``np.asarray(x, dtype=np.float64)`` takes, with the same result: lists,
tuples, float32, int and strided arrays give exactly what the float64 array
gives; a 0-d or 2-D value where a 1-D array belongs raises EnvsimError naming
the argument. The functions with array arguments are read from the type
stubs, so a new one without a case here fails the coverage test."""

from __future__ import annotations

import ast
import math
import pathlib
from typing import Any, Callable

import numpy as np
import pytest

import envsim

DX = 0.005
Z = 0.01 * np.sin(np.arange(3000) * 0.02) + 0.002 * np.cos(np.arange(3000) * 0.3)
ROAD = 0.004 * np.sin(np.arange(1000) * 0.37) + 0.003 * np.sin(np.arange(1000) * 0.05)
SIG = np.sin(np.arange(2048) * 0.3) + 0.5 * np.cos(np.arange(2048) * 1.1)
SIG2 = np.roll(SIG, 3) + 0.1 * np.sin(np.arange(2048) * 2.0)
FREQ = np.linspace(0.0, 50.0, 201)
PSD = 1.0 / (1.0 + FREQ**2)
KAPPA = np.linspace(-0.2, 0.2, 41)
# (multiples of 1/8: the same in float32, so a float32 grid stays uniform)
U = np.arange(20) * 0.125
V = np.arange(-5, 6) * 0.125
ZGRID = np.add.outer(np.arange(20), np.arange(11)) / 1024.0
XS = np.cumsum(np.full(50, 0.01)) + 0.0005 * np.sin(np.arange(50))
ZS = np.sin(np.arange(50) * 0.2)

Conv = Callable[[np.ndarray], Any]


def _crg(tmp: pathlib.Path) -> Any:
    path = tmp / "grid.crg"
    envsim.write_crg(path, U, V, ZGRID)
    return envsim.read_crg(path)


def _write_crg(a: Conv, tmp: pathlib.Path) -> Any:
    path = tmp / "w.crg"
    envsim.write_crg(path, a(U), a(V), ZGRID)
    r = envsim.read_crg(path)
    return (r.u, r.v, r.z)


# name -> call(a, tmp): every array argument passed through `a`.
CALLS: dict[str, Callable[[Conv, pathlib.Path], Any]] = {
    "filter": lambda a, t: envsim.filter(a(Z), dx=DX),
    "rigid_wheel": lambda a, t: envsim.rigid_wheel(a(Z), dx=DX),
    "tandem_cam": lambda a, t: envsim.tandem_cam(a(Z), dx=DX),
    "filter_3d": lambda a, t: envsim.filter_3d((a(U), a(V), ZGRID), v=0.0),
    "simulate": lambda a, t: envsim.simulate(
        a(Z), dx=DX, speed=20.0, beta=a(np.gradient(Z, DX)), params="quarter-car"
    ),
    "mf_fx": lambda a, t: envsim.mf_fx(a(KAPPA), 4000.0),
    "welch": lambda a, t: envsim.welch(a(SIG), 100.0, nperseg=256),
    "csd": lambda a, t: envsim.csd(a(SIG), a(SIG2), 100.0, nperseg=256),
    "coherence": lambda a, t: envsim.coherence(a(SIG), a(SIG2), 100.0, nperseg=256),
    "frf_h1": lambda a, t: envsim.frf_h1(a(SIG), a(SIG2), 100.0, nperseg=256),
    "periodogram": lambda a, t: envsim.periodogram(a(SIG), 100.0),
    "band_rms": lambda a, t: envsim.band_rms(a(FREQ), a(PSD), 1.0, 10.0),
    "third_octave_bands": lambda a, t: envsim.third_octave_bands(a(FREQ), a(PSD)),
    "classify": lambda a, t: envsim.classify(a(ROAD), dx=0.05),
    "classify_details": lambda a, t: envsim.classify_details(a(ROAD), dx=0.05),
    "iri": lambda a, t: envsim.iri(a(ROAD), dx=0.05, segment=20.0),
    "resample": lambda a, t: envsim.resample(a(XS), a(ZS), dx=0.01),
    "write_crg": _write_crg,
    "CrgRoad.eval": lambda a, t: _crg(t).eval(a(U[2:8] + 0.0625), a(np.zeros(6) + 0.25)),
    "rainflow": lambda a, t: envsim.rainflow(a(SIG)),
    "damage": lambda a, t: envsim.damage(a(SIG), k=3.0, sd=100.0, nd=1e6),
    "damage_equivalent_load": lambda a, t: envsim.damage_equivalent_load(a(SIG), m=3.0, n_ref=1e6),
    "weighting_response": lambda a, t: envsim.weighting_response("Wk", a(FREQ)),
    "weight": lambda a, t: envsim.weight(a(SIG), 256.0),
    "comfort": lambda a, t: envsim.comfort(a(SIG), 256.0, tau=1.0),
    "level_crossings": lambda a, t: envsim.level_crossings(a(SIG), classes=(32, 0.1, -1.6)),
    "vehicle_simulate": lambda a, t: envsim.vehicle_simulate(
        # x on a binary step (2**-7 m), uniform in float32 too
        (a(np.arange(1000) * 0.0078125), a(0.001 * SIG[:1000]), a(0.001 * SIG2[:1000])),
        preset="sedan",
        speed=10.0,
    ),
}

# Functions still on another conversion than crate::array::floats: listed so
# that the coverage test sees them and fails once they are moved (then they
# get a case above).
NOT_YET: set[str] = set()

# scipy's N-D semantics: a 2-D input is a stack of signals along `axis`.
ALONG_AXIS = {"welch", "csd", "coherence", "periodogram"}


def _ints(x: np.ndarray) -> np.ndarray:
    """Integers of the same order of magnitude where the data allows it."""
    scale = 1.0 if np.abs(x).max() >= 1.0 else 1000.0
    return np.round(x * scale).astype(np.int64)


VARIANTS: dict[str, Conv] = {
    "list": lambda x: [float(v) for v in x],
    "tuple": lambda x: tuple(float(v) for v in x),
    "float32": lambda x: x.astype(np.float32),
    "int": _ints,
    "strided": lambda x: np.stack([x, -x], axis=1)[:, 0],
}


def _same(a: Any, b: Any) -> bool:
    if isinstance(a, dict):
        return isinstance(b, dict) and a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    if isinstance(a, (tuple, list)) and not isinstance(a, str):
        return type(a) is type(b) and len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b))
    if isinstance(a, np.ndarray):
        nan = a.dtype.kind in "fc"  # (equal_nan only where NaN exists)
        return isinstance(b, np.ndarray) and a.dtype == b.dtype and np.array_equal(a, b, equal_nan=nan)
    if isinstance(a, float):
        return isinstance(b, float) and (a == b or (math.isnan(a) and math.isnan(b)))
    return bool(a == b)


def _outcome(call: Callable[[], Any]) -> tuple[str, Any]:
    try:
        return ("ok", call())
    except Exception as e:  # noqa: BLE001  (the same exception is the expectation)
        return (type(e).__name__, str(e))


@pytest.mark.parametrize("variant", sorted(VARIANTS))
@pytest.mark.parametrize("name", sorted(CALLS))
def test_array_likes_give_what_the_float64_array_gives(
    name: str, variant: str, tmp_path: pathlib.Path
) -> None:
    conv = VARIANTS[variant]
    # The reference: the same values as a contiguous float64 array.
    ref = _outcome(lambda: CALLS[name](lambda x: np.ascontiguousarray(conv(x), dtype=np.float64), tmp_path))
    got = _outcome(lambda: CALLS[name](conv, tmp_path))
    assert got[0] == ref[0], f"{name}({variant}): {got} vs {ref}"
    assert _same(got[1], ref[1]), f"{name}({variant}) differs from the float64 array"
    if variant != "int":
        # Valid data: the call itself must work (not merely fail alike).
        assert got[0] == "ok", f"{name}({variant}): {got}"


@pytest.mark.parametrize("shape", ["0-d", "2-D"])
@pytest.mark.parametrize("name", sorted(CALLS))
def test_a_scalar_or_a_2d_value_is_a_clear_error(name: str, shape: str, tmp_path: pathlib.Path) -> None:
    def bad(x: np.ndarray) -> np.ndarray:
        return np.asarray(x[0]) if shape == "0-d" else np.stack([x, x])

    if shape == "0-d" and name in ("CrgRoad.eval", "weighting_response"):
        # Scalars are the point form: a float (a complex), as for Python floats.
        got = CALLS[name](bad, tmp_path)
        assert isinstance(got, (float, complex)) and got == CALLS[name](lambda x: float(x[0]), tmp_path)
        return
    if name == "weight":
        # N-D with axis=-1 (scipy's lfilter semantics): each row on its own; 0-d refused.
        if shape == "2-D":
            rows = [CALLS[name](lambda x: np.stack([x, x])[i], tmp_path) for i in range(2)]
            assert np.array_equal(CALLS[name](bad, tmp_path), np.stack(rows))
            return
        with pytest.raises(envsim.EnvsimError, match="x must be an array of numbers of at least one dimension"):
            CALLS[name](bad, tmp_path)
        return
    if shape == "2-D" and name in ALONG_AXIS:
        # scipy's semantics: each row along axis=-1 on its own.
        both = CALLS[name](bad, tmp_path)
        rows = [CALLS[name](lambda x: np.stack([x, x])[i], tmp_path) for i in range(2)]
        assert np.array_equal(both[0], rows[0][0])
        for k in range(1, len(both)):
            assert np.array_equal(both[k], np.stack([r[k] for r in rows]))
        return
    with pytest.raises(envsim.EnvsimError) as e:
        CALLS[name](bad, tmp_path)
    msg = str(e.value)
    want = "0-d array (a scalar)" if shape == "0-d" else "2-D array of shape"
    assert "must be a 1-D array of numbers" in msg and want in msg, msg


def test_the_two_d_grid_arguments_take_array_likes_too(tmp_path: pathlib.Path) -> None:
    ref = envsim.filter_3d((U, V, ZGRID), v=0.0)
    for z in [ZGRID.tolist(), ZGRID.astype(np.float32).astype(np.float64), np.asfortranarray(ZGRID)]:
        assert _same(envsim.filter_3d((U, V, z), v=0.0), ref)
    with pytest.raises(envsim.EnvsimError, match="z must be a 2-D array of numbers, got a 1-D"):
        envsim.filter_3d((U, V, ZGRID[0]), v=0.0)
    envsim.write_crg(tmp_path / "a.crg", U, V, ZGRID.tolist())
    assert np.array_equal(envsim.read_crg(tmp_path / "a.crg").z, envsim.read_crg(_write(tmp_path)).z)
    with pytest.raises(envsim.EnvsimError, match="z must be a 2-D array"):
        envsim.write_crg(tmp_path / "b.crg", U, V, ZGRID.ravel())


def _write(tmp: pathlib.Path) -> pathlib.Path:
    p = tmp / "ref.crg"
    envsim.write_crg(p, U, V, ZGRID)
    return p


def _stub_functions_with_arrays() -> set[str]:
    stub = pathlib.Path(envsim.__file__).parent / "_envsim.pyi"
    tree = ast.parse(stub.read_text())
    found: set[str] = set()

    def visit(body: list[ast.stmt], prefix: str) -> None:
        for node in body:
            if isinstance(node, ast.ClassDef):
                visit(node.body, node.name + ".")
            elif isinstance(node, ast.FunctionDef):
                args = node.args.args + node.args.kwonlyargs
                if any(a.annotation is not None and "ArrayLike" in ast.unparse(a.annotation) for a in args):
                    found.add(prefix + node.name)

    visit(tree.body, "")
    return found


def test_every_function_with_an_array_argument_has_a_case() -> None:
    found = _stub_functions_with_arrays()
    assert {"filter", "simulate", "welch", "CrgRoad.eval"} <= found, found
    found = {f for f in found if not f.startswith("_")}
    assert found <= set(CALLS) | NOT_YET, f"no case for {sorted(found - set(CALLS) - NOT_YET)}"
    assert NOT_YET <= found, "a function left the stubs: drop it from NOT_YET"
