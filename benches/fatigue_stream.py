"""A random-walk CSV of N rows (column `fz`) written to standard output in
chunks, for piping into `envsim damage -` / `envsim rainflow -` at any
length without a file (the CLI's flat memory at 10**8 rows):

    python benches/fatigue_stream.py 100000000 \\
      | /usr/bin/time -v envsim damage - --column fz --k 5 --sd 1 --nd 1e6

Deterministic (seed 2026); memory: one chunk of 10**6 values.
"""

import sys

import numpy as np


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 1_000_000
    rng = np.random.default_rng(2026)
    out = sys.stdout.buffer
    out.write(b"fz\n")
    x0 = 0.0
    chunk = 1_000_000
    for start in range(0, n, chunk):
        m = min(chunk, n - start)
        x = x0 + np.cumsum(rng.normal(size=m))
        x0 = float(x[-1])
        out.write(("\n".join(map(repr, x.tolist())) + "\n").encode())
    out.flush()


if __name__ == "__main__":
    main()
