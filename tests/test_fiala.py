"""Fiala equations at hand-computed points and their structural properties (DESIGN.md)."""
import math

import numpy as np
import pytest

from tyres.fiala import FialaParameters, critical_slips, fiala_forces, fiala_point


@pytest.fixture
def tyre():
    return FialaParameters(unloaded_radius=0.3, width=0.2, vertical_stiffness=2e5,
                           vertical_damping=500.0, rolling_resistance=0.003, cslip=1e5,
                           calpha=5e4, umin=0.8, umax=1.0)


def test_linear_longitudinal_point(tyre):
    # kappa 0.01: S = 0.01, U = 1 - 0.2 * 0.01 = 0.998, U Fz = 3992 N,
    # S* = 3992 / (2 * 1e5) = 0.01996 > 0.01, so Fx = Cs kappa = 1000 N.
    fx, fy, mz = fiala_forces(tyre, 4000.0, 0.01, 0.0)
    assert fx == pytest.approx(1000.0, rel=1e-12)
    assert fy == 0.0 and mz == 0.0


def test_sliding_longitudinal_point(tyre):
    # kappa 0.1: S = 0.1, U = 0.98, U Fz = 3920 N > critical (S* = 0.0196), so
    # Fx = 3920 - 3920^2 / (4 * 0.1 * 1e5) = 3920 - 384.16 = 3535.84 N.
    fx, _, _ = fiala_forces(tyre, 4000.0, 0.1, 0.0)
    assert fx == pytest.approx(3535.84, abs=1e-6)


def test_lateral_point_below_critical(tyre):
    # alpha 0.05 rad: tan = 0.0500417, U = 1 - 0.2 * 0.0500417 = 0.98999166, U Fz = 3959.9666,
    # H = 1 - 5e4 * 0.0500417 / (3 * 3959.9666) = 0.789386, H^3 = 0.491889,
    # Fy = -3959.9666 (1 - 0.491889) = -2012.1, Mz = 3959.9666 * 0.2 * 0.210614 * 0.491889 = 82.05.
    t = math.tan(0.05)
    ufz = (1.0 - 0.2 * t) * 4000.0
    h = 1.0 - 5e4 * t / (3.0 * ufz)
    fx, fy, mz = fiala_forces(tyre, 4000.0, 0.0, 0.05)
    assert fy == pytest.approx(-ufz * (1 - h ** 3), rel=1e-12)
    assert fy == pytest.approx(-2012.1, abs=0.1)
    assert mz == pytest.approx(82.05, abs=0.01)
    assert fx == 0.0


def test_lateral_point_beyond_critical(tyre):
    # alpha 0.3 rad: tan = 0.309336, U = 0.938133, U Fz = 3752.53 N,
    # alpha* = atan(3 * 3752.53 / 5e4) = 0.2215 rad < 0.3: full slide, Fy = -U Fz, Mz = 0.
    fx, fy, mz = fiala_forces(tyre, 4000.0, 0.0, 0.3)
    assert fy == pytest.approx(-(1.0 - 0.2 * math.tan(0.3)) * 4000.0, rel=1e-12)
    assert fy == pytest.approx(-3752.53, abs=0.01)
    assert mz == 0.0


def test_slopes_at_zero_slip_are_cslip_and_calpha(tyre):
    eps = 1e-6
    fx_p, _, _ = fiala_forces(tyre, 4000.0, eps, 0.0)
    fx_m, _, _ = fiala_forces(tyre, 4000.0, -eps, 0.0)
    _, fy_p, _ = fiala_forces(tyre, 4000.0, 0.0, eps)
    _, fy_m, _ = fiala_forces(tyre, 4000.0, 0.0, -eps)
    assert (fx_p - fx_m) / (2 * eps) == pytest.approx(tyre.cslip, rel=1e-6)
    assert (fy_p - fy_m) / (2 * eps) == pytest.approx(-tyre.calpha, rel=1e-5)


@pytest.mark.parametrize("mu", [0.2, 0.5, 1.0, 1.3])
@pytest.mark.parametrize("fz", [1000.0, 4000.0, 9000.0])
def test_forces_continuous_at_critical_slips(tyre, mu, fz):
    k_star, a_star = critical_slips(tyre, fz, mu)
    d = 1e-9
    below = fiala_forces(tyre, fz, k_star * (1 - d), 0.0, mu)[0]
    above = fiala_forces(tyre, fz, k_star * (1 + d), 0.0, mu)[0]
    assert above == pytest.approx(below, abs=1e-3)
    # Slope continuous too: the sliding branch meets the linear one tangentially.
    h = 1e-7
    left = (fiala_forces(tyre, fz, k_star - h, 0.0, mu)[0] - fiala_forces(tyre, fz, k_star - 2 * h, 0.0, mu)[0]) / h
    right = (fiala_forces(tyre, fz, k_star + 2 * h, 0.0, mu)[0] - fiala_forces(tyre, fz, k_star + h, 0.0, mu)[0]) / h
    assert right == pytest.approx(left, rel=0.05)
    fy_below = fiala_forces(tyre, fz, 0.0, a_star * (1 - d), mu)[1]
    fy_above = fiala_forces(tyre, fz, 0.0, a_star * (1 + d), mu)[1]
    assert fy_above == pytest.approx(fy_below, abs=1e-3)


def test_forces_continuous_in_road_mu(tyre):
    # Friction scales U before the critical slips: a tiny change of mu is a tiny change of force.
    kappa = np.linspace(-0.5, 0.5, 2001)
    alpha = np.linspace(-0.4, 0.4, 2001)
    for mu in (0.3, 0.55, 0.8, 1.0):
        fx0, fy0, _ = fiala_forces(tyre, 4000.0, kappa, alpha, mu)
        fx1, fy1, _ = fiala_forces(tyre, 4000.0, kappa, alpha, mu + 1e-6)
        assert np.max(np.abs(fx1 - fx0)) < 0.05
        assert np.max(np.abs(fy1 - fy0)) < 0.05


@pytest.mark.parametrize("mu", [0.3, 1.0])
def test_saturation_to_u_fz(tyre, mu):
    # Full slide: S = 1, U = UMIN * mu.
    _, fy, mz = fiala_forces(tyre, 5000.0, 0.0, 1.2, mu)
    assert fy == pytest.approx(-tyre.umin * mu * 5000.0, rel=1e-12)
    assert mz == 0.0
    fx, _, _ = fiala_forces(tyre, 5000.0, 1e4, 0.0, mu)
    assert fx == pytest.approx(tyre.umin * mu * 5000.0, rel=1e-3)
    # Forces never exceed the friction limit of pure slip.
    kappa = np.linspace(-1, 1, 1001)
    fx, _, _ = fiala_forces(tyre, 5000.0, kappa, 0.0, mu)
    assert np.all(np.abs(fx) <= tyre.umax * mu * 5000.0 + 1e-9)


def test_odd_symmetry(tyre):
    rng = np.random.default_rng(1)
    kappa = rng.uniform(-1, 1, 500)
    alpha = rng.uniform(-0.5, 0.5, 500)
    fz = rng.uniform(100, 9000, 500)
    fx, fy, mz = fiala_forces(tyre, fz, kappa, alpha)
    fx_m, fy_m, mz_m = fiala_forces(tyre, fz, -kappa, -alpha)
    np.testing.assert_allclose(fx_m, -fx, rtol=1e-13, atol=1e-12)
    np.testing.assert_allclose(fy_m, -fy, rtol=1e-13, atol=1e-12)
    np.testing.assert_allclose(mz_m, -mz, rtol=1e-13, atol=1e-12)
    assert np.all(fy[alpha > 0] < 0) and np.all(fx[kappa > 0] > 0)


def test_no_load_no_force(tyre):
    assert fiala_forces(tyre, 0.0, 0.1, 0.1) == (0.0, 0.0, 0.0)
    assert fiala_forces(tyre, -50.0, 0.1, 0.1) == (0.0, 0.0, 0.0)
    fx, fy, mz = fiala_forces(tyre, np.array([-1.0, 0.0, 100.0]), 0.05, 0.05)
    assert fx[0] == fx[1] == fy[0] == fy[1] == 0.0 and fx[2] > 0


def test_broadcasting_matches_scalar(tyre):
    fz = np.array([[1000.0], [4000.0]])
    alpha = np.linspace(-0.2, 0.2, 5)
    fx, fy, mz = fiala_forces(tyre, fz, 0.02, alpha, 0.7)
    assert fy.shape == (2, 5)
    for i in range(2):
        for j in range(5):
            ref = fiala_point(tyre, float(fz[i, 0]), 0.02, float(alpha[j]), 0.7)
            assert (fx[i, j], fy[i, j], mz[i, j]) == pytest.approx(ref[:3])


def test_load_dependent_cornering_stiffness(tyre):
    from dataclasses import replace
    t = replace(tyre, calpha_load_exponent=0.6, fz_nominal=4000.0)
    eps = 1e-6
    for fz in (2000.0, 4000.0, 6000.0):
        slope = -(fiala_forces(t, fz, 0.0, eps)[1] - fiala_forces(t, fz, 0.0, -eps)[1]) / (2 * eps)
        assert slope == pytest.approx(5e4 * (fz / 4000.0) ** 0.6, rel=1e-5)


@pytest.mark.parametrize("field,value,key", [("cslip", -1.0, "CSLIP"),
                                             ("vertical_stiffness", 0.0, "VERTICAL_STIFFNESS"),
                                             ("umin", 1.2, "UMIN")])
def test_parameters_validated(tyre, field, value, key):
    from dataclasses import replace
    from tyres.fiala import TyreParameterError
    with pytest.raises(TyreParameterError, match=key):
        replace(tyre, **{field: value})
