"""``evapsph validate``: every verification check, its figures and ``report.md``."""
from __future__ import annotations

import hashlib
import pickle
import re
import textwrap
import time
from pathlib import Path

import numpy as np

from evapsph.config import ConfigError, load_config
from evapsph.io.output import atomic_write_text, elapsed_and_left, save_figure
from evapsph.verification.capillary import (VISCOUS_MU, amplitude_study, coalescence, merged_drop_ringing,
                                            merged_sphere_ringing, oscillating_drop, oscillating_sphere, square_drop, static_drop,
                                            static_sphere, thermocapillary_layers, viscous_decay)
from evapsph.verification.checks import Check, guard


def validate(out: Path, quick: bool = False, only: list[str] | None = None, progress=None,
             resume: bool = False) -> Path:
    """Run the verification cases and write ``out/report.md`` with plots; ``only``: words
    picking the groups to run (a group runs if its title contains one of them, case
    insensitive; e.g. ``["sphere"]``), the whole report without it. Each group's checks are
    kept in ``out/groups/`` as it ends; ``resume`` takes a group from there instead of running
    it again when it was measured by the same source code (:func:`source_digest`) and the same
    ``quick``."""
    out = Path(out)
    end = 2e-3 if quick else 5e-3
    groups = []
    t0 = time.perf_counter()
    hexagonal = {"domain.lattice": '"hexagonal"'}
    corrected = {"numerics.gradient_correction": "true"}
    # the middle of the window where both of the square lattice's moduli are positive
    # (lattice.py: the diagonal one turns negative near h = 1.37 dx): an option, not the default
    h135 = {"domain.h_factor": 1.35}
    groups.append(("Static drop", lambda: guard("static drop R/dx=7.5", static_drop, 7.5, end)
                   + guard("static drop R/dx=15", static_drop, 15, end)
                   + guard("static drop R/dx=15 (hexagonal)", lambda: static_drop(15, end, **hexagonal))
                   + guard("static drop R/dx=15 (gradient-corrected)", lambda: static_drop(15, end, **corrected))
                   + guard("static drop R/dx=7.5, h=1.35 dx", lambda: static_drop(7.5, end, **h135))
                   + guard("static drop R/dx=15, h=1.35 dx", lambda: static_drop(15, end, **h135))))
    t_osc = 3.2e-3 if quick else 5e-3
    groups.append(("Drop oscillations", lambda: guard("mode-2 oscillation R/dx=15", oscillating_drop, 15, t_osc)
                   # a larger h makes the square lattice's modulus small (docs/verification.md): also at h = 1.5 dx
                   + guard("mode-2 oscillation R/dx=15, h=1.5 dx",
                            lambda: oscillating_drop(15, t_osc, **{"domain.h_factor": 1.5}))
                   + guard("mode-2 oscillation R/dx=15, h=1.35 dx", lambda: oscillating_drop(15, t_osc, **h135))
                   # the deficit is the square lattice's elasticity (lattice.py, docs/verification.md)
                   + guard("mode-2 oscillation R/dx=15 (hexagonal)", lambda: oscillating_drop(15, t_osc, **hexagonal))
                   # the corrected pair gradient has no lattice modulus (gradient_correction.py)
                   + guard("mode-2 oscillation R/dx=15 (gradient-corrected)",
                            lambda: oscillating_drop(15, t_osc, **corrected))
                   + guard("mode-2 oscillation R/dx=15, cubic kernel",
                            lambda: oscillating_drop(15, t_osc, **{"numerics.kernel": '"cubic"'}))
                   # mode 4 at the default h, R = 0.3385 mm (the square drop's): R/dx = 17
                   + guard("mode-4 oscillation R/dx=17",
                            lambda: oscillating_drop(16.925, 3e-3, 3.385e-4, mode=4))))
    groups.append(("Viscous decay of drop oscillations", lambda: guard("mode-2 viscous decay", viscous_decay, 10, t_osc)))
    groups.append(("Square drop (Figs. 3, 4)", lambda: guard("square drop (hyperbolic)", square_drop, "hyperbolic", end)
                   + guard("square drop (quintic)", square_drop, "quintic", end)
                   + guard("square drop (gradient-corrected)", lambda: square_drop("hyperbolic", end, **corrected))
                   + guard("square drop, h=1.35 dx", lambda: square_drop("hyperbolic", end, **h135))))
    groups.append(("Coalescence (Fig. 5)", lambda: guard("coalescence", coalescence, end)
                   + guard("coalescence, viscous", lambda: coalescence(end, mu=VISCOUS_MU))
                   + guard("coalescence (gradient-corrected)", lambda: coalescence(end, **corrected))
                   + guard("coalescence, h=1.35 dx", lambda: coalescence(end, **h135))))
    # the water merged drop rings for ~45 ms: its period and decay against theory over 20 ms
    # (the roundness at 5 ms above is what the paper states, not what physics does)
    groups.append(("Merged drop ringing (Fig. 5 to 20 ms)",
                   lambda: guard("merged drop ringing", merged_drop_ringing, 1e-2 if quick else 2e-2)))
    groups.append(("Thermocapillary layers (Marangoni stress)",
                   lambda: guard("thermocapillary layers H/dx=10", thermocapillary_layers, 10)
                   + guard("thermocapillary layers H/dx=15", thermocapillary_layers, 15)))
    groups.append(("Sphere capillarity (axisymmetric)",
                   lambda: guard("static sphere", static_sphere, 3e-3 if quick else 5e-3)
                   + guard("oscillating sphere", oscillating_sphere, 3e-3 if quick else 4e-3)
                   + guard("merged sphere", merged_sphere_ringing, 5e-3)))
    groups += _evaporation_groups(quick)
    if only:
        groups = select_groups(groups, only)
    out.mkdir(parents=True, exist_ok=True)
    store = GroupStore(out / "groups", quick) if resume else GroupStore(out / "groups", quick, fresh=True)
    groups = run_groups(groups, progress, store)
    elapsed = time.perf_counter() - t0 + store.earlier_seconds
    earlier = (f" ({store.reused} of the groups measured by an earlier sitting of the same code, "
               "`--resume`; the time is the sum of the sittings)") if store.reused else ""
    lines = ["# evapsph validation report", "",
             f"Generated by `evapsph validate{' --quick' if quick else ''}"
             f"{' --only ' + ' '.join(only) if only else ''}` in {elapsed:.0f} s{earlier}. "
             "Reference solutions in docs/theory.md; every number below was measured by this run. "
             "Interface radii are the colour-contour radii of `diagnostics.interface_radii` "
             "(the outermost-particle measure is plotted beside them); the deepest gas particle is "
             "the depth of the gas that the liquid's colour contour encloses (`diagnostics.gas_depths`), "
             "with the radial measure along rays from the centroid (`diagnostics.gas_penetration`) "
             "beside it.", ""]
    for title, checks in groups:
        lines += group_lines(title, checks)
        png = _plot_group(out, title, checks)
        if png:
            lines += [f"![{title}]({png.name})", ""]
    if not only:
        lines += _lattice_table()
        lines += _amplitude_table(quick)
    path = out / "report.md"
    atomic_write_text(path, "\n".join(lines))
    return path


def source_digest() -> str:
    """SHA-256 of every Python source file of the package, in path order: a group's stored
    checks are reused only under the code that measured them."""
    root = Path(__file__).resolve().parents[1]
    h = hashlib.sha256()
    for path in sorted(root.rglob("*.py")):
        h.update(str(path.relative_to(root)).encode())
        h.update(path.read_bytes())
    return h.hexdigest()


class GroupStore:
    """The checks of each finished group, one pickle per group title in ``folder``, with the
    source digest, ``quick`` and the seconds it took. ``fresh``: nothing is read back
    (every group runs), and what is stored is replaced as each group ends."""

    def __init__(self, folder: Path, quick: bool, fresh: bool = False):
        self.folder, self.quick, self.fresh = Path(folder), quick, fresh
        self.digest = source_digest()
        self.reused, self.earlier_seconds = 0, 0.0

    def _path(self, title: str) -> Path:
        return self.folder / (re.sub(r"[^a-z0-9]+", "_", title.lower()).strip("_") + ".pkl")

    def get(self, title: str):
        """The stored checks of ``title``, or None when absent, fresh, or measured by other code."""
        path = self._path(title)
        if self.fresh or not path.is_file():
            return None
        try:
            kept = pickle.loads(path.read_bytes())
        except Exception:  # a file cut short by a killed sitting: run the group again
            return None
        if kept.get("digest") != self.digest or kept.get("quick") != self.quick or kept.get("title") != title:
            return None
        self.reused += 1
        self.earlier_seconds += kept["seconds"]
        return kept["checks"]

    def put(self, title: str, checks: list, seconds: float) -> None:
        self.folder.mkdir(parents=True, exist_ok=True)
        path = self._path(title)
        tmp = path.with_suffix(".tmp")
        tmp.write_bytes(pickle.dumps({"title": title, "digest": self.digest, "quick": self.quick,
                                      "seconds": seconds, "checks": checks}))
        tmp.replace(path)


def run_groups(groups: list, progress=None, store: GroupStore | None = None) -> list:
    """Run each (title, thunk) group; ``progress(line)`` hears a line as each starts and
    ends, with the time so far and an estimate of the time left (the mean group's time
    times the groups left). ``store``: a group found there is not run again, and each group
    run is stored as it ends."""
    t0, done = time.perf_counter(), []
    for k, (title, run) in enumerate(groups):
        checks = store.get(title) if store is not None else None
        if checks is not None:
            done.append((title, checks))
            if progress:
                progress(f"[{k + 1}/{len(groups)}] {title}: {sum(c.passed for c in checks)}/{len(checks)} pass "
                         "(stored by an earlier sitting of the same code)")
            continue
        if progress:
            progress(f"[{k + 1}/{len(groups)}] {title} ...")
        tg = time.perf_counter()
        checks = run()
        if store is not None:
            store.put(title, checks, time.perf_counter() - tg)
        done.append((title, checks))
        if progress:
            progress(f"[{k + 1}/{len(groups)}] {title}: {sum(c.passed for c in checks)}/{len(checks)} pass; "
                     + elapsed_and_left(time.perf_counter() - t0, k + 1, len(groups)))
    return done


def group_lines(title: str, checks: list[Check]) -> list[str]:
    """The report's table of one group and the notes its checks' details carry."""
    lines = [f"## {title}", "", "| check | measured | reference | error | tolerance | result |",
             "|---|---|---|---|---|---|"]
    for c in checks:
        lines.append(f"| {c.name} | {c.measured:.5g} {c.unit} | {c.reference:.5g} | {c.error:.3g} | "
                     f"{c.tolerance:g} | {c.result} |")
    for c in checks:
        if "message" in c.details:
            lines.append(f"- {c.name.split(':')[0]} stopped: {c.details['message']}")
        if "fit_period" in c.details:
            fp = c.details["fit_period"]
            d2 = c.details.get("nonaffine_d2")
            lines.append(f"- {c.name.split(':')[0]}: damped-sine fit (`damped_sine_fit`) period {fp:.5g} s, "
                         f"{100 * (fp / c.reference - 1):+.2f} % against {100 * (c.measured / c.reference - 1):+.2f} % "
                         f"from the crossings; decay rate {c.details['fit_decay_rate']:.0f} 1/s (a negative rate would be growth)"
                         + (f"; inner liquid's mean D^2_min at the end {d2:.2g} dx^2" if d2 is not None else ""))
        if "wall_s" in c.details:
            d = c.details
            share = (f", R0^2/D {d['diffusion_share']:.3g} of it" if np.isfinite(d.get("diffusion_share", np.nan))
                     else "")
            note = (f"- {c.name.split(':')[0]}: {d['steps']} steps, {d['particles']} particles at the end, "
                    f"{d['wall_s']:.0f} s; the reference's life {d['t_end'] * 1e3:.4g} ms{share}; signed "
                    f"deviation {d['signed']:+.4f} at {d['at_t'] / d['t_end']:.2f} of it (+: the SPH drop behind); "
                    f"mass budget {d['mass_budget']:.1e}")
            if "ended_at" in d:
                note += f"; ended at {d['ended_at']:.4g} s at d^2/d0^2 = {d['d2_end']:.4f}"
            if np.isfinite(d.get("gas_density_excess", np.nan)):
                note += (f"; the gas's largest density excess {100 * d['gas_density_excess']:.1f} % "
                         "(from a quarter of the life on)")
            lines.append(note)
        if "radial_measure_h" in c.details:
            lines.append(f"- {c.name.split(':')[0]}: deepest gas by the radial measure "
                         f"{c.details['radial_measure_h']:.3g} h")
    lines.append("")
    return lines


def select_groups(groups: list, only: list[str]) -> list:
    """The (title, thunk) groups whose title contains one of the words ``only`` (case
    insensitive); none: a one-line error naming ``--only`` and the titles to pick from."""
    picked = [(title, run) for title, run in groups if any(w.lower() in title.lower() for w in only)]
    if not picked:
        raise ConfigError(f"--only {' '.join(only)}: no group of the report matches; pick words of: "
                          + "; ".join(title for title, _ in groups))
    return picked


def _lattice_table() -> list[str]:
    """G/p of the initial lattices under the pair pressure (evapsph.theory.lattice), and the
    mode-2 period the liquid's share of it predicts for R = 0.3 mm at p_r + sigma/R."""
    from evapsph.theory.lattice import mode2_period_ratio, shear_modulus
    from evapsph.theory.sound_speeds import background_pressure

    cfg = load_config("oscillating-droplet")
    R, sigma = 3e-4, cfg.liquid.sigma
    p = background_pressure(cfg) + sigma / R
    lines = ["## Lattice elasticity under the pair pressure", "",
             "Shear modulus G/p of the initial particle lattice under a uniform pressure "
             "(`evapsph.theory.lattice.shear_modulus`), and the mode-2 period error that the liquid's "
             f"share predicts, (1 + 2 G R / (3 sigma))^(-1/2) - 1, for R = 0.3 mm at p = {p:.0f} Pa. "
             "A negative modulus is an unstable arrangement, for which the prediction does not hold.", "",
             "| kernel, h/dx | lattice, strain direction | G/p | predicted mode-2 period error |",
             "|---|---|---|---|"]
    for kernel, hf in (("hyperbolic", 1.3), ("hyperbolic", 1.4), ("hyperbolic", 1.5), ("cubic", 1.3),
                       ("quintic", 1.0)):
        for kind, angle in (("square", 0.0), ("square", 45.0), ("hexagonal", 0.0)):
            g = shear_modulus(kind, kernel, hf, angle)
            where = f"{kind}, {angle:g} deg" if kind == "square" else f"{kind}, any"
            pred = f"{100 * (mode2_period_ratio(g * p, R, sigma) - 1):+.1f} %" if g > 0 else "-"
            lines.append(f"| {kernel}, {hf:g} | {where} | {g:+.3f} | {pred} |")
    return lines + [""]


def _amplitude_table(quick: bool) -> list[str]:
    """The mode-2 period against the starting amplitude (amplitude_study) as a table."""
    from evapsph.theory.lattice import predicted_mode2_error

    predicted = predicted_mode2_error(load_config("oscillating-droplet"), 3e-4)
    amps = (0.025, 0.2) if quick else (0.025, 0.05, 0.1, 0.2)
    variants = {"default": {}, "liquid.mu = 0": {"liquid.mu": 0.0}}
    if not quick:
        variants["gradient-corrected"] = {"numerics.gradient_correction": "true"}
    t0 = time.perf_counter()
    rows = amplitude_study(10, 3e-3, amps, variants)
    lines = ["## Mode-2 period against amplitude", "",
             f"R/dx = 10, 3 ms, started with the potential flow of mode 2 at the given surface speed "
             f"(`validation.amplitude_study`, {time.perf_counter() - t0:.0f} s). The square lattice's elasticity "
             f"predicts {100 * predicted:+.1f} % while the arrangement keeps its "
             "neighbours; D^2_min is Falk & Langer's non-affine displacement of the liquid 3 dx or more inside "
             "the surface at the end (`diagnostics.nonaffine_displacement`), about 0.1 dx^2 and more where it "
             "has rearranged.", "",
             "| variant | amplitude [m/s] | surface strain | period error (crossings) | period error (fit) "
             "| fitted decay rate [1/s] | D^2_min [dx^2] |", "|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['variant']} | {r['amplitude']:g} | {r['strain']:.3f} | {100 * r['crossings']:+.2f} % "
                     f"| {100 * r['fit']:+.2f} % | {r['decay_rate']:.0f} | {r['d2']:.2g} |")
    return lines + [""]


def _evaporation_groups(quick: bool) -> list:
    """(title, thunk) of the transport and evaporation groups."""
    from evapsph.verification import evaporation as ve

    def transport():
        checks = (guard("contact", ve.contact_temperature) + guard("diffusion step", ve.diffusion_step)
                  + guard("Stefan tube", ve.stefan_tube))
        if not quick:
            checks += guard("Stefan tube (L = 80 dx)", ve.stefan_tube, 4e-5, 80, 0.4)
        return checks

    def convergence(name, dxs, run, label):
        checks = [c for dx in dxs for c in guard(f"{name} dx={dx}", lambda d=dx: [run(d)])]
        if checks:
            checks[-1].series = {"dx [mm]": np.array(dxs[:len(checks)]) * 1e3,
                                 label: np.array([100 * (c.measured / c.reference - 1) for c in checks])}
            checks[-1].details["panel"] = f"{name}: against dx"  # the panel holds every dx, not the last
        return checks

    def near_boiling(quick):
        temps = ve.NEAR_BOILING_T[1:2] if quick else ve.NEAR_BOILING_T
        checks = []
        for geometry in ("planar", "axisymmetric"):
            row = [c for T0 in temps for c in guard(f"near boiling {geometry} {T0:g} K",
                                                      lambda T0=T0: [ve.near_boiling(geometry, T0)])]
            ran = [c for c in row if "Y_s" in c.details]  # (a run that went unstable has no Y_s)
            if ran:
                ran[-1].series = {"Y_s": np.array([c.details["Y_s"] for c in ran]),
                                  "signed rate error [%]": np.array([100 * (c.measured / c.reference - 1) for c in ran])}
                ran[-1].details["panel"] = f"{'sphere' if geometry == 'axisymmetric' else 'planar drop'}: against Y_s"
            checks += row
        return checks

    def matrix():
        return [c for geometry in ("planar", "axisymmetric") for ratio in ratios for Y_s in ve.MATRIX_Y_S
                for c in guard(f"matrix {geometry} {Y_s:g} {ratio:g}",
                               lambda g=geometry, y=Y_s, r=ratio: ve.matrix_cell(g, y, r, n_matrix))]

    def matrix_convergence():
        checks = []
        for geometry in convergence_geometries:
            for Y_s in ve.MATRIX_Y_S:
                row = [c for n in n_convergence
                       for c in guard(f"matrix {geometry} {Y_s:g} R/dx {n:g}",
                                      lambda g=geometry, y=Y_s, n=n: ve.matrix_cell(g, y, 10.0, n)[:1])]
                for c in row:
                    c.series = {}
                ran = [(n, c) for n, c in zip(n_convergence, row) if "message" not in c.details]
                if ran:  # one panel per cell: its signed deviation against R0/dx
                    last = ran[-1][1]
                    ns = np.array([n for n, _ in ran])
                    last.series = {"R0/dx": ns, "signed deviation of d^2/d0^2 (+: behind)":
                                   np.array([c.details["signed"] for _, c in ran]),
                                   "bound +0.02, exact": np.full(len(ns), 0.02),
                                   "bound -0.02, exact": np.full(len(ns), -0.02)}
                    last.details["joined"] = True
                checks += row
        return checks

    dxs = (6e-5, 4e-5, 3e-5) if quick else (6e-5, 4e-5, 3e-5, 2e-5)
    # the matched far field (physics/far_field.py): particles to R_c = 4 R of a far field at 10 R
    matched_4r = ("domain.matched_radius=1.2e-3", "domain.width=1.2e-3")
    # the frozen sphere (axisymmetric) in a far field of 4 R (quick) or 10 R
    far, t_sph = (4.0, 0.05) if quick else (10.0, 0.15)
    sdxs = (6e-5, 4e-5) if quick else (6e-5, 4e-5, 3e-5)
    # the strong-evaporation matrix: coarse and without the slowest ratio when quick
    n_matrix, ratios, n_fuel = (5.0, ve.MATRIX_RATIOS[:2], 7.0) if quick else (10.0, ve.MATRIX_RATIOS, 10.0)
    # its convergence on the cells of rho_l/rho_g = 10
    n_convergence, convergence_geometries = ((5.0, 7.5, 10.0), ("planar",)) if quick else \
        ((7.5, 10.0, 15.0), ("planar", "axisymmetric"))
    return [("Heat and species transport", transport),
            ("Frozen drop against the 2D quasi-steady law",
             lambda: convergence("frozen drop", dxs, ve.frozen_drop, "signed rate error vs 2D law [%]")),
            ("Frozen sphere (axisymmetric) against the exact rate in its far field",
             lambda: convergence("frozen sphere", sdxs, lambda d: ve.frozen_sphere(d, far, t_sph),
                                 "signed rate error vs the exact sphere [%]")),
            ("Frozen sphere with its particles ending at 4 R (the matched far field), against the exact rate for 10 R",
             lambda: convergence("matched frozen sphere", sdxs,
                                 lambda d: ve.frozen_sphere(d, 10.0, 0.15, overrides=matched_4r),
                                 "signed rate error vs the exact sphere [%]")),
            ("Frozen drops near boiling (Y_s up to 0.9) against the exact quasi-steady rate, R/dx = 8",
             lambda: near_boiling(quick)),
            ("Moving drop with heat transfer",
             lambda: guard("moving drop", lambda: ve.moving_drop(6e-5 if quick else 4e-5, 0.03, samples=30)[0])),
            (f"Strong-evaporation matrix against the 1D reference (isothermal planar drops and spheres at R/dx = "
             f"{n_matrix:g}, rho_l/rho_g = {', '.join(f'{r:g}' for r in ratios)}, with the strong-evaporation "
             "options)",
             matrix),
            (f"Strong-evaporation matrix heating cell (the heptane sphere at 1 MPa against its 1D reference, "
             f"R/dx = {n_fuel:g}, stepped as `evapsph run` steps it)",
             lambda: guard("heptane sphere", ve.fuel_cell, n_fuel)),
            (f"Strong-evaporation matrix convergence (rho_l/rho_g = 10, R/dx = "
             f"{', '.join(f'{n:g}' for n in n_convergence)}, {' and '.join(convergence_geometries)})",
             matrix_convergence),
            ("Strong evaporation against the 1D reference (planar, Y_s = 0.67, rho_l/rho_g = 10, the open far field)",
             lambda: [c for n in ((5.0,) if quick else (7.5, 10.0, 15.0))
                      for c in guard(f"strong drop R/dx = {n:g}", lambda n=n: ve.strong_drop_checks(n))])]


def _grid_figure(plt, seen: list[dict], owners: list[Check]):
    """One panel per check at its ``details["grid"]`` = (row, column) labels, each curve
    against the series' first key (a reference, "... exact", as a line; measured values as
    points), its panel titled with the check's error or its stop."""
    rows = list(dict.fromkeys(c.details["grid"][0] for c in owners))
    cols = list(dict.fromkeys(c.details["grid"][1] for c in owners))
    fig, axes = plt.subplots(len(rows), len(cols), figsize=(3.0 * len(cols), 2.4 * len(rows)), squeeze=False,
                             sharex=True, sharey=True)
    for series, c in zip(seen, owners):
        ax = axes[rows.index(c.details["grid"][0])][cols.index(c.details["grid"][1])]
        xk = next(iter(series))
        for k, v in series.items():
            if k != xk:
                ax.plot(series[xk], v, "-" if k.endswith(" exact") else ("o-" if c.details.get("joined") else "o"),
                        ms=3, label=k)
        verdict = "stopped" if "message" in c.details else f"{c.error:.3g}, {'pass' if c.passed else 'fail'}"
        ax.set_title(f"{c.details['grid'][0]}\n{c.details['grid'][1]}: {verdict}", fontsize=7)
    for ax in axes[-1]:
        ax.set_xlabel(next(iter(seen[0])))
    for ax in axes.flat:
        if not ax.get_lines():
            ax.set_axis_off()
    axes.flat[0].legend(fontsize=6)
    return fig


def _plot_group(out: Path, title: str, checks: list[Check]):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    seen, owners = [], []  # each distinct series, and the first check that carries it
    for c in checks:
        if c.series and not any(c.series is s for s in seen):
            seen.append(c.series)
            owners.append(c)
    if not seen:
        return None
    if all("grid" in c.details for c in owners):  # a matrix of cases: a panel each, rows by columns
        fig = _grid_figure(plt, seen, owners)
    elif "t" not in seen[0]:  # profiles: one panel per check, every curve against the first key
        fig, axes = plt.subplots(1, len(seen), figsize=(4.6 * len(seen), 3.4), squeeze=False)
        for ax, series, c in zip(axes[0], seen, owners):
            xk = next(iter(series))
            for k, v in series.items():
                if k != xk:
                    # a reference profile ("T exact") as a line, measured values as points
                    # (joined along a convergence study's dx)
                    style = "-" if k.endswith(" exact") else ("o-" if "panel" in c.details else "o")
                    ax.plot(series[xk], v, style, ms=3, label=k)
            ax.set_xlabel(xk)
            ax.set_title(c.details.get("panel", c.name.split(":")[0]), fontsize=8)
            ax.legend(fontsize=7)
    else:
        keys = list(dict.fromkeys(k for series in seen for k in series if k != "t"))
        fig, axes = plt.subplots(1, len(keys), figsize=(4.2 * len(keys), 3.4), squeeze=False)
        for n, (series, c) in enumerate(zip(seen, owners)):
            for ax, k in zip(axes[0], keys):
                if k in series:  # a run keeps its colour in every panel
                    ax.plot(series["t"] * 1e3, series[k], color=f"C{n % 10}", label=c.name.split(":")[0])
                    ax.set_xlabel("t [ms]")
                    ax.set_ylabel(k)
        for ax in axes[0]:  # every panel names its runs (a panel may hold a subset of them)
            if ax.get_lines():
                ax.legend(fontsize=7)
    width = fig.get_size_inches()[0]
    fig.suptitle(textwrap.fill(title, max(30, int(9 * width))), fontsize=11 if width < 6 else 12)
    fig.tight_layout()
    path = out / (title.split(" (")[0].lower().replace(" ", "_").replace("-", "") + ".png")
    save_figure(fig, path, dpi=100)
    plt.close(fig)
    return path
