#!/usr/bin/env python3
"""envsim against scipy (and pandas), side by side in one process, on the same data.

Usage: python benches/compare_scipy.py [--quick] [--only envelope,ring,inplane,spectral,cli,iri]

Each section lives in ``benches/scipy_cmp/<section>.py`` and defines
``run(report, quick)``; it times envsim and the reference implementation on the
same inputs with :func:`scipy_cmp.timeit` (best of several repeats) and calls
``report.row(...)``. The table printed at the end gives ratios (reference time
divided by envsim time), which are what the README quotes: absolute times on a
shared machine are noise, ratios measured in one process are not.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys

from floor_pairs import cpu_model  # the CPU model, for the report
from scipy_cmp import timeit  # noqa: F401  (the sections' timer, defined in scipy_cmp/__init__.py)

SECTIONS = ["envelope", "ring", "inplane", "spectral", "cli", "iri"]


class Report:
    """Collects rows: (section, case, envsim seconds, reference name, reference seconds, target)."""

    def __init__(self) -> None:
        self.rows: list[tuple[str, str, float, str, float, str]] = []

    def row(self, section: str, case: str, envsim_s: float, ref_name: str, ref_s: float, target: str = "",
            unit: str = "s") -> None:
        """One comparison; values are seconds (printed in ms), or quantities in ``unit`` (printed as they are)."""
        self.rows.append((section, case, envsim_s, ref_name, ref_s, target))
        scale, shown = (1e3, "ms") if unit == "s" else (1.0, unit)
        print(f"  {section:9s} {case:42s} envsim {envsim_s*scale:10.2f} {shown}   {ref_name:28s} {ref_s*scale:10.2f} {shown}"
              f"   ratio {ref_s/envsim_s:8.2f}x  {target} {verdict(ref_s / envsim_s, target)}", flush=True)

    def table(self) -> str:
        lines = ["| section | case | reference | ratio (reference / envsim) | target |", "|---|---|---|---|---|"]
        for section, case, es, rn, rs, target in self.rows:
            lines.append(f"| {section} | {case} | {rn} | {rs/es:.2f}x | {target} {verdict(rs / es, target)} |")
        return "\n".join(lines)


def verdict(ratio: float, target: str) -> str:
    """PASS or FAIL for a target that starts with ``>= N`` (the ratio, reference
    time / envsim time, at least N); nothing for the other targets."""
    parts = target.split()
    if len(parts) >= 2 and parts[0] == ">=":
        try:
            need = float(parts[1].rstrip("x"))
        except ValueError:
            return ""
        return "PASS" if ratio >= need else "FAIL"
    return ""


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="smaller sizes, for a smoke run")
    ap.add_argument("--only", default=",".join(SECTIONS), help="comma-separated sections")
    args = ap.parse_args()
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    report = Report()
    print(f"CPU: {cpu_model()}, {os.cpu_count()} cores; load average {os.getloadavg()[0]:.2f} at the start", flush=True)
    for name in args.only.split(","):
        name = name.strip()
        try:
            mod = importlib.import_module(f"scipy_cmp.{name}")
        except ModuleNotFoundError as e:
            print(f"section {name}: not available ({e})", file=sys.stderr)
            continue
        print(f"[{name}]", flush=True)
        mod.run(report, args.quick)
    print()
    print(f"CPU: {cpu_model()}, {os.cpu_count()} cores; load average {os.getloadavg()[0]:.2f} at the end")
    print(report.table())
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
