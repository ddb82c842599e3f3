"""Every float argument of every public function, and every .tir key, at the
limits of float64 (±1e308, 1e-308, NaN, ±inf): each call ends in an
EnvsimError (or OSError) with a short message, or a finite result — never a
NaN or inf returned, a crash, a PanicException or a hang. The float
parameters are read from the module's stubs (``_envsim.pyi``), so a new
function or parameter is covered (a function without a base call below
fails :func:`test_every_stub_function_with_a_float_has_a_base`). Each
function's cases run in a subprocess with a timeout: the time bound is
enforced by the harness, not asserted."""

from __future__ import annotations

import ast
import json
import pathlib
import subprocess
import sys

import pytest

import envsim

DATA = pathlib.Path(__file__).resolve().parents[2] / "examples" / "data"
STUB = pathlib.Path(envsim.__file__).parent / "_envsim.pyi"
VALUES = ["1e308", "-1e308", "1e-308", "nan", "inf", "-inf"]


def takes_float(ann: ast.expr) -> bool:
    """Whether a parameter takes a float itself: `float`, or a union with
    `float` as one member (a float inside a tuple, `tuple[int, float, float]`,
    is a tuple parameter, not a float one)."""
    if isinstance(ann, ast.BinOp) and isinstance(ann.op, ast.BitOr):
        return takes_float(ann.left) or takes_float(ann.right)
    return isinstance(ann, ast.Name) and ann.id == "float"


def stub_floats() -> dict[str, set[str]]:
    """Function (or ``Class.method``) -> its parameters annotated with float."""
    tree = ast.parse(STUB.read_text())
    out: dict[str, set[str]] = {}

    def visit(fn: ast.FunctionDef, name: str) -> None:
        params = fn.args.args + fn.args.kwonlyargs + fn.args.posonlyargs
        floats = {a.arg for a in params if a.annotation is not None and takes_float(a.annotation)}
        if floats:
            out.setdefault(name, set()).update(floats)

    for node in tree.body:
        if isinstance(node, ast.FunctionDef) and not node.name.startswith("_"):
            visit(node, node.name)
        if isinstance(node, ast.ClassDef):
            for item in node.body:
                if isinstance(item, ast.FunctionDef) and not item.name.startswith("_"):
                    visit(item, f"{node.name}.{item.name}")
    return out


# The child: base calls that succeed, each with the float keywords it takes
# beyond the stub's (the ``**tyre``/``**cam`` options), and the judge.
CHILD = r'''
import json, math, sys, tempfile
import numpy as np
import envsim

DATA = sys.argv[1]
TIR = DATA + "/tno_205_60r15.tir"
VALUES = ["1e308", "-1e308", "1e-308", "nan", "inf", "-inf"]
x = np.arange(400) * 0.05
z = 0.003 * np.sin(x * 1.3)
long_x, long_z = envsim.iso8608_road("C", length=400.0, dx=0.05, seed=3)
f, p = envsim.welch(long_z, fs=100.0, nperseg=256)
u = np.arange(50) * 0.01
vv = np.linspace(-0.1, 0.1, 11)
grid = (u, vv, 0.01 * np.sin(u)[:, None] + 0 * vv[None, :])
crg = envsim.read_crg(DATA + "/belgian_block.crg")
out = tempfile.mkdtemp()
DEC = ["load", "zeta", "a_e", "b_e", "c_e", "l_s"]
sig = np.cumsum(np.sin(np.arange(2000) * 0.37))
acc = np.sin(2 * np.pi * 3.0 * np.arange(2560) / 256.0)

# name -> list of (function, positional args, keywords, extra float keywords)
BASES = {
    "filter": [(envsim.filter, (z,), dict(dx=0.05), DEC),
               (envsim.filter, (z,), dict(dx=0.05, model="rwf"), ["radius"])],
    "rigid_wheel": [(envsim.rigid_wheel, (z,), dict(dx=0.05), [])],
    "tandem_cam": [(envsim.tandem_cam, (z,), dict(dx=0.05), [])],
    "cam_params": [(envsim.cam_params, (), {}, [])],
    "filter_3d": [(envsim.filter_3d, (grid,), dict(v=0.0), DEC),
                  (envsim.filter_3d, (grid,), dict(v=0.0, track=0.05, width=0.02), [])],
    "simulate": [(envsim.simulate, (z,), dict(dx=0.05, speed=10.0), []),
                 (envsim.simulate, (z,), dict(dx=0.05, speed=10.0, dt=1e-4), []),
                 (envsim.simulate, (z,), dict(dx=0.05, speed=10.0, in_plane=True), []),
                 (envsim.simulate, (z,), dict(dx=0.05, speed=10.0, in_plane=True, dt=1e-4), [])],
    "modes": [(envsim.modes, (), {}, []),
              (envsim.modes, (), dict(in_plane=True), [])],
    "mf_fx": [(envsim.mf_fx, (np.array([-0.1, 0.0, 0.1]),), dict(fz=4000.0), [])],
    "welch": [(envsim.welch, (long_z,), dict(fs=100.0), [])],
    "csd": [(envsim.csd, (long_z, long_z), dict(fs=100.0), [])],
    "coherence": [(envsim.coherence, (long_z, long_z), dict(fs=100.0), [])],
    "frf_h1": [(envsim.frf_h1, (long_z, long_z), dict(fs=100.0), [])],
    "periodogram": [(envsim.periodogram, (long_z,), dict(fs=100.0), [])],
    "band_rms": [(envsim.band_rms, (f, p), dict(lo=1.0, hi=10.0), [])],
    "third_octave_bands": [(envsim.third_octave_bands, (f, p), {}, [])],
    "iso8608_road": [(envsim.iso8608_road, ("B",), dict(length=100.0, dx=0.05, seed=1), []),
                     (envsim.iso8608_road, (), dict(length=100.0, dx=0.05, seed=1, gd_n0=1e-5), [])],
    "classify": [(envsim.classify, (long_z,), dict(dx=0.05), [])],
    "classify_details": [(envsim.classify_details, (long_z,), dict(dx=0.05), [])],
    "obstacle_road": [(envsim.obstacle_road, ("cleat",), dict(height=0.01, length=0.05), []),
                      (envsim.obstacle_road, ("sine",), dict(amplitude=0.01, wavelength=0.5), []),
                      (envsim.obstacle_road, ("pothole",), dict(depth=0.01, length=0.2), []),
                      (envsim.obstacle_road, ("ramp",), dict(height=0.01, length=0.2), [])],
    "resample": [(envsim.resample, (x, z), dict(dx=0.1), [])],
    "study": [(envsim.study, (out,), dict(reduced=True), [])],
    "read_rdf": [(envsim.read_rdf, (sys.argv[2],), dict(dx=0.5), [])],
    "iri": [(envsim.iri, (z,), dict(dx=0.05), []),
            (envsim.iri, (z,), dict(dx=0.05, segment=5.0), [])],
    "envelope_halo": [(envsim.envelope_halo, (), dict(dx=0.05), DEC),
                      (envsim.envelope_halo, (), dict(dx=0.05, model="rwf"), ["radius"])],
    "CrgRoad.eval": [(crg.eval, (), dict(u=10.0, v=0.0), [])],
    "CrgRoad.profile": [(crg.profile, (), dict(v=0.0), [])],
    "rainflow": [(envsim.rainflow, (sig,), {}, [])],
    "damage": [(envsim.damage, (sig,), dict(k=5.0, sd=1.0, nd=1e6), []),
               (envsim.damage, (sig,), dict(k=5.0, sd=1.0, nd=1e6, mean_correction="goodman", su=100.0,
                                            del_m=3.0, del_n=1e6), [])],
    "damage_equivalent_load": [(envsim.damage_equivalent_load, (sig,), dict(m=3.0, n_ref=1e6), [])],
    "level_crossings": [(envsim.level_crossings, (sig,), dict(classes=(40, 1.0, -20.0)), [])],
    "comfort": [(envsim.comfort, (acc,), dict(fs=256.0), [])],
    "weight": [(envsim.weight, (acc,), dict(fs=256.0), [])],
    "weighting_response": [(envsim.weighting_response, ("Wk",), dict(f=10.0), [])],
    "weighting_sos": [(envsim.weighting_sos, ("Wk",), dict(fs=256.0), [])],
    "vehicle_simulate": [(envsim.vehicle_simulate, ((x, z, z),), dict(preset="sedan", speed=10.0), []),
                         (envsim.vehicle_simulate, ((x, z, z),), dict(preset="sedan", speed=10.0, dt=1e-4,
                                                                    track_width=1.5), [])],
    "vehicle_modes": [(envsim.vehicle_modes, (), dict(preset="sedan"), []),
                      (envsim.vehicle_modes, (), dict(preset="sedan", track_width=1.5), [])],
}


def finite(r):
    if isinstance(r, (bool, int, str, type(None))):
        return True
    if isinstance(r, float):
        return math.isfinite(r)
    if isinstance(r, complex):
        return math.isfinite(r.real) and math.isfinite(r.imag)
    if isinstance(r, np.ndarray):
        return r.dtype.kind not in "fc" or bool(np.all(np.isfinite(r)))
    if isinstance(r, dict):
        return all(finite(v) for v in r.values())
    if isinstance(r, (list, tuple)):
        return all(finite(v) for v in r)
    return True  # an object (a road)


def judge(call):
    try:
        r = call()
    except (envsim.EnvsimError, OSError) as e:
        m = str(e)
        long_number = any(len(t) > 40 for t in "".join(c if c.isdigit() else " " for c in m).split())
        if not m or len(m) > 2000 or long_number:
            return f"bad message: {m[:300]!r}"
        return None
    except BaseException as e:  # noqa: BLE001 - anything else is a failure
        return f"{type(e).__name__}: {str(e)[:300]}"
    return None if finite(r) else f"non-finite result: {str(r)[:300]}"


def cases(name, floats):
    for fn, args, kw, extra in BASES[name]:
        r = judge(lambda: fn(*args, **kw))
        assert r is None, f"base {name} {kw}: {r}"
        for key in sorted(set(floats) | set(extra)):
            for v in VALUES:
                k = dict(kw, **{key: float(v)})
                yield f"{name}({key}={v}, base {kw})", (lambda fn=fn, k=k: fn(*args, **k))
        # the first array argument full of the value, and with one such value
        for i, a in enumerate(args):
            if isinstance(a, np.ndarray) and a.dtype.kind == "f":
                for v in VALUES:
                    for label, b in (("full", np.full_like(a, float(v))),
                                     ("one", np.where(np.arange(a.size) == a.size // 2, float(v), a))):
                        aa = args[:i] + (b,) + args[i + 1:]
                        yield f"{name}(arg {i} {label} {v}, base {kw})", (lambda fn=fn, aa=aa: fn(*aa, **kw))
                break


def main():
    mode = sys.argv[3]
    if mode == "names":
        print(json.dumps(sorted(BASES)))
        return
    if mode == "tir":
        run_tir(json.loads(sys.argv[4]))
        return
    name, floats = mode, json.loads(sys.argv[4])
    for label, call in cases(name, floats):
        print(json.dumps({"start": label}), flush=True)
        print(json.dumps({"case": label, "problem": judge(call)}), flush=True)


def run_tir(keys):
    w = np.zeros(200)
    w[80:90] = 0.01
    for name, section, key in keys:
        text = open(DATA + "/" + name).read()
        for v in ["1e308", "-1e308", "1e-308", "-1e-308"]:
            lines, inside, found = [], False, False
            for line in text.splitlines():
                s = line.strip()
                if s.startswith("["):
                    inside = s == f"[{section}]"
                    lines.append(line)
                    if inside:
                        lines.append(None)  # where an absent key goes
                    continue
                if inside and s.split("=")[0].strip() == key:
                    line, found = f"{key} = {v}", True
                lines.append(line)
            lines = [(f"{key} = {v}" if not found else None) if l is None else l for l in lines]
            path = out + "/t.tir"
            open(path, "w").write("\n".join(l for l in lines if l is not None) + "\n")
            for what, call in (
                ("simulate", lambda: envsim.simulate(w, dx=0.005, speed=15.0, tir=path)),
                ("simulate in-plane", lambda: envsim.simulate(w, dx=0.005, speed=15.0, tir=path, in_plane=True)),
                ("mf_fx", lambda: envsim.mf_fx(np.array([-0.2, 0.0, 0.05]), 4000.0, tir=path)),
            ):
                label = f"{what} {name} [{section}] {key} = {v}"
                print(json.dumps({"start": label}), flush=True)
                print(json.dumps({"case": label, "problem": judge(call)}), flush=True)


main()
'''


def run_child(tmp_path: pathlib.Path, mode: str, arg: str = "[]", timeout: float = 600) -> list[str]:
    script = tmp_path / "child.py"
    script.write_text(CHILD)
    rdf = tmp_path / "r.rdf"
    rdf.write_text(
        "[UNITS]\nLENGTH = 'mm'\n[MODEL]\nMETHOD = '2D'\nROAD_TYPE = 'poly_line'\n"
        "[PARAMETERS]\n(XZ_DATA)\n{}\n0 0 0\n1000 10 20\n3000 30 40\n"
    )
    try:
        p = subprocess.run(
            [sys.executable, str(script), str(DATA), str(rdf), mode, arg],
            capture_output=True,
            text=True,
            timeout=timeout,
            cwd=tmp_path,
        )
    except subprocess.TimeoutExpired as e:
        out = e.stdout.decode() if isinstance(e.stdout, bytes) else (e.stdout or "")
        started = [json.loads(line)["start"] for line in out.splitlines() if '"start"' in line]
        pytest.fail(f"{mode}: no answer within {timeout} s; last case started: {started[-1:]}")
    assert p.returncode == 0, f"{mode}: child exited {p.returncode}: {p.stderr[-2000:]}"
    records = [json.loads(line) for line in p.stdout.splitlines()]
    done = [r for r in records if "case" in r]
    assert done, f"{mode}: no cases ran"
    return [f"{r['case']}: {r['problem']}" for r in done if r["problem"]]


def test_every_stub_function_with_a_float_has_a_base(tmp_path: pathlib.Path) -> None:
    script = tmp_path / "child.py"
    script.write_text(CHILD)
    p = subprocess.run(
        [sys.executable, str(script), str(DATA), "-", "names"],
        capture_output=True, text=True, timeout=300, cwd=tmp_path,
    )
    assert p.returncode == 0, p.stderr
    names = set(json.loads(p.stdout))
    floats = stub_floats()
    assert {"filter", "simulate", "mf_fx", "iri", "resample", "CrgRoad.eval"} <= set(floats)
    missing = set(floats) - names
    assert not missing, f"add a base call for {sorted(missing)}"


@pytest.mark.parametrize("name", sorted(stub_floats()))
def test_extreme_floats_end_in_an_error_or_a_finite_result(tmp_path: pathlib.Path, name: str) -> None:
    floats = sorted(stub_floats()[name])
    problems = run_child(tmp_path, name, json.dumps(floats))
    assert not problems, "\n".join(problems)


# Optional keys the mappings read that the shipped files leave out.
ABSENT = [("MODEL", "LONGVL"), ("VERTICAL", "Q_RE0"), ("VERTICAL", "Q_V1"), ("VERTICAL", "Q_V2"),
          ("VERTICAL", "Q_FZ2"), ("VERTICAL", "BOTTOM_OFFST"), ("VERTICAL", "BOTTOM_STIFF")]


def tir_keys() -> list[tuple[str, str, str]]:
    """(file, section, key) of every numeric key of the shipped .tir files,
    and the optional keys they leave out."""
    keys = []
    for name in ("tno_205_60r15.tir", "tno_205_60r15_bottoming.tir"):
        section, present = None, set()
        for line in (DATA / name).read_text().splitlines():
            s = line.split("$")[0].strip()
            if s.startswith("["):
                section = s.strip("[]")
            elif "=" in s and section is not None:
                key, value = (t.strip() for t in s.split("=", 1))
                present.add((section, key))
                try:
                    float(value)
                except ValueError:
                    continue
                keys.append((name, section, key))
        keys += [(name, sec, key) for sec, key in ABSENT if (sec, key) not in present]
    return keys


def test_every_tir_key_at_the_limits_ends(tmp_path: pathlib.Path) -> None:
    keys = tir_keys()
    assert len(keys) > 20, keys
    problems = run_child(tmp_path, "tir", json.dumps(keys))
    assert not problems, f"{len(problems)} problems:\n" + "\n".join(problems)
