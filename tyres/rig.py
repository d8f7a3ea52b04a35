"""Tyre test rig: the steady-state Fiala characteristics of one property file, as plots and CSV.

A reporting tool (it writes files through `fidelity.io`); the tyre model itself imports nothing
of the project. Three sheets, as a tyre engineer reads them: Fy against slip angle and Fx against slip ratio
at several loads and road friction levels, and Fy against Fz at fixed slip angles (the
lecture's load-sensitivity curve, whose curvature is why weight transfer costs grip).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from fidelity.io import write_columns
from tyres.fiala import FialaParameters, critical_slips, fiala_forces


def characteristics(tyre: FialaParameters, loads=None, road_mus=(1.0, 0.6, 0.3)):
    """Sampled characteristics of a tyre.

    Parameters
    ----------
    tyre : FialaParameters
        The tyre.
    loads : sequence of float, optional
        Vertical loads [N]; default 0.5, 1 and 1.5 times the nominal load.
    road_mus : sequence of float
        Road friction scales [-].

    Returns
    -------
    dict
        ``alpha`` [rad], ``kappa`` [-], ``fz_sweep`` [N] and, keyed by (fz, mu), the arrays
        ``fy`` and ``fx``; ``fy_vs_fz`` keyed by slip angle in degrees.
    """
    if loads is None:
        loads = [0.5 * tyre.fz_nominal, tyre.fz_nominal, 1.5 * tyre.fz_nominal]
    alpha = np.radians(np.linspace(-20.0, 20.0, 401))
    kappa = np.linspace(-1.0, 1.0, 401)
    fz_sweep = np.linspace(0.0, 2.5 * tyre.fz_nominal, 251)
    out = {"alpha": alpha, "kappa": kappa, "fz_sweep": fz_sweep, "fy": {}, "fx": {},
           "fy_vs_fz": {}, "loads": list(loads), "road_mus": list(road_mus)}
    for fz in loads:
        for mu in road_mus:
            _, fy, _ = fiala_forces(tyre, fz, 0.0, alpha, mu)
            fx, _, _ = fiala_forces(tyre, fz, kappa, 0.0, mu)
            out["fy"][(fz, mu)] = fy
            out["fx"][(fz, mu)] = fx
    for alpha_deg in (1.0, 2.0, 4.0, 8.0):
        _, fy, _ = fiala_forces(tyre, fz_sweep, 0.0, np.radians(alpha_deg), 1.0)
        out["fy_vs_fz"][alpha_deg] = -fy
    return out


def run_rig(tyre: FialaParameters, name: str, out_dir: Path) -> list[Path]:
    """Write the rig's plot (PNG) and tables (CSV) for `tyre` into `out_dir`.

    Returns
    -------
    list of pathlib.Path
        The files written.
    """
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out_dir.mkdir(parents=True, exist_ok=True)
    data = characteristics(tyre)
    fig, axes = plt.subplots(1, 3, figsize=(16, 5.2), constrained_layout=True)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    styles = ["-", "--", ":"]
    ax_fy, ax_fx, ax_fz = axes
    for i, fz in enumerate(data["loads"]):
        for j, mu in enumerate(data["road_mus"]):
            label = f"Fz {fz / 1000:.1f} kN, mu {mu:g}"
            ax_fy.plot(np.degrees(data["alpha"]), data["fy"][(fz, mu)] / 1000, styles[j],
                       color=colors[i], label=label)
            ax_fx.plot(data["kappa"], data["fx"][(fz, mu)] / 1000, styles[j], color=colors[i],
                       label=label)
        k_star, a_star = critical_slips(tyre, fz)
        ax_fy.axvline(np.degrees(a_star), color=colors[i], lw=0.6, alpha=0.5)
        ax_fx.axvline(k_star, color=colors[i], lw=0.6, alpha=0.5)
    ax_fy.set(xlabel="slip angle alpha [deg]", ylabel="lateral force Fy [kN]",
              title="Lateral force (ISO: alpha > 0 gives Fy < 0)")
    ax_fx.set(xlabel="slip ratio kappa [-]", ylabel="longitudinal force Fx [kN]",
              title="Longitudinal force")
    for alpha_deg, fy in data["fy_vs_fz"].items():
        ax_fz.plot(data["fz_sweep"] / 1000, fy / 1000, label=f"alpha {alpha_deg:g} deg")
    ax_fz.axvline(tyre.fz_nominal / 1000, color="grey", lw=0.8, ls="--", label="nominal load")
    ax_fz.set(xlabel="vertical load Fz [kN]", ylabel="|Fy| [kN]",
              title="Load sensitivity (mu 1): the lecture's curve")
    for ax in axes:
        ax.grid(True, alpha=0.3)
    ax_fy.legend(fontsize=7, ncol=1)
    ax_fz.legend(fontsize=8)
    fig.suptitle(f"Fiala tyre {name}: R0 {tyre.unloaded_radius * 1000:.0f} mm, "
                 f"CALPHA {tyre.calpha / 1000:.0f} kN/rad, CSLIP {tyre.cslip / 1000:.0f} kN, "
                 f"UMAX {tyre.umax:g}, UMIN {tyre.umin:g}  (thin lines: critical slips)")
    png = out_dir / f"tyre_{name}.png"
    fig.savefig(png, dpi=110)
    plt.close(fig)

    written = [png]
    lateral = out_dir / f"tyre_{name}_lateral.csv"
    longitudinal = out_dir / f"tyre_{name}_longitudinal.csv"
    for path, key, slip, slip_name in ((lateral, "fy", data["alpha"], "alpha_rad"),
                                       (longitudinal, "fx", data["kappa"], "kappa")):
        columns = {slip_name: slip}
        for (fz, mu), values in data[key].items():
            columns[f"{key}_N_fz{fz:.0f}_mu{mu:g}"] = values
        write_columns(path, columns, digits=10)
        written.append(path)
    load = out_dir / f"tyre_{name}_load_sensitivity.csv"
    columns = {"fz_N": data["fz_sweep"]}
    for alpha_deg, fy in data["fy_vs_fz"].items():
        columns[f"abs_fy_N_alpha{alpha_deg:g}deg"] = fy
    write_columns(load, columns, digits=10)
    written.append(load)
    return written

