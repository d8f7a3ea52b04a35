"""Virtual kinematics and compliance rig (the lecture's "Determination of Roll Stiffness").

The body of a rung is fixed to ground and each wheel centre stands on a stiff vertical pad
(the tyre's radial spring, made stiff and free sideways, so the contact patch can scrub).
Moving the pads in parallel (bump) and in opposition (roll) and solving the statics at each
position gives, per axle: wheel rate, motion ratio (linkage), camber gain, bump steer, lateral
scrub and the kinematic roll centre height, roll stiffness, and the camber change in roll; a
lateral force on the contact patches gives the compliance steer, camber and displacement per
kN (zero with ideal joints, the bushings' effect with them).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

import exudyn as exu
from exudyn.itemInterface import MarkerBodyRigid, ObjectJointGeneric, VObjectJointGeneric

from fidelity.deck import Deck
from fidelity.derive import derive
from models import builder
from tyres.contact import contact_kinematics

_OUT = exu.OutputVariableType
PAD_STIFFNESS = 1e8        # [N/m]: wheel-centre height follows the pad to 0.1 mm at 10 kN
BUMP = np.linspace(-0.05, 0.05, 21)          # [m] wheel travel, parallel
ROLL_DEG = np.linspace(-3.0, 3.0, 13)        # [deg] body roll seen from the wheels
RIG_RUNGS = ("lumped_mass", "swing_arm", "linkage")


@dataclass
class AxleKC:
    """Rig results for one axle (SI; angles in rad; left wheel unless said)."""

    rung: str
    axle: str
    bump: dict = field(default_factory=dict)     # column -> array over BUMP
    roll: dict = field(default_factory=dict)     # column -> array over ROLL_DEG
    summary: dict = field(default_factory=dict)  # derived figures


class _Rig:
    def __init__(self, deck: Deck, rung: str):
        self.deck = deck
        self.SC = exu.SystemContainer()
        mbs = self.mbs = self.SC.AddSystem()
        self.vehicle = builder(rung)(mbs, deck)
        oGround = mbs.CreateGround()
        cg = mbs.GetNodeOutput(mbs.GetObject(self.vehicle.bChassis)["nodeNumber"], _OUT.Position,
                               configuration=exu.ConfigurationType.Reference)
        mG = mbs.AddMarker(MarkerBodyRigid(bodyNumber=oGround, localPosition=list(cg)))
        mB = mbs.AddMarker(MarkerBodyRigid(bodyNumber=self.vehicle.bChassis))
        mbs.AddObject(ObjectJointGeneric(markerNumbers=[mG, mB], constrainedAxes=[1] * 6,
                                         visualization=VObjectJointGeneric(show=False)))
        mbs.Assemble()
        for name, tyre in self.vehicle.tyres.items():
            self.vehicle.wheels[name].hold_spin(mbs, 1e3)
            mbs.SetObjectParameter(tyre.oRadial, "stiffness", [0.0, 0.0, PAD_STIFFNESS])
            mbs.SetObjectParameter(tyre.oRadial, "damping", [0.0, 0.0, 0.0])
        self.design = {name: np.array(t.wheel.design_centre) for name, t in self.vehicle.tyres.items()}
        self.settings = exu.SimulationSettings()
        ss = self.settings
        ss.staticSolver.verboseMode = 0
        # Residuals are forces: 1e-4 N is far below anything measured, and reachable with
        # stiff bushings (1e9 N/m) in the system too.
        ss.staticSolver.newton.relativeTolerance = 1e-9
        ss.staticSolver.newton.absoluteTolerance = 1e-4
        ss.staticSolver.newton.maxIterations = 50
        ss.staticSolver.useLoadFactor = False
        ss.solution.file.write = False

    def solve(self, travel: dict, lateral: dict | None = None) -> dict:
        """Static state with each wheel centre `travel[name]` [m] above design.

        `lateral[name]` [N] pushes that wheel's contact patch sideways (+y), as a cornering
        force would (applied at the wheel centre with its moment about the patch).
        """
        mbs = self.mbs
        for name, tyre in self.vehicle.tyres.items():
            z = self.design[name][2] + travel.get(name, 0.0) - tyre._road_z
            mbs.SetObjectParameter(tyre.oRadial, "offset", [0.0, 0.0, z])
            wheel = tyre.wheel
            wheel.begin_step()
            fy = (lateral or {}).get(name, 0.0)
            radius = self.design[name][2] - tyre._road_z
            wheel.force[1] = fy
            wheel.torque[0] = radius * fy      # (P - C) x F with P - C = (0, 0, -radius)
            wheel.apply(mbs)
        if not mbs.SolveStatic(self.settings):
            raise RuntimeError(f"K&C rig: static solve failed at travel {travel}")
        coords = mbs.systemData.GetODE2Coordinates(configuration=exu.ConfigurationType.Current)
        mbs.systemData.SetODE2Coordinates(coords, configuration=exu.ConfigurationType.Initial)
        out = {}
        coils = self.vehicle.items.get("coil_overs", {})
        for name, tyre in self.vehicle.tyres.items():
            wheel = tyre.wheel
            centre, _, _, s, _ = wheel.read(mbs)
            force = mbs.GetObjectOutput(tyre.oRadial, _OUT.Force)
            state = contact_kinematics(centre, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), s,
                                       tyre.params.unloaded_radius, tyre._road_z)
            # The contact patch as a point of the wheel (the pad moves with it): at the design
            # loaded radius down the wheel plane.
            down = (s[2] * s[0], s[2] * s[1], s[2] * s[2] - 1.0)
            norm = math.sqrt(down[0] ** 2 + down[1] ** 2 + down[2] ** 2)
            radius = self.design[name][2] - tyre._road_z
            patch_y = centre[1] + down[1] / norm * radius
            side = 1.0 if name[1] == "l" else -1.0
            out[name] = {
                "z": centre[2] - self.design[name][2],
                "load": -float(force[2]),
                "camber": side * state.inclination,
                "toe": -side * math.atan2(-s[0], s[1]),      # toe-in positive
                "contact_y": patch_y,
                "spring_length": (float(mbs.GetObjectOutput(coils[name], _OUT.Distance))
                                  if name in coils else math.nan),
            }
        return out


def _slope(x, y, nominal, half_width):
    """Slope of y(x) by a least-squares line over the points whose nominal |x| <= half_width."""
    mask = np.abs(nominal) <= half_width + 1e-12
    return float(np.polyfit(x[mask], y[mask], 1)[0])


def run_kc(deck: Deck, rung: str = "linkage") -> dict:
    """Run the rig on `rung`; returns {axle: AxleKC} for front and rear.

    Raises
    ------
    ValueError
        For the roll-stiffness rung, whose wheels have no travel of their own.
    """
    if rung not in RIG_RUNGS:
        raise ValueError(f"the K&C rig needs wheel travel: expected one of {', '.join(RIG_RUNGS)}, "
                         f"got {rung!r}")
    rig = _Rig(deck, rung)
    d = derive(deck)
    results = {}
    for axle in ("front", "rear"):
        tag = axle[0]
        kc = AxleKC(rung=rung, axle=axle)
        half = 0.5 * d.axle(axle).track
        rows = [rig.solve({tag + "l": z, tag + "r": z}) for z in BUMP]
        for key in ("z", "load", "camber", "toe", "contact_y", "spring_length"):
            kc.bump[key] = np.array([r[tag + "l"][key] for r in rows])
        kc.bump["travel"] = BUMP.copy()
        z = kc.bump["z"]
        kc.summary["wheel_rate_N_per_m"] = _slope(z, kc.bump["load"], BUMP, 0.01)
        kc.summary["camber_gain_deg_per_m"] = math.degrees(_slope(z, kc.bump["camber"], BUMP, 0.01))
        kc.summary["bump_steer_deg_per_m"] = math.degrees(_slope(z, kc.bump["toe"], BUMP, 0.01))
        scrub = _slope(z, kc.bump["contact_y"], BUMP, 0.01)
        kc.summary["lateral_scrub"] = scrub
        # Contact point moving out by dy per dz swings about a centre whose line to the
        # patch meets the centre line at h = (t / 2) dy / dz.
        kc.summary["roll_centre_height_m"] = half * scrub
        if np.all(np.isfinite(kc.bump["spring_length"])):
            kc.summary["motion_ratio"] = -_slope(z, kc.bump["spring_length"], BUMP, 0.01)
        rows = []
        for phi in np.radians(ROLL_DEG):
            dz = half * math.tan(phi)
            rows.append(rig.solve({tag + "l": -dz, tag + "r": dz}))   # positive roll: right side down
        kc.roll["roll"] = np.radians(ROLL_DEG)
        for key in ("load", "camber", "z"):
            kc.roll[f"{key}_left"] = np.array([r[tag + "l"][key] for r in rows])
            kc.roll[f"{key}_right"] = np.array([r[tag + "r"][key] for r in rows])
        # Roll moment of the pad loads about the axle centre line.
        moment = (kc.roll["load_right"] - kc.roll["load_left"]) * half
        kc.roll["moment"] = moment
        kc.summary["roll_stiffness_Nm_per_rad"] = _slope(kc.roll["roll"], moment,
                                                         np.radians(ROLL_DEG), math.radians(1.0))
        i2 = int(np.argmin(np.abs(ROLL_DEG - 2.0)))
        i0 = int(np.argmin(np.abs(ROLL_DEG)))
        to_body = math.degrees(kc.roll["camber_left"][i2] - kc.roll["camber_left"][i0])
        kc.summary["camber_to_body_in_2deg_roll_deg"] = to_body
        # The body rolling +2 deg (right side down) leans the left wheel inward by 2 deg.
        kc.summary["camber_to_ground_in_2deg_roll_deg"] = to_body - 2.0
        # Lateral force compliance: +-1 kN towards the car's centre line on both contact patches.
        inward = {tag + "l": -1.0, tag + "r": 1.0}
        push = [rig.solve({}, {n: 1000.0 * s * sign for n, s in inward.items()}) for sign in (1, -1)]
        rig.solve({})
        d_toe = push[0][tag + "l"]["toe"] - push[1][tag + "l"]["toe"]
        d_camber = push[0][tag + "l"]["camber"] - push[1][tag + "l"]["camber"]
        d_y = push[0][tag + "l"]["contact_y"] - push[1][tag + "l"]["contact_y"]
        kc.summary["lateral_compliance_steer_deg_per_kN"] = math.degrees(d_toe) / 2.0
        kc.summary["lateral_compliance_camber_deg_per_kN"] = math.degrees(d_camber) / 2.0
        kc.summary["lateral_compliance_mm_per_kN"] = -1000.0 * d_y / 2.0
        results[axle] = kc
    return results


def analytic_summary(deck: Deck, axle: str) -> dict:
    """The same figures from `fidelity.derive` (the hardpoint kinematics), for comparison."""
    a = derive(deck).as_dict()[axle]
    return {"wheel_rate_N_per_m": a["wheel_rate_N_per_m"],
            "camber_gain_deg_per_m": a["camber_gain_deg_per_m"],
            "bump_steer_deg_per_m": a["bump_steer_deg_per_m"],
            "roll_centre_height_m": a["roll_centre_height_m"],
            "motion_ratio": a["motion_ratio"],
            "roll_stiffness_Nm_per_rad": a["roll_stiffness_Nm_per_rad"]}


def write_kc(deck: Deck, results: dict, out_dir) -> list:
    """K&C tables (CSV), rig-against-analytic summary (JSON) and curves (PNG) into `out_dir`.

    Parameters
    ----------
    results : dict
        {rung: {axle: AxleKC}} from `run_kc`.
    """
    from pathlib import Path

    from fidelity.io import write_columns, write_json

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    written = []
    summary = {"analytic": {axle: analytic_summary(deck, axle) for axle in ("front", "rear")}}
    for rung, axles in results.items():
        summary[rung] = {}
        for axle, kc in axles.items():
            summary[rung][axle] = {"rig": kc.summary, "rig_vs_analytic_pct": {
                k: 100.0 * (v - summary["analytic"][axle][k]) / abs(summary["analytic"][axle][k])
                for k, v in kc.summary.items()
                if k in summary["analytic"][axle] and summary["analytic"][axle][k] != 0}}
            for test, table in (("bump", kc.bump), ("roll", kc.roll)):
                written.append(write_columns(out_dir / f"kc_{rung}_{axle}_{test}.csv", table))
    written.append(write_json(out_dir / "kc_summary.json", summary))

    fig, axes = plt.subplots(2, 4, figsize=(17, 8), constrained_layout=True)
    for row, axle in enumerate(("front", "rear")):
        ax_load, ax_camber, ax_toe, ax_roll = axes[row]
        for rung, axles in results.items():
            kc = axles[axle]
            z = kc.bump["z"] * 1000
            ax_load.plot(z, kc.bump["load"] / 1000, label=rung)
            ax_camber.plot(kc.bump["camber"] * 180 / math.pi, z, label=rung)
            ax_toe.plot(kc.bump["toe"] * 180 / math.pi, z, label=rung)
            ax_roll.plot(np.degrees(kc.roll["roll"]), kc.roll["moment"] / 1000, label=rung)
        ax_load.set(xlabel="wheel travel [mm]", ylabel="wheel load [kN]", title=f"{axle}: wheel rate")
        ax_camber.set(xlabel="camber [deg]", ylabel="wheel travel [mm]", title=f"{axle}: camber curve")
        ax_toe.set(xlabel="toe-in [deg]", ylabel="wheel travel [mm]", title=f"{axle}: bump steer")
        ax_roll.set(xlabel="roll [deg]", ylabel="roll moment [kN m]", title=f"{axle}: roll stiffness")
        for ax in axes[row]:
            ax.grid(True, alpha=0.3)
            ax.ticklabel_format(useOffset=False)
            ax.xaxis.set_major_locator(plt.MaxNLocator(5))
        ax_load.legend(fontsize=8)
    fig.suptitle(f"{deck.name}: virtual K&C rig (body fixed, wheel pads moved)")
    png = out_dir / "kc.png"
    tmp = out_dir / "kc.part.png"
    fig.savefig(tmp, dpi=100)
    plt.close(fig)
    tmp.replace(png)
    written.append(png)
    return written
