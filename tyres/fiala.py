"""The ADAMS Fiala tyre model, steady state, in ISO 8855 signs.

Equations (DESIGN.md, "Fiala tyre"), with Cs = CSLIP, Ca = CALPHA, W = WIDTH:

1. S = min(1, sqrt(kappa^2 + tan^2 alpha)); U = (UMAX - (UMAX - UMIN) S) road_mu.
2. S* = U Fz / (2 Cs). |kappa| < S*: Fx = Cs kappa, else
   Fx = sign(kappa) (U Fz - (U Fz)^2 / (4 |kappa| Cs)).
3. alpha* = atan(3 U Fz / Ca). |alpha| <= alpha*: H = 1 - Ca |tan alpha| / (3 U Fz),
   Fy = -U Fz (1 - H^3) sign(alpha), Mz = U Fz W (1 - H) H^3 sign(alpha);
   else Fy = -U Fz sign(alpha), Mz = 0.

Road friction scales U *before* the critical slips are computed, so that the forces are
continuous in slip for any road_mu.

One scalar implementation in plain floats (`fiala_point`) serves the simulation's hot path,
where a numpy call on four numbers costs more than the arithmetic; `fiala_forces` broadcasts
that same function over arrays for rigs, plots and tests, so there is only one copy of the
equations to get right.
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass, fields

import numpy as np


class TyreParameterError(ValueError):
    """A tyre parameter is missing or outside its physical range.

    Parameters
    ----------
    key : str
        Parameter name as it appears in a property file (e.g. ``UMIN``).
    expected : str
        What the value should have been.
    """

    def __init__(self, key: str, expected: str):
        super().__init__(f"{key}: expected {expected}")
        self.key = key
        self.expected = expected


@dataclass(frozen=True)
class FialaParameters:
    """Parameters of one Fiala tyre, SI units.

    Parameters
    ----------
    unloaded_radius : float
        Free radius R0 [m].
    width : float
        Tread width W [m], the arm of the aligning moment.
    vertical_stiffness : float
        Radial stiffness kz [N/m].
    vertical_damping : float
        Radial damping cz [N s/m].
    rolling_resistance : float
        Rolling resistance moment arm C_rr [m]: My = -C_rr Fz sign(omega).
    cslip : float
        Longitudinal slip stiffness Cs = dFx/dkappa at zero slip [N].
    calpha : float
        Cornering stiffness Ca = -dFy/dalpha at zero slip [N/rad], at ``fz_nominal``.
    umin, umax : float
        Friction coefficient at full slide and at zero slip [-].
    relaxation_length_x, relaxation_length_y : float
        Longitudinal and lateral relaxation lengths [m] of the transient option.
    cgamma : float
        Camber stiffness [N/rad]; carried from property files, unused by Fiala.
    fz_nominal : float
        Nominal load [N] at which ``calpha`` is given.
    calpha_load_exponent : float
        Optional load sensitivity of the cornering stiffness,
        Ca(Fz) = calpha (Fz / fz_nominal) ** exponent [-]. 0 (the ADAMS Fiala) keeps Ca constant.
    """

    unloaded_radius: float
    width: float
    vertical_stiffness: float
    vertical_damping: float
    rolling_resistance: float
    cslip: float
    calpha: float
    umin: float
    umax: float
    relaxation_length_x: float = 0.0
    relaxation_length_y: float = 0.0
    cgamma: float = 0.0
    fz_nominal: float = 4000.0
    calpha_load_exponent: float = 0.0

    def __post_init__(self):
        for f in fields(self):
            value = getattr(self, f.name)
            if not isinstance(value, (int, float)) or not math.isfinite(value):
                raise TyreParameterError(FILE_KEYS[f.name], "a finite number")
        positive = ("unloaded_radius", "width", "vertical_stiffness", "cslip", "calpha",
                    "fz_nominal")
        for name in positive:
            if getattr(self, name) <= 0.0:
                raise TyreParameterError(FILE_KEYS[name], "a positive number")
        for name in ("vertical_damping", "rolling_resistance", "relaxation_length_x",
                     "relaxation_length_y", "umin"):
            if getattr(self, name) < 0.0:
                raise TyreParameterError(FILE_KEYS[name], "a number >= 0")
        if self.umax <= 0.0:
            raise TyreParameterError("UMAX", "a positive number")
        if self.umin > self.umax:
            raise TyreParameterError("UMIN", f"UMIN <= UMAX (UMIN={self.umin}, UMAX={self.umax})")

    def cornering_stiffness(self, fz: float) -> float:
        """Cornering stiffness Ca [N/rad] at load `fz` [N]."""
        if self.calpha_load_exponent == 0.0 or fz <= 0.0:
            return self.calpha
        return self.calpha * (fz / self.fz_nominal) ** self.calpha_load_exponent

    def as_dict(self) -> dict:
        """Parameters by field name, SI units."""
        return asdict(self)


# Field name -> key in ADAMS property files (and in the YAML form, lower case of the same).
FILE_KEYS = {
    "unloaded_radius": "UNLOADED_RADIUS",
    "width": "WIDTH",
    "vertical_stiffness": "VERTICAL_STIFFNESS",
    "vertical_damping": "VERTICAL_DAMPING",
    "rolling_resistance": "ROLLING_RESISTANCE",
    "cslip": "CSLIP",
    "calpha": "CALPHA",
    "umin": "UMIN",
    "umax": "UMAX",
    "relaxation_length_x": "RELAX_LENGTH_X",
    "relaxation_length_y": "RELAX_LENGTH_Y",
    "cgamma": "CGAMMA",
    "fz_nominal": "FNOMIN",
    "calpha_load_exponent": "CALPHA_LOAD_EXPONENT",
}


def fiala_point(p: FialaParameters, fz: float, kappa: float, alpha: float,
                road_mu: float = 1.0) -> tuple[float, float, float, float]:
    """Fiala forces at one operating point, plain floats.

    Parameters
    ----------
    p : FialaParameters
        The tyre.
    fz : float
        Vertical load [N]; zero or negative gives zero force.
    kappa : float
        Longitudinal slip ratio [-], > 0 driving.
    alpha : float
        Slip angle [rad], atan2(vy, |vx|).
    road_mu : float
        Road friction scale [-] applied to UMIN and UMAX.

    Returns
    -------
    fx, fy, mz : float
        Longitudinal force [N], lateral force [N], aligning moment [N m].
    dfx_dkappa : float
        Slope of fx in kappa at this point [N] (for the implicit spin coupling).
    """
    if fz <= 0.0:
        return 0.0, 0.0, 0.0, 0.0
    tan_a = math.tan(alpha)
    s = math.sqrt(kappa * kappa + tan_a * tan_a)
    if s > 1.0:
        s = 1.0
    ufz = (p.umax - (p.umax - p.umin) * s) * road_mu * fz
    if ufz <= 0.0:
        return 0.0, 0.0, 0.0, 0.0

    cs = p.cslip
    abs_k = abs(kappa)
    if abs_k < 0.5 * ufz / cs:
        fx = cs * kappa
        dfx = cs
    else:
        fx = math.copysign(ufz - ufz * ufz / (4.0 * abs_k * cs), kappa)
        dfx = ufz * ufz / (4.0 * abs_k * abs_k * cs)

    ca = p.cornering_stiffness(fz)
    abs_tan = abs(tan_a)
    if ca * abs_tan < 3.0 * ufz:
        h = 1.0 - ca * abs_tan / (3.0 * ufz)
        h3 = h * h * h
        fy = -math.copysign(ufz * (1.0 - h3), alpha) if alpha != 0.0 else 0.0
        mz = math.copysign(ufz * p.width * (1.0 - h) * h3, alpha) if alpha != 0.0 else 0.0
    else:
        fy = -math.copysign(ufz, alpha)
        mz = 0.0
    return fx, fy, mz, dfx


_fiala_ufunc = np.frompyfunc(fiala_point, 5, 4)


def fiala_forces(params: FialaParameters, fz, kappa, alpha, road_mu=1.0):
    """Fiala forces, broadcast over numpy arrays.

    Parameters
    ----------
    params : FialaParameters
        The tyre.
    fz : float or array_like
        Vertical load [N]; zero or negative gives zero force.
    kappa : float or array_like
        Longitudinal slip ratio [-], > 0 driving.
    alpha : float or array_like
        Slip angle [rad], > 0 when the contact patch slides to the left (gives fy < 0).
    road_mu : float or array_like
        Road friction scale [-].

    Returns
    -------
    fx, fy, mz : float or numpy.ndarray
        Longitudinal force [N], lateral force [N], aligning moment [N m], of the broadcast
        shape of the inputs (floats for scalar inputs).
    """
    fx, fy, mz, _ = _fiala_ufunc(params, fz, kappa, alpha, road_mu)
    if np.ndim(fx) == 0:
        return float(fx), float(fy), float(mz)
    return fx.astype(float), fy.astype(float), mz.astype(float)


def critical_slips(params: FialaParameters, fz: float, road_mu: float = 1.0) -> tuple[float, float]:
    """Critical slip ratio S* and slip angle alpha* [rad] at pure slip (S taken at the critical point).

    At pure slip U depends on the slip itself, so the critical points solve
    kappa = U(kappa) Fz / (2 Cs) and tan(alpha) = 3 U(alpha) Fz / Ca, both linear in the unknown.
    """
    du = params.umax - params.umin
    k_star = road_mu * fz * params.umax / (2.0 * params.cslip + road_mu * fz * du)
    ca = params.cornering_stiffness(fz)
    t_star = 3.0 * road_mu * fz * params.umax / (ca + 3.0 * road_mu * fz * du)
    return k_star, math.atan(t_star)
