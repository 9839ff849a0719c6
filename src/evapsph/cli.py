"""Command line: ``evapsph run | cases | fluids | show-config | validate | plot | sweep | clock-study | reference | paper``.

Errors in the input (unknown keys, wrong types, unphysical values, missing files) print
one line naming the key and the fix and exit with status 2, before anything is written.
A run that goes unstable, or fails on an error it did not foresee, exits with status 3
and keeps what it had written.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path


def _threading_defaults() -> None:
    """Unless the user chose a threading layer, use OpenMP with a bounded spin: threads
    spin ~0.1 ms between the back-to-back parallel loops of a step, then sleep, so an
    idle or shared machine is not held (benchmarks/README.md compares the settings)."""
    import os

    if "NUMBA_THREADING_LAYER" not in os.environ:
        os.environ["NUMBA_THREADING_LAYER"] = "omp"
        if "OMP_WAIT_POLICY" not in os.environ:
            # an explicit GOMP_SPINCOUNT would override the user's OMP_WAIT_POLICY=passive
            os.environ.setdefault("GOMP_SPINCOUNT", "100000")


def parser() -> argparse.ArgumentParser:
    """The command line's parser: every subcommand and its options."""
    p = argparse.ArgumentParser(prog="evapsph", description="2D multiphase SPH for evaporating droplets")
    sub = p.add_subparsers(dest="command", required=True)

    r = sub.add_parser("run", help="run a built-in case or a TOML case file")
    r.add_argument("case", nargs="?", help="built-in case name (see `evapsph cases`) or path to a TOML file")
    r.add_argument("--out", help="output directory (default runs/<case name>)")
    r.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE",
                   help="override a config value, e.g. --set domain.dx=2e-5 (repeatable)")
    r.add_argument("--end-time", type=float, help="simulated end time [s]")
    r.add_argument("--max-steps", type=int, help="stop after this many steps")
    r.add_argument("--force", action="store_true", help="overwrite an existing run in --out")
    r.add_argument("--quiet", action="store_true", help="no progress bar")
    r.add_argument("--resume", metavar="DIR", help="continue the run in DIR from its checkpoint")

    sub.add_parser("cases", help="list the built-in cases")

    fl = sub.add_parser("fluids", help="list the fluids a case may name ([liquid] fluid, [gas] fluid), or show one")
    fl.add_argument("name", nargs="?", help="a fluid: its library name, molar mass, boiling and critical points")

    s = sub.add_parser("show-config", help="print the complete resolved TOML of a case")
    s.add_argument("case")
    s.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE")

    v = sub.add_parser("validate", help="run the verification cases and write a report with plots (all groups: "
                       "about 1 h 50 min on 2 cores; progress group by group on stderr)")
    v.add_argument("--out", default="validation", help="report directory (default validation/)")
    v.add_argument("--quick", action="store_true", help="shorter runs (about 20 min on 2 cores)")
    v.add_argument("--only", nargs="+", metavar="WORD",
                   help="run only the groups whose title contains one of these words (e.g. --only sphere)")
    v.add_argument("--resume", action="store_true",
                   help="take each group that an earlier sitting into the same --out finished, under the same "
                        "source code and --quick, from OUT/groups/ instead of running it again")

    pl = sub.add_parser("plot", help="(re)make the figures of a run directory, or compare several")
    pl.add_argument("dir", nargs="+", help="run directory; several: comparison plots (Figs. 8, 16)")
    pl.add_argument("--out", help="directory of the comparison plots (default: comparison/ beside the first run)")

    sw = sub.add_parser("sweep", help="run the product of parameter values, then tabulate and compare them")
    sw.add_argument("case")
    sw.add_argument("--vary", action="append", required=True, metavar="SECTION.KEY=V1,V2,...",
                    help="values of one key (repeatable; the sweep runs their product)")
    sw.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE", help="fixed overrides")
    sw.add_argument("--out", help="sweep directory (default sweeps/<case>)")
    sw.add_argument("--workers", type=int, default=1, help="local parallel runs (default 1)")
    sw.add_argument("--scheduler", metavar="ADDRESS", help="submit the runs to this Dask distributed scheduler")
    sw.add_argument("--end-time", type=float, help="simulated end time of every run [s]")

    cs = sub.add_parser("clock-study", help="the evaporation clock K against K = 1 over a window of physical time")
    cs.add_argument("case", nargs="?", default="single-evaporation", help="case (default single-evaporation)")
    cs.add_argument("--k", default="2,5,10,20,50", metavar="K1,K2,...", help="clock factors to compare with K = 1")
    cs.add_argument("--end-time", type=float, default=0.3, help="physical window [s] (default 0.3)")
    cs.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE", help="fixed overrides")
    cs.add_argument("--out", default="clock-study", help="study directory (default clock-study/)")
    cs.add_argument("--workers", type=int, default=1, help="local parallel runs (default 1)")

    rf = sub.add_parser("reference", help="the 1D transient reference of a single-drop case or run (seconds)")
    rf.add_argument("source", metavar="CASE-or-RUN-DIR",
                    help="built-in case, TOML case file, or a run directory (writes DIR/reference.csv, redraws d2.png)")
    rf.add_argument("--out", help="CSV file to write (default: DIR/reference.csv, or <case name>-reference.csv)")
    rf.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE", help="config overrides")
    rf.add_argument("--end-time", type=float, help="end time [s] (default: the case's end time, or the run's last)")
    rf.add_argument("--cells", type=int, default=40,
                    help="liquid cells (the gas gets 3 x as many; default 40: d^2 within 1e-5 of the converged)")

    pp = sub.add_parser("paper", help="run every experiment of the paper and write its figures and a report "
                        "(about 1 h 45 min on 2 cores with --workers 2)")
    pp.add_argument("--out", default="paper", help="output directory (default paper/)")
    pp.add_argument("--quick", action="store_true", help="reduced runs (about 6 min on 2 cores)")
    pp.add_argument("--quiet", action="store_true", help="no progress bars")
    pp.add_argument("--workers", type=int, default=1, help="runs of a study at once (default 1)")
    return p


def main(argv: list[str] | None = None) -> int:
    _threading_defaults()
    args = parser().parse_args(argv)
    from evapsph.config import ConfigError

    try:
        return _dispatch(args)
    except ConfigError as err:
        print(f"evapsph: error: {err}", file=sys.stderr)
        return 2
    except FileNotFoundError as err:
        print(f"evapsph: error: {err.filename or err}: not found", file=sys.stderr)
        return 2


def case_summary(text: str) -> str:
    """A case file's summary: the first sentence of its leading comment, whole (it may run
    over several comment lines)."""
    import re

    lines = []
    for line in text.splitlines():
        if not line.startswith("#"):
            break
        lines.append(line[1:].strip())
    words = " ".join(lines)
    return re.split(r"(?<=\.)\s+(?=[A-Z])", words, maxsplit=1)[0] if words else ""


def _fluids(name: str | None) -> int:
    from evapsph.config import ConfigError
    from evapsph.fluids import FluidError, library

    if name is None:
        print("fluids tested by name: " + ", ".join(library.NAMED))
        print("every fluid of the library (" + library.library_version() + "):")
        print(", ".join(library.known_fluids()))
        return 0
    try:
        fluid = library.canonical_name(name, "fluid")
        T_c, p_c = library.critical_point(fluid)
        T_b = library.saturation_temperature(fluid, library.P_ATM)
    except FluidError as err:
        raise ConfigError(str(err)) from None
    print(f"{fluid} ({library.library_version()}): M = {library.molar_mass(fluid):g} kg/mol, "
          f"normal boiling point {T_b:.2f} K, critical point {T_c:.2f} K and {p_c:.4g} Pa")
    return 0


def _dispatch(args) -> int:
    from evapsph.config import ConfigError, builtin_cases, load_config, to_toml

    if args.command == "cases":
        cases = sorted(builtin_cases().items())
        width = max(len(name) for name, _ in cases)
        for name, path in cases:
            print(f"{name:{width}s}  {case_summary(path.read_text())}")
        return 0
    if args.command == "fluids":
        return _fluids(args.name)
    if args.command == "show-config":
        print(to_toml(load_config(args.case, args.set)))
        return 0
    if args.command == "run":
        from evapsph.driver.runner import RunFailed, run
        from evapsph.engine.solver import SimulationUnstable

        if args.resume:
            if args.case or args.set or args.out:
                raise ConfigError("--resume DIR continues the run in DIR with its own config.toml; give no CASE, "
                                  "--set or --out with it")
        elif not args.case:
            raise ConfigError("give a CASE (see `evapsph cases`) or --resume DIR")
        try:
            data = run(args.case, args.resume or args.out, overrides=args.set, end_time=args.end_time,
                       max_steps=args.max_steps, progress=not args.quiet, force=args.force, resume=bool(args.resume))
        except SimulationUnstable as err:
            print(f"evapsph: unstable: {err}", file=sys.stderr)
            return 3
        except RunFailed as err:
            print(f"evapsph: failed: {err}", file=sys.stderr)
            return 3
        except KeyboardInterrupt as err:
            print(f"evapsph: {err}", file=sys.stderr)
            return 143 if "SIGTERM" in str(err) else 130
        h = data.history
        print(f"{data.config.run.name}: {data.status}, t = {h['t'][-1]:.6g} s in {int(h['step'][-1])} steps, "
              f"{data.n_frames} frames -> {data.path}")
        for line in data.evaporation_constant:
            print(line)
        if data.message:
            print(data.message)
        figs = data.path / "figures"
        if figs.is_dir():
            names = sorted(p.name for p in figs.glob("*.png"))
            print(f"figures: {figs}/ ({', '.join(names)})")
            if "d2.png" in names:
                other = ("the sphere in its far field" if data.config.domain.geometry == "axisymmetric"
                         else "the 2D law")
                print(f"d^2 against time with the 3D D^2 law and {other}: {figs / 'd2.png'}")
        return 0
    if args.command == "validate":
        from evapsph.verification.report import validate

        report = validate(Path(args.out), quick=args.quick, only=args.only, resume=args.resume,
                          progress=lambda line: print(line, file=sys.stderr, flush=True))
        print(f"report: {report}")
        return 0
    if args.command == "plot":
        from evapsph.io.output import load
        from evapsph.io.plotting import compare_figures, run_figures

        runs = [load(d) for d in args.dir]
        if len(runs) == 1:
            paths = run_figures(args.dir[0])
        else:
            out = Path(args.out) if args.out else Path(args.dir[0]).parent / "comparison"
            paths = compare_figures(runs, out)
        for p in paths:
            print(p)
        return 0
    if args.command == "sweep":
        from evapsph.studies.sweep import sweep

        out = args.out or str(Path("sweeps") / Path(args.case).stem)
        print(f"table: {sweep(args.case, args.vary, out, workers=args.workers, scheduler=args.scheduler, base=args.set, end_time=args.end_time)}")
        return 0
    if args.command == "clock-study":
        from evapsph.studies.clock_study import study

        try:
            ks = [float(k) for k in args.k.split(",") if k.strip()]
        except ValueError:
            raise ConfigError(f"--k {args.k!r}: expected comma-separated numbers, e.g. --k 2,5,10") from None
        for k in ks:
            load_config(args.case, args.set + [f"evaporation.acceleration={k!r}"])  # one-line error if K is bad
        if not (args.end_time > 0):
            raise ConfigError(f"--end-time {args.end_time!r}: must be a positive time in seconds")
        print(f"table: {study(args.out, ks, args.end_time, args.case, args.set, workers=args.workers)}")
        return 0
    if args.command == "reference":
        from evapsph.analysis.evaporation_constant import report
        from evapsph.studies.reference import resolve_config, run_reference

        if args.cells < 4:
            raise ConfigError(f"--cells {args.cells}: at least 4 cells in the liquid")
        if args.end_time is not None and not args.end_time > 0:
            raise ConfigError(f"--end-time {args.end_time!r}: must be a positive time in seconds")
        path, h, wall = run_reference(args.source, Path(args.out) if args.out else None, args.set, args.end_time,
                                      args.cells)
        print(f"1D reference: t = {h['t'][-1]:.6g} s, d^2/d0^2 = {h['d2'][-1] / h['d2'][0]:.6f}, surface "
              f"{h['interface_T_mean'][-1]:.2f} K, budgets {max(h['mass_error'].max(), h['vapour_error'].max(), h['energy_error'].max()):.1e} "
              f"({wall:.1f} s) -> {path}")
        for line in report(resolve_config(args.source, args.set)[0], h["t"], h["d2"]):
            print(line)
        return 0
    if args.command == "paper":
        from evapsph.studies.paper import paper

        if args.workers < 1:
            raise ConfigError(f"--workers {args.workers}: must be at least 1")
        report = paper(args.out, quick=args.quick, quiet=args.quiet, workers=args.workers,
                       log=lambda line: print(line, file=sys.stderr, flush=True))
        print(f"report: {report}")
        return 0
    return 2


if __name__ == "__main__":
    sys.exit(main())
