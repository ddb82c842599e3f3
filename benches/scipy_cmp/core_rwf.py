"""The Rust core (`target/release/examples/timing`, RWF only) against
`scipy.ndimage.grey_dilation` on the same 10⁶-sample ISO road at dx = 1 mm
(627 taps), alternating, 3 rounds; needs no wheel. Prints the load average.

Usage: python benches/scipy_cmp/core_rwf.py   (a Python with numpy and scipy)
Build first: cargo build --release -p envsim-envelope --example timing
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from scipy_cmp.envelope import iso_road, scipy_rwf  # noqa: E402

N, DX, R = 1_000_000, 0.001, 0.3135
EXE = Path(__file__).resolve().parents[2] / "target" / "release" / "examples" / "timing"


def main() -> None:
    if not EXE.exists():
        raise SystemExit(f"{EXE} not found: cargo build --release -p envsim-envelope --example timing")
    z = iso_road(N, DX)
    with tempfile.NamedTemporaryFile(suffix=".f64") as f:
        np.ascontiguousarray(z, dtype="<f8").tofile(f.name)
        print("load average", os.getloadavg())
        for _ in range(3):
            best = min(_timed(lambda: scipy_rwf(z, DX, R)) for _ in range(2))
            out = subprocess.run(
                [str(EXE), str(N), str(DX), f.name],
                env=dict(os.environ, TIMING_MODELS="rwf"),
                capture_output=True,
                text=True,
                check=True,
            ).stdout
            line = next(ln for ln in out.splitlines() if ln.startswith("rwf"))
            core = float(line.split("ns/sample")[0].split()[-1])
            gd = best * 1e9 / N
            print(f"grey_dilation {gd:.0f} ns/sample, core {core:.1f} ns/sample: {gd / core:.1f}x")
        print("load average", os.getloadavg())


def _timed(f) -> float:
    t = time.perf_counter()
    f()
    return time.perf_counter() - t


if __name__ == "__main__":
    main()
