"""Benchmark: real-time factor of each rung on the 6 s step steer at 100 km/h.

    python benchmarks/bench_rtf.py [--repeat N] [--step S] [--bushings 8e6,1.5e6,300,30]

Prints, per registered rung, the best of N runs: wall time of the whole run (build, static
equilibrium, solve), solver-loop time and real-time factor (simulated s per wall s). The
targets are the issues' (issue 13: the simple rungs >= 50x, the linkage >= 30x on 2 cores).
"""
from __future__ import annotations

import argparse
import platform

from fidelity.deck import load_deck
from fidelity.simulate import DEFAULT_STEP, simulate
from manoeuvres.step_steer import StepSteer
from models import rungs


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--step", type=float, default=DEFAULT_STEP)
    parser.add_argument("--bushings", metavar="RADIAL,AXIAL,CONICAL,TORSIONAL", default=None,
                        help="put the linkage's arm pivots on bushings (N/m, N/m, N m/rad, N m/rad)")
    args = parser.parse_args()
    deck = load_deck("sedan")
    if args.bushings:
        from dataclasses import replace
        from fidelity.deck import Bushings
        b = Bushings(*(float(v) for v in args.bushings.split(",")))
        deck = replace(deck, front=replace(deck.front, bushings=b), rear=replace(deck.rear, bushings=b))
    manoeuvre = StepSteer(speed_kmh=100.0, handwheel_deg=20.0, end_s=6.0)
    print(f"step steer 20 deg, 100 km/h, 6 s, step {args.step * 1000:g} ms, best of {args.repeat}; "
          f"{platform.processor() or platform.machine()}, Python {platform.python_version()}")
    print(f"{'rung':<16}{'dof':>5}{'wall s':>9}{'solve s':>9}{'RTF':>8}")
    for rung in rungs():
        best = None
        for _ in range(args.repeat):
            r = simulate(deck, rung, manoeuvre, step=args.step)
            if best is None or r.meta["wall_time_s"] < best.meta["wall_time_s"]:
                best = r
        m = best.meta
        print(f"{rung:<16}{m['dof']:>5}{m['wall_time_s']:>9.3f}{m['solve_time_s']:>9.3f}"
              f"{m['real_time_factor']:>7.1f}x"
              + ("" if best.ok else f"  FAILED: {m['message']}"))


if __name__ == "__main__":
    main()
