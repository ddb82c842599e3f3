"""Full car on four rigid-ring tyres: 10⁶ envsim RK4 steps against
scipy.integrate.solve_ivp on the same equations in numpy
(benches/vehicle_numpy.py), in one Python process (issue 21's target: ≥ 100×).

envsim's side is the example `crates/vehicle/examples/vehicle_run.rs`
(`vehicle_run time sedan 1000000 1e-4 20`: the sedan at 20 m/s, dt = 0.1 ms,
100 s of road; the time of its stepping loop, and the wall time of the whole
process), called from here; `envsim.vehicle_simulate` (the Python surface) is
timed too when the installed envsim has it (its envelope included). solve_ivp runs the numpy equations on the same road
(the same analytic formula) for `T_SCIPY` seconds from the start (default 1 s,
the bump included), at three tolerances (scipy's default rtol 1e-3, 1e-6, and
the oracle's DOP853 at 1e-10), and its time is scaled to the 100 s of the 10⁶ steps (its cost per simulated second is
about constant once the bump is passed: the road is stationary after).

    make compare      # or:
    cargo build --release -p envsim-vehicle --example vehicle_run
    .venv/bin/python benches/vehicle_scipy.py
"""

import io
import math
import os
import pathlib
import re
import subprocess
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benches"))
import vehicle_numpy as vn  # noqa: E402

STEPS = 1_000_000
DT = 1e-4
SPEED = 20.0
T_SCIPY = float(os.environ.get("T_SCIPY", "1.0"))


REPEAT = int(os.environ.get("REPEAT", "3"))


def envsim_once(exe):
    t0 = time.perf_counter()
    out = subprocess.run([exe, "time", "sedan", str(STEPS), repr(DT), repr(SPEED)],
                         capture_output=True, text=True, check=True).stdout
    wall = time.perf_counter() - t0
    ring = float(re.search(r"in_plane seconds=([0-9.e+-]+)", out).group(1))
    return float(re.search(r"seconds=([0-9.e+-]+)", out).group(1)), wall, ring


def main():
    """Each side REPEAT times, interleaved; the fastest of each is reported
    (the machine is shared: the minimum is the least disturbed)."""
    exe = os.environ.get("ENVSIM_VEHICLE_RUN", str(ROOT / "target/release/examples/vehicle_run"))
    car = vn.Car("sedan", "full")
    car.road = vn.two_track_road(car, SPEED, 0.003, 0.02)
    y0 = np.zeros(2 * car.n)
    configs = [("RK45", 1e-3, 1e-6), ("RK45", 1e-6, 1e-9), ("DOP853", 1e-10, 1e-12)]
    loops, walls, rings = [], [], []
    best = {c: (math.inf, 0) for c in configs}
    for _ in range(REPEAT):
        loop, wall, ring = envsim_once(exe)
        loops.append(loop)
        walls.append(wall)
        rings.append(ring)
        for c in configs:
            method, rtol, atol = c
            t0 = time.perf_counter()
            sol = solve_ivp(car.rhs, (0.0, T_SCIPY), y0, method=method, rtol=rtol, atol=atol)
            el = time.perf_counter() - t0
            assert sol.status == 0
            best[c] = min(best[c], (el, sol.nfev))
    # accuracy on the same 1 s against the oracle's solution (DOP853 at rtol 1e-10), every 1 ms:
    # the largest error of any coordinate relative to that coordinate's peak
    every = int(round(1e-3 / DT))
    out = subprocess.run([exe, "run", "sedan", "full", repr(DT), repr(T_SCIPY), repr(SPEED), "0.003", "0.02",
                          str(every)], capture_output=True, text=True, check=True).stdout
    rust = np.loadtxt(io.StringIO(out), delimiter=",", skiprows=1)
    t_eval = rust[:, 0]
    n = car.n
    sols = {c: solve_ivp(car.rhs, (0.0, t_eval[-1]), y0, method=c[0], rtol=c[1], atol=c[2], t_eval=t_eval).y.T[:, :n]
            for c in configs}
    ref = sols[configs[-1]]
    peak = np.abs(ref).max(axis=0)
    acc = {c: (np.abs(v - ref).max(axis=0) / peak).max() for c, v in sols.items() if c != configs[-1]}
    acc["envsim"] = (np.abs(rust[:, 1 : 1 + n] - ref).max(axis=0) / peak).max()
    loop, wall = min(loops), min(walls)
    sim_t = STEPS * DT
    print(f"envsim RK4 (crates/vehicle example vehicle_run), {STEPS} steps of {DT} s ({sim_t:g} s simulated), "
          f"fastest of {REPEAT}: loop {loop:.3f} s ({loop / STEPS * 1e9:.0f} ns/step), process wall {wall:.3f} s; "
          f"error {acc['envsim']:.1e} of the peaks")
    for (method, rtol, atol), (el, nfev) in best.items():
        scaled = el * sim_t / T_SCIPY
        print(f"solve_ivp {method} rtol={rtol:g} atol={atol:g}: {T_SCIPY:g} s simulated in {el:.3f} s "
              f"({nfev} rhs calls), scaled to {sim_t:g} s: {scaled:.1f} s -> envsim is "
              f"{scaled / loop:.0f}x (loop), {scaled / wall:.0f}x (process wall)"
              + (f"; error {acc[(method, rtol, atol)]:.1e} of the peaks" if (method, rtol, atol) in acc else "; the reference"))
    ring = min(rings)
    print(f"envsim RK4 with the in-plane ring on every wheel (vehicle_run time, same road, same steps), "
          f"fastest of {REPEAT}: loop {ring:.3f} s ({ring / STEPS * 1e9:.0f} ns/step): "
          f"{ring / loop:.2f}x the vertical car's cost per step")
    python_side(loop, {c: el * sim_t / T_SCIPY for c, (el, _) in best.items()})
    print(f"load average: {os.getloadavg()}")


def python_side(loop, scipy_scaled):
    """envsim.vehicle_simulate on the same two tracks (x, z_left, z_right),
    when the installed envsim has it: the whole call (the envelope of each
    wheel path and the car), per output row, against the example's loop."""
    try:
        import envsim
    except ImportError:
        envsim = None
    if envsim is None or not hasattr(envsim, "vehicle_simulate"):
        print("envsim.vehicle_simulate: not in the installed envsim; not timed")
        return
    x = np.arange(STEPS + 2000) * SPEED * DT
    zl, _ = vn.road_profile(x, 0.0, 0.003, 0.02)
    zr, _ = vn.road_profile(x, 1.0, 0.003, 0.02)
    times = []
    for _ in range(REPEAT):
        t0 = time.perf_counter()
        out = envsim.vehicle_simulate((x, zl, zr), preset="sedan", speed=SPEED, model="scp")
        times.append(time.perf_counter() - t0)
    el = min(times)
    rows = len(out["t"])
    # the scipy times are for STEPS steps' simulated time; scale to this call's rows
    ratios = ", ".join(f"{m} rtol {r:g}: {t * rows / STEPS / el:.0f}x" for (m, r, _), t in scipy_scaled.items())
    print(f"envsim.vehicle_simulate (model scp, envelope included), fastest of {REPEAT}: {rows} rows in {el:.3f} s "
          f"({el / rows * 1e9:.0f} ns/row; the example's loop {loop / STEPS * 1e9:.0f} ns/step: "
          f"{el / rows / (loop / STEPS):.2f}x the loop, target <= 1.2x); "
          f"faster than solve_ivp by {ratios}")


if __name__ == "__main__":
    main()
