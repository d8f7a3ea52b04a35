"""`compare-fidelity`: one deck, several rungs, one manoeuvre; and the tyre rig.

    compare-fidelity [DECK] [--manoeuvre NAME] [--param KEY=VALUE ...] [--fidelity LIST] [--out DIR]
    compare-fidelity tyre [FILE] [--out DIR]
    compare-fidelity kc [DECK] [--fidelity LIST] [--out DIR]
    compare-fidelity regress [--update] [--baselines DIR] [--plots DIR]

Bad input exits with status 2 and one line naming the file or option, the key and what was
expected. A run that fails numerically is reported (when and why), the other rungs' results
are still written, and the exit status is 1.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

SUBCOMMANDS = ("tyre", "kc", "regress")


def _parse_params(items: list[str]) -> dict:
    params = {}
    for item in items or []:
        if "=" not in item:
            raise ValueError(f"--param {item!r}: expected KEY=VALUE")
        key, value = item.split("=", 1)
        try:
            params[key.strip()] = float(value)
        except ValueError:
            raise ValueError(f"--param {key.strip()}: expected a number, got {value!r}") from None
    return params


def _compare_parser() -> argparse.ArgumentParser:
    from manoeuvres import CATALOGUE
    from models import rungs

    p = argparse.ArgumentParser(
        prog="compare-fidelity",
        description="Build one vehicle deck at several levels of model fidelity, run a "
                    "manoeuvre on each and report the handling metrics, their deviation from "
                    "the linkage model, and the cost.",
        epilog="Other commands: 'compare-fidelity tyre [FILE]' plots a tyre property file's "
               "characteristics; 'compare-fidelity kc [DECK]' runs the virtual kinematics and "
               "compliance rig; 'compare-fidelity regress' checks the committed baselines "
               "(see their --help).")
    p.add_argument("deck", nargs="?", default="sedan",
                   help="vehicle deck: a YAML file or the name of a shipped deck (default: sedan)")
    p.add_argument("--manoeuvre", "-m", default="step_steer", choices=sorted(CATALOGUE),
                   help="manoeuvre to run (default: step_steer)")
    p.add_argument("--param", "-p", action="append", metavar="KEY=VALUE", default=[],
                   help="manoeuvre parameter, repeatable (e.g. -p speed_kmh=80 -p handwheel_deg=40)")
    p.add_argument("--fidelity", "-f", default="all", metavar="LIST",
                   help=f"comma-separated rungs or 'all' (available: {', '.join(rungs())})")
    p.add_argument("--deck-param", action="append", metavar="KEY.PATH=VALUE", default=[],
                   help="override a deck value before validation (e.g. body.mass=1600)")
    p.add_argument("--road-mu", type=float, default=1.0, metavar="MU",
                   help="road friction scale on the tyres' UMIN/UMAX (default 1: dry)")
    p.add_argument("--transient-tyres", action="store_true",
                   help="tyre slips as first-order states with the relaxation lengths")
    p.add_argument("--step", type=float, default=None, metavar="SECONDS",
                   help="integration time step (default: 0.005)")
    p.add_argument("--out", "-o", type=Path, default=None,
                   help="output folder (default: results/<deck>/<manoeuvre>/)")
    p.add_argument("--quiet", "-q", action="store_true", help="no progress messages")
    return p


def _tyre_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="compare-fidelity tyre",
        description="Tyre test rig: Fy against slip angle and Fx against slip ratio at several "
                    "loads and road friction levels, and Fy against Fz at fixed slip angles.")
    p.add_argument("file", nargs="?", default=None,
                   help="tyre property file (.tir or .yaml); default: the sedan deck's tyre")
    p.add_argument("--out", "-o", type=Path, default=Path("results") / "tyre",
                   help="output folder (default: results/tyre/)")
    return p


def _kc_parser() -> argparse.ArgumentParser:
    from fidelity.kc import RIG_RUNGS

    p = argparse.ArgumentParser(
        prog="compare-fidelity kc",
        description="Virtual kinematics and compliance rig: the body held, the wheel pads moved "
                    "in parallel bump and in roll; writes K&C tables, the rig's figures against "
                    "the analytic hardpoint kinematics, and plots.")
    p.add_argument("deck", nargs="?", default="sedan",
                   help="vehicle deck: a YAML file or a shipped deck's name (default: sedan)")
    p.add_argument("--fidelity", "-f", default="linkage", metavar="LIST",
                   help=f"comma-separated rungs or 'all' (of {', '.join(RIG_RUNGS)}; default linkage)")
    p.add_argument("--out", "-o", type=Path, default=None,
                   help="output folder (default: results/<deck>/kc/)")
    return p


def _kc(argv) -> int:
    from fidelity.deck import DeckError, load_deck
    from fidelity.derive import derive
    from fidelity.kc import RIG_RUNGS, run_kc, write_kc

    args = _kc_parser().parse_args(argv)
    try:
        deck = load_deck(args.deck)
        derive(deck)
        chosen = list(RIG_RUNGS) if args.fidelity == "all" else [
            f.strip() for f in args.fidelity.split(",") if f.strip()]
        for f in chosen:
            if f not in RIG_RUNGS:
                raise ValueError(f"--fidelity {f!r}: expected one of {', '.join(RIG_RUNGS)} or 'all'")
    except (DeckError, ValueError) as exc:
        return _fail(str(exc))
    results = {}
    for rung in chosen:
        print(f"K&C rig: {rung} ...", file=sys.stderr, flush=True)
        results[rung] = run_kc(deck, rung)
    out = args.out or Path("results") / deck.name / "kc"
    written = write_kc(deck, results, out)
    from fidelity.kc import analytic_summary
    keys = ("wheel_rate_N_per_m", "motion_ratio", "roll_stiffness_Nm_per_rad",
            "roll_centre_height_m", "camber_gain_deg_per_m", "bump_steer_deg_per_m",
            "camber_to_ground_in_2deg_roll_deg", "lateral_compliance_steer_deg_per_kN",
            "lateral_compliance_camber_deg_per_kN", "lateral_compliance_mm_per_kN")
    for axle in ("front", "rear"):
        analytic = analytic_summary(deck, axle)
        title = f"{deck.name}, {axle} axle"
        print(f"\n{title:<36}" + "".join(f"{r:>16}" for r in chosen) + f"{'analytic':>16}")
        for k in keys:
            values = [results[r][axle].summary.get(k, float("nan")) for r in chosen]
            values.append(analytic.get(k, float("nan")))
            # Round-off of exact zeros (no camber change on the lumped mass) prints as 0.
            print(f"{k:<36}" + "".join(f"{(0.0 if abs(v) < 1e-6 else v):>16.4g}" for v in values))
    print(f"\nwrote {len(written)} files to {out}/")
    return 0


def _regress(argv) -> int:
    from fidelity.regression import CASES, run_regression

    p = argparse.ArgumentParser(
        prog="compare-fidelity regress",
        description="Run the regression cases on every rung, compare metrics and channels with "
                    f"the committed baselines ({', '.join(c[0] for c in CASES)}) and plot the "
                    "current runs over them. Exit status 1 on a regression.")
    p.add_argument("--update", action="store_true",
                   help="write the current numbers as the new baselines")
    p.add_argument("--baselines", type=Path, default=Path("results") / "baselines",
                   help="baseline folder (default: results/baselines/)")
    p.add_argument("--plots", type=Path, default=Path("results") / "plots",
                   help="plot folder (default: results/plots/)")
    args = p.parse_args(argv)
    progress = lambda msg: print(msg, file=sys.stderr, flush=True)  # noqa: E731
    cases = run_regression(args.baselines, args.plots, update=args.update, progress=progress)
    failed = False
    for case in cases:
        if case.problems:
            failed = True
            print(f"{case.name}: REGRESSION")
            for line in case.problems:
                print(f"  {line}")
        else:
            print(f"{case.name}: {'baseline written' if args.update else 'matches the baseline'}")
    print(f"plots in {args.plots}/")
    return 1 if failed else 0


def _fail(message: str) -> int:
    print(f"compare-fidelity: error: {message}", file=sys.stderr)
    return 2


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv and argv[0] == "tyre":
        return _tyre(argv[1:])
    if argv and argv[0] == "kc":
        return _kc(argv[1:])
    if argv and argv[0] == "regress":
        return _regress(argv[1:])
    return _compare(argv)


def _tyre(argv) -> int:
    from tyres import TyreFileError, load_tyre
    from tyres.rig import run_rig

    args = _tyre_parser().parse_args(argv)
    if args.file is None:
        from fidelity.deck import DeckError, load_deck
        try:
            path = load_deck("sedan").tyre_file
        except DeckError as exc:
            return _fail(str(exc))
    else:
        path = Path(args.file)
    try:
        tyre = load_tyre(path)
    except TyreFileError as exc:
        return _fail(str(exc))
    written = run_rig(tyre, path.stem, args.out)
    for f in written:
        print(f)
    return 0


def _compare(argv) -> int:
    from fidelity.compare import format_table, run_comparison, write_outputs
    from fidelity.deck import DeckError, load_deck
    from fidelity.derive import derive
    from fidelity.simulate import DEFAULT_STEP
    from manoeuvres import make
    from models import rungs

    args = _compare_parser().parse_args(argv)
    try:
        deck_overrides = {}
        for item in args.deck_param:
            if "=" not in item:
                raise ValueError(f"--deck-param {item!r}: expected KEY.PATH=VALUE")
            key, value = item.split("=", 1)
            import yaml
            deck_overrides[key.strip()] = yaml.safe_load(value)
        deck = load_deck(args.deck, deck_overrides)
        derive(deck)       # the hardpoints must make a working linkage before anything runs
        manoeuvre = make(args.manoeuvre, _parse_params(args.param))
        available = rungs()
        chosen = available if args.fidelity == "all" else [f.strip() for f in args.fidelity.split(",") if f.strip()]
        for f in chosen:
            if f not in available:
                raise ValueError(f"--fidelity {f!r}: expected one of {', '.join(available)} or 'all'")
        if not chosen:
            raise ValueError("--fidelity: expected at least one rung")
        if not 0.0 < args.road_mu <= 2.0:
            raise ValueError(f"--road-mu {args.road_mu}: expected 0 < mu <= 2")
        step = DEFAULT_STEP if args.step is None else args.step
        if not 0.0 < step <= 0.02:
            raise ValueError(f"--step {step}: expected 0 < step <= 0.02 s")
    except (DeckError, ValueError) as exc:
        return _fail(str(exc))

    out = args.out or Path("results") / deck.name / manoeuvre.name
    progress = None if args.quiet else (lambda msg: print(msg, file=sys.stderr, flush=True))
    from tyres.contact import FlatRoad
    comp = run_comparison(deck, manoeuvre, chosen, step=step, progress=progress,
                          road=FlatRoad(mu_scale=args.road_mu), transient_tyres=args.transient_tyres)
    written = write_outputs(comp, out)
    print(format_table(comp))
    print(f"\nwrote {len(written)} files to {out}/")
    for rung in comp.failed:
        print(f"compare-fidelity: {rung} failed: {comp.metrics[rung].get('message')}",
              file=sys.stderr)
    return 1 if comp.failed else 0


if __name__ == "__main__":
    sys.exit(main())
