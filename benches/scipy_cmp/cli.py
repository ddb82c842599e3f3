"""`envsim filter` end to end on a large CSV, against pandas + scipy.

* 3e6-row x,z CSV (ISO 8608 class D at 1 mm, 6 decimals as a profilometer
  writes): `envsim filter big.csv --model rwf -o out.csv` against pandas
  read_csv + scipy grey_dilation (+ np.gradient for beta) + DataFrame.to_csv.
  Target: >= 5x.
* `--model rwf` vs `--model scp` on the same file: the filter must not be the
  bottleneck. Target: rwf <= 1.5x scp, i.e. the printed ratio >= 0.67.
* The I/O floor (`crates/cli/examples/io_floor.rs`: read x,z with csv +
  fast-float2, check x increases uniformly, write x,z,w,beta with w = z,
  beta = 0 with ryu through a 64 KiB BufWriter) against `envsim filter
  --model scp` and `--model dec` with `--threads 1` on issue 24's road
  (`envsim road iso8608 --class C --length 15000 --dx 0.005 --seed 3`, 3e6
  rows with 17-digit heights, what benches/floor_pairs.py runs), all
  writing through standard output to a file; medians of 5 interleaved runs,
  wall and CPU time. Targets: scp <= 1.10x the floor, dec <= 1.25x (printed
  as floor / envsim, so >= 0.909 and >= 0.800); `--threads 2` >= 1.6x one
  thread. Beside them, for information: the floor with `--zmij` (the
  formatter the CLI uses: the same bytes, about twice as fast as ryu), and
  the machine's own two-core ceiling, two one-thread runs started at once.
* Peak RSS (os.wait4 on the child) at 1e6 vs 3e6 rows: must not grow with the
  file (the ratio column is RSS(1e6) / RSS(3e6); printed in MB).

The binary is $ENVSIM_BIN, or target/release/envsim of this checkout.
"""

from __future__ import annotations

import os
import statistics
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np

from scipy_cmp.envelope import iso_road, scipy_rwf

REPO = Path(__file__).resolve().parents[2]


def envsim_bin() -> str:
    b = os.environ.get("ENVSIM_BIN") or str(REPO / "target" / "release" / "envsim")
    if not Path(b).exists():
        raise SystemExit(f"envsim binary not found at {b}: cargo build --release, or set ENVSIM_BIN")
    return b


def write_csv(path: Path, n: int, dx: float) -> None:
    z = iso_road(n, dx)
    x = np.arange(n) * dx
    with open(path, "w") as f:
        f.write("x,z\n")
        # Chunked to keep the generator's own memory small.
        for s in range(0, n, 500_000):
            block = np.column_stack([x[s : s + 500_000], z[s : s + 500_000]])
            np.savetxt(f, block, fmt=["%.3f", "%.6f"], delimiter=",")


def floor_bin() -> str:
    b = os.environ.get("ENVSIM_FLOOR") or str(REPO / "target" / "release" / "examples" / "io_floor")
    if not Path(b).exists():
        raise SystemExit(f"io_floor not found at {b}: cargo build --release --example io_floor")
    return b


def run_child(args: list[str], stdout: Path | None = None) -> tuple[float, float]:
    """Wall time (s) and peak RSS (MB) of one run.

    The RSS comes from /usr/bin/time -f %M when present (a child forked from
    this big Python process would report the parent's pages in ru_maxrss).
    """
    with tempfile.NamedTemporaryFile("r", suffix=".rss") as rss:
        cmd = (["/usr/bin/time", "-f", "%M", "-o", rss.name] if Path("/usr/bin/time").exists() else []) + args
        t0 = time.perf_counter()
        sink = open(stdout, "wb") if stdout is not None else subprocess.DEVNULL
        try:
            p = subprocess.run(cmd, stdout=sink, stderr=subprocess.PIPE)
        finally:
            if stdout is not None:
                sink.close()
        dt = time.perf_counter() - t0
        if p.returncode != 0:
            raise SystemExit(f"{' '.join(args)} failed: {p.stderr.decode()}")
        text = Path(rss.name).read_text().strip().splitlines()
        kb = float(text[-1]) if text else float("nan")
    return dt, kb / 1024.0


def best(fn, repeat: int = 3):
    out = [fn() for _ in range(repeat)]
    return min(o[0] for o in out), max(o[1] for o in out)


def run(report, quick: bool = False) -> None:
    import pandas as pd

    exe = envsim_bin()
    n_big = 300_000 if quick else 3_000_000
    n_small = n_big // 3
    dx = 0.001
    with tempfile.TemporaryDirectory() as d:
        big, small, out = Path(d) / "big.csv", Path(d) / "small.csv", Path(d) / "out.csv"
        write_csv(big, n_big, dx)
        write_csv(small, n_small, dx)

        _, rss_small = best(lambda: run_child([exe, "filter", str(small), "--model", "rwf", "-o", str(out)]))
        t_scp, _ = best(lambda: run_child([exe, "filter", str(big), "--model", "scp", "-o", str(out)]))
        t_dec, _ = best(lambda: run_child([exe, "filter", str(big), "--model", "dec", "-o", str(out)]))
        t_rwf, rss_big = best(lambda: run_child([exe, "filter", str(big), "--model", "rwf", "-o", str(out)]))
        # The I/O floor and the one-thread filters, all writing through
        # standard output to a file, interleaved so that the load of the
        # shared machine hits them alike; medians of 5 (benches/floor_pairs.py).
        import floor_pairs

        floor = floor_bin()
        one = ["--threads", "1"]
        # Issue 24's road: ISO 8608 class C at 5 mm as `envsim road` writes
        # it (17-digit heights), 3e6 rows (3e5 with --quick).
        iso = Path(d) / "iso-c.csv"
        length = "1500" if quick else "15000"
        subprocess.run([exe, "road", "iso8608", "--class", "C", "--length", length, "--dx", "0.005",
                        "--seed", "3", "-q", "-o", str(iso)], check=True)
        n_iso = sum(1 for _ in open(iso)) - 1
        runs = {"floor": [], "floorz": [], "scp": [], "dec": [], "dec2": []}
        both = []
        for _ in range(5):
            runs["floor"].append(floor_pairs.run([floor, str(iso)], out))
            runs["floorz"].append(floor_pairs.run([floor, str(iso), "--zmij"], out))
            runs["scp"].append(floor_pairs.run([exe, "filter", str(iso), "--model", "scp", *one, "-q"], out))
            runs["dec"].append(floor_pairs.run([exe, "filter", str(iso), "--model", "dec", *one, "-q"], out))
            runs["dec2"].append(floor_pairs.run([exe, "filter", str(iso), "--model", "dec", "--threads", "2", "-q"], out))
            # The machine's two-core ceiling: two one-thread runs at once.
            t0 = time.perf_counter()
            with open(out, "wb") as s1, open(Path(d) / "out2.csv", "wb") as s2:
                cmd = [exe, "filter", str(iso), "--model", "dec", *one, "-q"]
                ps = [subprocess.Popen(cmd, stdout=s) for s in (s1, s2)]
                assert all(p.wait() == 0 for p in ps)
            both.append(time.perf_counter() - t0)
        med = {k: (statistics.median(w for w, _ in v), statistics.median(c for _, c in v)) for k, v in runs.items()}

        # Same numbers as the reference (spot check of w on the envsim output).
        env_out = pd.read_csv(out)

        def reference() -> None:
            df = pd.read_csv(big)
            z = df["z"].to_numpy()
            w = scipy_rwf(z, dx, 0.3135)
            df["w"] = w
            df["beta"] = np.gradient(w, dx)
            df.to_csv(Path(d) / "ref.csv", index=False)

        t0 = time.perf_counter()
        reference()
        t_ref = time.perf_counter() - t0
        # A second run only for the short case (the reference is slow).
        if quick:
            t0 = time.perf_counter()
            reference()
            t_ref = min(t_ref, time.perf_counter() - t0)
        ref = pd.read_csv(Path(d) / "ref.csv")
        rwf_out = subprocess.run([exe, "filter", str(big), "--model", "rwf"], check=True, capture_output=True).stdout
        got = np.loadtxt(rwf_out.decode().splitlines()[1:1001], delimiter=",")
        assert np.allclose(got[:, 2], ref["w"].to_numpy()[:1000], rtol=0, atol=1e-12), "CLI w differs from scipy"
        assert len(env_out) == n_iso

    report.row("cli", f"filter --model rwf, {n_big:.0e} rows CSV", t_rwf, "pandas+scipy+to_csv", t_ref, ">= 5x")
    report.row("cli", f"filter --model dec, {n_big:.0e} rows CSV", t_dec, "pandas+scipy rwf+to_csv", t_ref, "(info)")
    report.row("cli", "rwf cost vs scp (same file)", t_rwf, "envsim filter --model scp", t_scp, ">= 0.67x (rwf <= 1.5x scp)")
    for model, target in (("scp", 1.10), ("dec", 1.25)):
        for i, what in ((0, "wall"), (1, "CPU")):
            report.row("cli", f"filter --model {model} --threads 1, ISO C {n_iso:.0e} rows, {what}", med[model][i],
                       f"io_floor ({what}, median of 5)", med["floor"][i],
                       f">= {1 / target:.3f}x ({model} <= {target:.2f}x floor)")
    for model in ("scp", "dec"):
        report.row("cli", f"filter --model {model} --threads 1, ISO C {n_iso:.0e} rows, CPU", med[model][1],
                   "io_floor --zmij (CPU, median of 5)", med["floorz"][1], "(info: the floor with the CLI's formatter)")
    report.row("cli", f"filter --model dec --threads 2, ISO C {n_iso:.0e} rows, wall", med["dec2"][0],
               "filter --model dec --threads 1", med["dec"][0], ">= 1.6x")
    # Two one-thread runs at once against one alone: the work of two in the
    # wall time of the pair, as a ratio to one (the most two cores give now).
    report.row("cli", "two --threads 1 dec runs at once (2 x work / wall)", statistics.median(both) / 2,
               "filter --model dec --threads 1", med["dec"][0], "(info: the machine's two-core ceiling)")
    report.row("cli", f"peak RSS: {n_big:.0e} rows (vs {n_small:.0e})", rss_big, f"RSS at {n_small:.0e} rows",
               rss_small, "~1.0x (bounded)", unit="MB")
