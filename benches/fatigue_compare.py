"""Fatigue: envsim against rfcnt and fatpack, side by side in one run, one core.

10**7 samples of a Gaussian random walk: turning points + four-point
rainflow + Palmgren-Miner damage (k = 5). rfcnt (C) counts on 100 classes
(it always classes); envsim is timed on the same classes and on the raw
floats; fatpack (numpy + Python, `find_rainflow_ranges(x, k=100)`) on the
same 10**7 samples, unscaled; beside them a pass that only reads the array
(the floor of any count: memory bandwidth). Then the CLI (`envsim damage`) on CSV files of 10**6 and 10**7 rows:
wall time and peak RSS (flat memory: the residue is all it holds; the row
counts in FATIGUE_CSV_ROWS, default 10**6,10**7; the issue's 10**8-row file,
about 2 GB in the temporary directory and deleted after:
FATIGUE_CSV_ROWS=1000000,10000000,100000000), and fed
through a pipe by benches/fatigue_stream.py (no file) at the row counts in
FATIGUE_PIPE_ROWS (default 10**6,10**7; the README's 10**8 row:
FATIGUE_PIPE_ROWS=1000000,10000000,100000000).

Run by `make compare` (after the wheel is installed); FATIGUE_N overrides 10**7.
"""

import os

os.environ["RAYON_NUM_THREADS"] = "1"  # one core, before envsim starts its pool

import subprocess  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402

import envsim  # noqa: E402


def best(f, repeat=3):
    t = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        r = f()
        t.append(time.perf_counter() - t0)
    return min(t), r


def main():
    n = int(os.environ.get("FATIGUE_N", 10_000_000))
    x = np.cumsum(np.random.default_rng(2026).normal(size=n))
    w = (x.max() - x.min()) / 98.0
    off = x.min() - w
    classes = (100, w, off)
    sd, nd, k = 10.0 * w, 1e6, 5.0
    print(f"fatigue: {n} samples, load {os.getloadavg()[0]:.2f}")
    rows = []
    t_raw, d_raw = best(lambda: envsim.damage(x, k=k, sd=sd, nd=nd)["damage"])
    t_cls, d_cls = best(lambda: envsim.damage(x, k=k, sd=sd, nd=nd, classes=classes)["damage"])
    rows.append(("envsim (floats)", t_raw, d_raw))
    rows.append(("envsim (100 classes)", t_cls, d_cls))
    try:
        import rfcnt

        def rf():
            r = rfcnt.rfc(
                x, class_width=w, class_count=100, class_offset=off, hysteresis=0.0,
                residual_method=rfcnt.ResidualMethod.HALFCYCLES, spread_damage=0,
                wl=dict(sx=sd, nx=nd, k=k, k2=k, sd=0, nd=np.inf),
            )
            return r["damage"]

        t_rf, d_rf = best(rf)
        rows.append(("rfcnt (100 classes)", t_rf, d_rf))
    except ImportError:
        t_rf = None
        print("rfcnt: not installed")
    try:
        import fatpack

        def fp():
            ranges = fatpack.find_rainflow_ranges(x, k=100)
            return np.sum((ranges / 2 / sd) ** k / nd)

        # The same samples, unscaled (a few seconds).
        t_fp, d_fp = best(fp, repeat=1)
        rows.append(("fatpack (k=100 classes)", t_fp, None))
    except ImportError:
        t_fp = None
        print("fatpack: not installed")
    # The floor of any count: one pass that only reads the array (numpy's max).
    t_read, _ = best(lambda: x.max(), repeat=5)
    rows.append(("a pass that only reads the samples (x.max())", t_read, None))
    print(f"{'':44s} {'ns/sample':>10s} {'damage':>14s}")
    for name, t, d in rows:
        print(f"{name:44s} {t / n * 1e9:10.2f} {'' if d is None else f'{d:14.6e}'}")
    if t_rf:
        print(f"envsim vs rfcnt, same classes: {t_rf / t_cls:.1f}x (floats: {t_rf / t_raw:.1f}x); target >= 3x")
    if t_fp:
        verdict = "PASS" if t_fp / t_cls >= 100 else "FAIL"
        print(
            f"envsim vs fatpack, same 100 classes: {t_fp / t_cls:.0f}x; target >= 100x: {verdict} "
            f"(the read-only floor would be {t_fp / t_read:.0f}x; envsim costs {t_cls / t_read:.1f} reads)"
        )
    cli(x)


def cli(x):
    exe = os.environ.get("ENVSIM_BIN", "envsim")
    gen = os.path.join(os.path.dirname(os.path.abspath(__file__)), "fatigue_stream.py")
    with tempfile.TemporaryDirectory() as d:
        for rows in map(int, os.environ.get("FATIGUE_CSV_ROWS", "1000000,10000000").split(",")):
            path = os.path.join(d, f"walk{rows}.csv")
            if rows <= len(x):
                with open(path, "w") as f:
                    f.write("fz\n")
                    np.savetxt(f, x[:rows], fmt="%.17g")
            else:
                # Longer than the walk in memory: the stream generator's walk
                # (about 2 GB at 10**8 rows), deleted with the directory.
                with open(path, "wb") as f:
                    subprocess.run([sys.executable, gen, str(rows)], stdout=f, check=True)
            # Peak RSS by /usr/bin/time (the rusage of a child forked from this
            # process would count the parent's pages copied before exec).
            cmd = [exe, "damage", path, "--column", "fz", "--k", "5", "--sd", "1", "--nd", "1e6"]
            t0 = time.perf_counter()
            r = subprocess.run(
                ["/usr/bin/time", "-f", "%M"] + cmd, capture_output=True, text=True, check=True
            )
            t = time.perf_counter() - t0
            rss = int(r.stderr.strip().splitlines()[-1]) / 1024
            size = os.path.getsize(path) / 1e9
            os.remove(path)
            print(f"CLI envsim damage, {rows:>9d} rows ({size:.2f} GB CSV): {t:6.2f} s, {t / rows * 1e9:6.1f} ns/row, peak RSS {rss:.1f} MB")
            sys.stdout.flush()
    for rows in os.environ.get("FATIGUE_PIPE_ROWS", "1000000,10000000").split(","):
        rows = int(rows)
        gen_p = subprocess.Popen([sys.executable, gen, str(rows)], stdout=subprocess.PIPE)
        t0 = time.perf_counter()
        r = subprocess.run(
            ["/usr/bin/time", "-f", "%M", exe, "damage", "-", "--column", "fz", "--k", "5", "--sd", "1", "--nd", "1e6"],
            stdin=gen_p.stdout, capture_output=True, text=True, check=True,
        )
        gen_p.stdout.close()
        gen_p.wait()
        t = time.perf_counter() - t0
        rss = int(r.stderr.strip().splitlines()[-1]) / 1024
        print(f"CLI envsim damage -, {rows:>9d} rows piped: {t:6.2f} s, peak RSS {rss:.1f} MB; {r.stdout.strip()}")
        sys.stdout.flush()


if __name__ == "__main__":
    main()
