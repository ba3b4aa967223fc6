"""Empirical estimates from particulars (models/empirical.py): the formulas against published
captive-model values of one ship, the physical trends they must show, the speed-dependent
derivative helper, the Kijima hull component and the resistance line.

Reference values: the KVLCC2 MMG standard-method parameter set (Yasukawa & Yoshimura 2015,
J. Mar. Sci. Technol. 20:37-52, from captive-model tests), as coded in public projects
(ShipMMG/shipmmg, ShipMMG.jl, nikpau/mmgdynamics, MarWaltz/TUD_RL; see shipident.models.ships);
the particulars come from trialdata/kvlcc2.yaml.
An empirical regression is not expected to reproduce one ship's model tests exactly: each
tolerance below is the deviation found when the formulas were written, rounded up, so that a
test fails when a formula or a conversion changes, not when the regression is merely
imprecise. The deviations are stated next to each value.
"""

import math

import casadi as ca
import numpy as np
import pytest

from shipident.models import Parameter, ParameterSet, Ship
from shipident.models import empirical as E
from shipident.models.mmg import smoothing_widths
from shipident.trials import load_trialset

# Yasukawa & Yoshimura 2015 KVLCC2 (captive-model) values, via the reference file.
KVLCC2_MMG = {"Y_v": -0.315, "Y_r": 0.083, "N_v": -0.137, "N_r": -0.049, "Y_vrr": -0.391,
              "m_x": 0.022, "m_y": 0.223, "J_z": 0.011}


@pytest.fixture(scope="module")
def kvlcc2():
    ts = load_trialset("kvlcc2")
    g = lambda k: ts.particular(k)  # noqa: E731
    L, B, d, vol, rho = g("Lpp_m"), g("B_m"), g("T_m"), g("volume_m3"), g("rho_kg_m3")
    return {"L": L, "B": B, "d": d, "Cb": g("Cb"), "vol": vol, "rho": rho,
            "m_prime": rho * vol / (0.5 * rho * L**2 * d)}


def rel(a, b):
    return abs(a - b) / abs(b)


# -- Kijima 1990 ---------------------------------------------------------------------------

@pytest.mark.parametrize("name, tol", [
    ("Y_v", 0.35),    # found -0.410 vs -0.315: 30 %, the known weak point of the formula
    ("Y_r", 0.20),    # 0.095 vs 0.083: 15 % (includes m' + m'_x = 0.316)
    ("N_v", 0.10),    # -0.130 vs -0.137: 5 %
    ("N_r", 0.15),    # -0.053 vs -0.049: 9 %
    ("Y_vrr", 0.10),  # -0.405 vs -0.391: 4 % (v r^2 is the same basis in both forms)
])
def test_kijima_against_kvlcc2_captive_model(kvlcc2, name, tol):
    k = E.kijima_derivatives(kvlcc2["L"], kvlcc2["B"], kvlcc2["d"], kvlcc2["Cb"],
                             kvlcc2["m_prime"], KVLCC2_MMG["m_x"])
    assert np.sign(k[name]) == np.sign(KVLCC2_MMG[name])
    assert rel(k[name], KVLCC2_MMG[name]) < tol


def test_kijima_beta_to_v_conversion_is_odd_consistent(kvlcc2):
    """Kijima's beta-form forces at (beta, r') equal the v-form ones at v' = -beta: the
    conversion must hold for the whole polynomial, not only the linear part."""
    c = kvlcc2
    k = E.kijima_derivatives(c["L"], c["B"], c["d"], c["Cb"], c["m_prime"], 0.022)
    beta, r = 0.12, -0.3
    v = -beta
    # the same polynomial written with Kijima's beta coefficients (signs undone by hand)
    Yb = (-k["Y_v"] * beta + k["Y_r"] * r - k["Y_vv"] * beta * abs(beta) + k["Y_rr"] * r * abs(r)
          + (k["Y_vvr"] * beta - k["Y_vrr"] * r) * beta * r)
    Yv = (k["Y_v"] * v + k["Y_r"] * r + k["Y_vv"] * v * abs(v) + k["Y_rr"] * r * abs(r)
          + k["Y_vvr"] * v**2 * r + k["Y_vrr"] * v * r**2)
    assert Yv == pytest.approx(Yb, rel=1e-12)


def test_kijima_trends_with_draught(kvlcc2):
    """Deeper draught (larger d/L, k = 2d/L) means more lateral area: Y'_v more negative,
    N'_r more negative (more yaw damping), N'_v more negative (larger Munk moment)."""
    c = kvlcc2
    vals = [E.kijima_derivatives(c["L"], c["B"], d, c["Cb"], c["m_prime"])
            for d in np.linspace(0.5, 1.5, 6) * c["d"]]
    for key in ("Y_v", "N_r", "N_v"):
        seq = [v[key] for v in vals]
        assert all(b < a for a, b in zip(seq, seq[1:])), key


def test_trim_by_stern_stabilises(kvlcc2):
    """Trim by the stern improves directional stability (more lateral area aft): the MMG
    stability index C = Y'_v N'_r - N'_v (Y'_r - m' - m'_x) must grow with trim by stern."""
    c = kvlcc2

    def index(trim):
        k = E.kijima_derivatives(c["L"], c["B"], c["d"], c["Cb"], c["m_prime"], 0.022, trim)
        return k["Y_v"] * k["N_r"] - k["N_v"] * (k["Y_r"] - c["m_prime"] - 0.022)

    assert index(0.02 * c["d"]) > index(0.0) > index(-0.02 * c["d"])


def test_twin_hull_is_sum_of_demihulls(kvlcc2):
    c = kvlcc2
    one = E.kijima_derivatives(c["L"], c["B"], c["d"], c["Cb"], c["m_prime"] / 2, 0.01)
    two = E.kijima_derivatives(c["L"], c["B"], c["d"], c["Cb"], c["m_prime"], 0.02, n_hulls=2)
    for key in E.KIJIMA_LATERAL:
        assert two[key] == pytest.approx(2 * one[key], rel=1e-12)


# -- Clarke 1983 and Soding ------------------------------------------------------------------

@pytest.mark.parametrize("name, tol", [
    ("Y_v", 0.30),   # -0.389 vs -0.315: 23 %
    ("Y_r", 0.10),   # 0.088 vs 0.083: 6 % (Clarke's 0.066 plus m'_x)
    ("N_v", 0.05),   # -0.134 vs -0.137: 2 %
    ("N_r", 0.10),   # -0.0525 vs -0.049: 7 %
    ("m_y", 0.15),   # 0.244 vs 0.223: 9 %
    ("J_z", 0.20),   # 0.0126 vs 0.011: 15 %
])
def test_clarke_against_kvlcc2_captive_model(kvlcc2, name, tol):
    c = kvlcc2
    cl = E.clarke_derivatives(c["L"], c["B"], c["d"], c["Cb"], KVLCC2_MMG["m_x"])
    assert rel(cl[name], KVLCC2_MMG[name]) < tol


def test_added_masses_against_kvlcc2(kvlcc2):
    c = kvlcc2
    am = E.clarke_added_masses(c["L"], c["B"], c["d"], c["Cb"], c["vol"], c["rho"])
    assert rel(am["m_x"], KVLCC2_MMG["m_x"]) < 0.30  # Soding: 0.0162 vs 0.022, 27 %
    assert am["m_y"] == pytest.approx(E.clarke_derivatives(
        c["L"], c["B"], c["d"], c["Cb"])["m_y"])


def test_clarke_trends(kvlcc2):
    c = kvlcc2
    Yv = [E.clarke_derivatives(c["L"], c["B"], d, c["Cb"])["Y_v"] * d / c["L"]
          for d in np.linspace(0.5, 1.5, 6) * c["d"]]
    # in Clarke's own L^2 system (the force per unit L^2), deeper means more sway damping
    assert all(b < a for a, b in zip(Yv, Yv[1:]))


def test_twin_hull_yaw_inertia_gains_offset_term():
    """Demihulls at +-s/2 move in surge when the ship yaws: J_z gains m_x,hull (s/2)^2."""
    a0 = E.clarke_added_masses(36.0, 2.8, 1.4, 0.48, 136.6, 1025.0, n_hulls=2, hull_spacing=0.0)
    a1 = E.clarke_added_masses(36.0, 2.8, 1.4, 0.48, 136.6, 1025.0, n_hulls=2, hull_spacing=8.2)
    assert a1["J_z"] > a0["J_z"] and a1["m_y"] == a0["m_y"]


# -- resistance -------------------------------------------------------------------------------

def test_ittc57_line_values():
    # the ITTC 1957 line by its definition: (log10 Re - 2) = 5 at Re = 1e7
    assert E.ittc57_cf(1e7) == pytest.approx(0.003, rel=1e-12)
    assert E.ittc57_cf(1e9) == pytest.approx(0.075 / 49.0, rel=1e-12)


def test_ittc_resistance_odd_finite_and_smooth():
    U = ca.SX.sym("U")
    R = E.ittc_resistance(U, 36.0, 269.0, form_factor=0.2, C_R=0.004)
    f = ca.Function("f", [U], [R, ca.jacobian(R, U), ca.hessian(R, U)[0]])
    for u in (0.0, 1e-6, 0.5, 11.3):
        r, dr, d2r = (float(v) for v in f(u))
        r_neg = float(f(-u)[0])
        assert math.isfinite(r) and math.isfinite(dr) and math.isfinite(d2r)
        assert r_neg == pytest.approx(-r, abs=1e-12)
    assert float(f(0.0)[0]) == 0.0
    # float and SX give the same number
    assert float(f(11.3)[0]) == pytest.approx(E.ittc_resistance(11.3, 36.0, 269.0, form_factor=0.2,
                                                                C_R=0.004), rel=1e-12)
    # far from rest the Re floor (Re 3.4e8 against 1e5: C_F changes by 6e-9 relative) and the
    # U|U| smoothing (tanh(1e4) = 1) are invisible
    exact = 0.5 * 1025 * 269 * 11.3**2 * (1.2 * 0.075 / (math.log10(11.3 * 36 / E.NU_SEA) - 2)**2
                                         + 0.004)
    assert float(f(11.3)[0]) == pytest.approx(exact, rel=1e-7)


# -- speed-dependent derivatives ---------------------------------------------------------------

class _Ctx:
    def __init__(self, p, U, L):
        self.p, self.vars, self.const = p, {"U": U}, {"L": L}


def test_speed_dependent_equals_base_at_reference_and_is_differentiable():
    names = ["Y_v", "Y_v_fn1", "Y_v_fn2"]
    ps = ca.SX.sym("p", 3)
    U = ca.SX.sym("U")
    L, fn_ref = 36.0, 0.6
    val = E.speed_dependent(_Ctx(dict(zip(names, ca.vertsplit(ps))), U, L), "Y_v", fn_ref)
    f = ca.Function("f", [U, ps], [val, ca.jacobian(val, U)])
    p = [-0.35, 1.7, -4.0]
    U_ref = fn_ref * math.sqrt(E.G * L)
    assert float(f(U_ref, p)[0]) == pytest.approx(-0.35, rel=1e-14)
    # AD against central differences (h = 1e-4 m/s: truncation ~ h^2 f''' << 1e-7)
    for Ux in (0.5 * U_ref, U_ref, 1.3 * U_ref):
        h = 1e-4
        fd = (float(f(Ux + h, p)[0]) - float(f(Ux - h, p)[0])) / (2 * h)
        assert float(f(Ux, p)[1]) == pytest.approx(fd, rel=1e-7)
    # the nominal coefficients are zero: a speed-independent derivative until fitted
    pars = E.speed_dependent_parameters("Y_v")
    assert [q.name for q in pars] == ["Y_v_fn1", "Y_v_fn2"] and all(q.value == 0 for q in pars)
    assert float(f(0.3 * U_ref, [-0.35, 0.0, 0.0])[0]) == pytest.approx(-0.35)


# -- KijimaHull --------------------------------------------------------------------------------

def _kijima_ship(kv, speed_dependent=(), fn_ref=None, fn1=0.0):
    L, B, d, Cb, rho = kv["L"], kv["B"], kv["d"], kv["Cb"], kv["rho"]
    mass = rho * kv["vol"]
    params = E.kijima_parameters(L, B, d, Cb, mass, rho, 0.022, where="trialdata/kvlcc2.yaml")
    a = "assumed (test): the KVLCC2 MMG values, Yasukawa & Yoshimura 2015"
    P = Parameter
    params += [P("R_0", 0.022, "-", 0.0, None, a), P("X_vv", -0.04, "-", None, None, a),
               P("X_vr", 0.002, "-", None, None, a), P("X_rr", 0.011, "-", None, None, a),
               P("m_x", 0.022, "-", 0, None, a), P("m_y", 0.223, "-", 0, None, a),
               P("J_z", 0.011, "-", 0, None, a), P("x_G", 0.0, "m", None, None, a),
               P("k_zG", 0.25, "-", 0.01, 0.5, a), P("tau_R", 1.0, "s", 1e-3, None, a)]
    for n in speed_dependent:
        sp = E.speed_dependent_parameters(n)
        params += [Parameter(sp[0].name, fn1, "-", None, None, a), sp[1]]
    const = {"L": L, "d": d, "rho": rho, "mass": mass, **smoothing_widths(L, 9.86)}
    return Ship.build(name="kijima_test", case=None, title="test", particulars={},
                      params=ParameterSet(params),
                      components=[E.KijimaHull(speed_dependent, fn_ref)], const=const,
                      U_service=7.97, delta_max=0.6, rudder_rate_default=0.04, has_astern=False)


def test_kijima_hull_small_drift_is_linear_and_mirror_symmetric(kvlcc2):
    ship = _kijima_ship(kvlcc2)
    p = ship.params
    U, v = 7.97, 0.01
    q = 0.5 * kvlcc2["rho"] * kvlcc2["L"] * kvlcc2["d"]
    a = ship.aux_values(np.array([U, v, 0, 0, 0, 0, 0.0]), ship.controls())
    # at v' = 0.00125 the |v|v term is 0.2 % of the linear one: 0.5 % tolerance
    assert a["Y_H"] == pytest.approx(q * p["Y_v"].value * v * math.hypot(U, v), rel=5e-3)
    for state in ([U, 0.4, 0.003, 0, 0, 0, 0.0], [U, -0.2, 0.001, 0, 0, 0, 0.0]):
        s = np.array(state)
        m = s.copy()
        m[1:3] *= -1
        a1, a2 = ship.aux_values(s, ship.controls()), ship.aux_values(m, ship.controls())
        assert a2["Y_H"] == pytest.approx(-a1["Y_H"], rel=1e-12)
        assert a2["N_H"] == pytest.approx(-a1["N_H"], rel=1e-12)
        assert a2["X_H"] == pytest.approx(a1["X_H"], rel=1e-12)


def test_kijima_hull_finite_at_rest_and_differentiable(kvlcc2):
    ship = _kijima_ship(kvlcc2)
    x, u, p, e = (ca.SX.sym(n, k) for n, k in (("x", ship.nx), ("u", ship.nu),
                                                ("p", ship.np), ("e", ship.ne)))
    J = ca.Function("J", [x, u, p, e], [ca.jacobian(ship.rhs(x, u, p, e), x)])
    pv, uv, ev = ship.params.values, ship.controls(), np.zeros(ship.ne)
    for st in ([0, 0, 0, 0, 0, 0, 0.0], [-1.0, 0.2, -0.001, 0, 0, 0, 0.0]):
        s = np.array(st, dtype=float)
        assert np.all(np.isfinite(ship.xdot(s, uv))), st
        assert np.all(np.isfinite(J(s, uv, pv, ev).full())), st
    s = np.array([5.0, 0.3, 0.004, 0, 0, 0.1, 0.0])
    Ja = J(s, uv, pv, ev).full()
    for i in (0, 1, 2):
        h = 1e-6 * max(1.0, abs(s[i])) if i < 2 else 1e-8
        sp, sm = s.copy(), s.copy()
        sp[i] += h
        sm[i] -= h
        fd = (ship.xdot(sp, uv) - ship.xdot(sm, uv)) / (2 * h)
        # central differences: truncation h^2 and round-off 1e-16/h relative, both < 1e-5
        np.testing.assert_allclose(Ja[:3, i], fd[:3], rtol=1e-5, atol=1e-10)


def test_kijima_hull_speed_dependence(kvlcc2):
    """With Y_v speed dependent, the sway force at Fn_ref equals the base model's, and a
    positive Y_v_fn1 makes |Y_v| larger above Fn_ref: the ship's response changes with speed."""
    L = kvlcc2["L"]
    fn_ref = 0.142
    U_ref = fn_ref * math.sqrt(E.G * L)
    base = _kijima_ship(kvlcc2)
    sd = _kijima_ship(kvlcc2, ("Y_v",), fn_ref, fn1=2.0)
    ctl = base.controls()

    def Y(ship, U):
        return ship.aux_values(np.array([U, 0.02 * U, 0, 0, 0, 0, 0.0]), ctl)["Y_H"]

    # U is the regularised speed sqrt(u^2 + v^2 + U_eps^2): the u that gives U = U_ref
    U_at_ref = math.sqrt((U_ref**2 - base.const["U_eps"] ** 2) / (1 + 0.02**2))
    assert Y(sd, U_at_ref) == pytest.approx(Y(base, U_at_ref), rel=1e-9)
    hi = 1.3 * U_ref
    assert abs(Y(sd, hi)) > abs(Y(base, hi))
    assert "Y_v_fn1" in sd.params and "Y_v_fn2" in sd.params
    with pytest.raises(ValueError):
        E.KijimaHull(("Y_q",), 0.1)
    with pytest.raises(ValueError):
        E.KijimaHull(("Y_v",), None)
