#!/usr/bin/env python3
"""`envsim filter --threads 1` against the I/O floor (`crates/cli/examples/io_floor.rs`).

Usage: python3 benches/floor_pairs.py [--rows 3000000] [--pairs 5] [--models scp,dec]
       [--threads 1 | --threads 1,2] [ROAD.csv]

The floor runs twice: as issue 24 defines it (ryu) and with `--zmij` (the
formatter the CLI uses, about twice as fast; the same bytes): the targets are
against the first, the last column is the CPU time against the second.

With `--threads 1,2` every model runs with both, interleaved, and the
wall-time ratio of one thread to two is printed against issue 24's
target (>= 1.6x), beside the machine's own ceiling measured in the same
run: two one-thread runs started at once, each writing its own file (the
work of two runs in one wall time, as a ratio to one run alone).

Without ROAD.csv the road of issue 24 is made first
(`envsim road iso8608 --class C --length 15000 --dx 0.005 --seed 3`, 3·10⁶ rows).
Every program writes through its standard output to a file. The runs are
interleaved (floor, scp, dec, floor, scp, dec, ...), so that the load of a
shared machine hits them alike, and the medians of CPU time (user + system,
from wait4) and of wall time are printed, with the ratio to the floor and the
load average before and after. Binaries: $ENVSIM_BIN (default
target/release/envsim) and $ENVSIM_FLOOR (target/release/examples/io_floor):
`cargo build --release -p envsim-cli --bin envsim --example io_floor`.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
TARGETS = {"scp": 1.10, "dec": 1.25}


def exe(var: str, rel: str) -> str:
    b = os.environ.get(var) or str(REPO / rel)
    if not Path(b).exists():
        raise SystemExit(f"{b} not found: cargo build --release -p envsim-cli --bin envsim --example io_floor")
    return b


def run(args: list[str], out: Path) -> tuple[float, float]:
    """(wall s, CPU s) of one run writing its standard output to `out`."""
    with open(out, "wb") as sink:
        t0 = time.perf_counter()
        p = subprocess.Popen(args, stdout=sink, stderr=subprocess.PIPE)
        _, status, ru = os.wait4(p.pid, 0)
        wall = time.perf_counter() - t0
        err = p.stderr.read().decode() if p.stderr else ""
        if p.stderr:
            p.stderr.close()
    if os.waitstatus_to_exitcode(status) != 0:
        raise SystemExit(f"{' '.join(args)} failed: {err}")
    return wall, ru.ru_utime + ru.ru_stime


def cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return "unknown"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("road", nargs="?", help="an x,z CSV (default: the issue's 3e6-row ISO road)")
    ap.add_argument("--pairs", type=int, default=5)
    ap.add_argument("--models", default="scp,dec")
    ap.add_argument("--threads", default="1")
    args = ap.parse_args()
    envsim, floor = exe("ENVSIM_BIN", "target/release/envsim"), exe("ENVSIM_FLOOR", "target/release/examples/io_floor")
    models = [m for m in args.models.split(",") if m]
    with tempfile.TemporaryDirectory() as d:
        road = Path(args.road) if args.road else Path(d) / "road.csv"
        if not args.road:
            subprocess.run([envsim, "road", "iso8608", "--class", "C", "--length", "15000", "--dx", "0.005",
                            "--seed", "3", "-q", "-o", str(road)], check=True)
        out = Path(d) / "out.csv"
        load0 = os.getloadavg()
        threads = [t for t in args.threads.split(",") if t]
        keys = [(m, t) for m in models for t in threads]
        runs: dict = {k: [] for k in ["floor", "floor_zmij", *keys]}
        both = []
        for _ in range(args.pairs):
            runs["floor"].append(run([floor, str(road)], out))
            runs["floor_zmij"].append(run([floor, str(road), "--zmij"], out))
            for m, t in keys:
                runs[(m, t)].append(run([envsim, "filter", str(road), "--model", m, "--threads", t, "-q"], out))
            if "1" in threads and "2" in threads:
                # The machine's own two-core ceiling, in the same round: two
                # one-thread runs of the first model started at once, each
                # writing its own file.
                t0 = time.perf_counter()
                with open(out, "wb") as s1, open(Path(d) / "out2.csv", "wb") as s2:
                    cmd = [envsim, "filter", str(road), "--model", models[0], "--threads", "1", "-q"]
                    ps = [subprocess.Popen(cmd, stdout=s) for s in (s1, s2)]
                    if any(p.wait() != 0 for p in ps):
                        raise SystemExit("two runs at once failed")
                both.append(time.perf_counter() - t0)
        load1 = os.getloadavg()
    med = {k: (statistics.median(w for w, _ in v), statistics.median(c for _, c in v)) for k, v in runs.items()}
    print(f"CPU: {cpu_model()}, {os.cpu_count()} cores; load average {load0[0]:.2f} before, {load1[0]:.2f} after")
    print(f"{args.pairs} interleaved runs, medians; --threads {args.threads}")
    print("| program | wall | CPU | wall / floor | CPU / floor | target | CPU / zmij floor |")
    print("|---|---|---|---|---|---|---|")
    fw, fc = med["floor"]
    zc = med["floor_zmij"][1]
    print(f"| io_floor (ryu) | {fw*1e3:.0f} ms | {fc*1e3:.0f} ms | 1 | 1 | | {fc/zc:.2f}x |")
    zw = med["floor_zmij"][0]
    print(f"| io_floor --zmij | {zw*1e3:.0f} ms | {zc*1e3:.0f} ms | {zw/fw:.2f}x | {zc/fc:.2f}x | | 1 |")
    for m, th in keys:
        w, c = med[(m, th)]
        t = TARGETS.get(m) if th == "1" else None
        verdict = ("PASS" if max(w / fw, c / fc) <= t else "FAIL") if t else ""
        print(f"| filter --model {m} --threads {th} | {w*1e3:.0f} ms | {c*1e3:.0f} ms | {w/fw:.2f}x | {c/fc:.2f}x | "
              f"{'<= %.2fx (wall and CPU) %s' % (t, verdict) if t else ''} | {c/zc:.2f}x |")
    if "1" in threads and "2" in threads:
        for m in models:
            r = med[(m, "1")][0] / med[(m, "2")][0]
            print(f"filter --model {m}: --threads 1 / --threads 2 wall {r:.2f}x  >= 1.6x {'PASS' if r >= 1.6 else 'FAIL'}")
        ceil = 2 * med[(models[0], "1")][0] / statistics.median(both)
        print(f"the machine's ceiling: two --threads 1 runs of --model {models[0]} at once did {ceil:.2f}x "
              f"the work of one in the same wall time (median of {len(both)})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
