"""models/inland.py and models/resistance.py: the seed-002 (HERSO 1) hull, rudder and added-mass
models.

Checked against published numbers where there are any (ITTC 1957 line, the Holtrop & Mennen
1982 worked example, a conventional-rudder table, momentum theory, slender-body theory, the
boundary-layer law behind the seed's 5.14), and otherwise for the physics and the contract:
signs, symmetry, smooth stall, finite values at rest and astern, exact derivatives.
"""

import math

import casadi as ca
import numpy as np
import pytest

from shipident.models.inland import (
    RUDDER_PARAMS,
    CoefficientRudder,
    CrossFlowHull,
    added_inertia_yaw,
    added_mass_surge,
    aspect_ratio_lift_slope,
    cross_flow_hull_parameters,
    momentum_thickness_added_masses,
    rudder_coefficients,
    rudder_parameters,
    slipstream_area_fraction,
)
from shipident.models.mmg import smoothing_widths
from shipident.models.parameters import Parameter, ParameterSet
from shipident.models.resistance import (
    NU_FRESH_15C,
    HoltropHull,
    holtrop_mennen_1982,
    ittc57_cf,
    ufc_deep_water_lateral_drag,
)
from shipident.models.ship import Component, Ship
from shipident.trials import load_trialset

DEG = math.pi / 180
STALL_WIDTH = 4 * DEG  # CoefficientRudder's default


# -- a HERSO 1 instance ----------------------------------------------------------------------

@pytest.fixture(scope="module")
def herso():
    ts = load_trialset("herso1")
    return {k: ts.particular(k, 1) for k in ("Lpp_m", "LWL_m", "B_m", "T_m", "displacement_t",
                                             "rho_kg_m3", "Dp_m", "AR_m2", "n_rudders")}


@pytest.fixture(scope="module")
def hull(herso):
    # Particulars from shipident.trialdata/herso1.yaml; C_M, C_WP and lcb are not in the seed:
    # assumed for a box-like Johann Welker hull (nearly rectangular midship section, full
    # waterplane, centre of buoyancy slightly forward).
    return HoltropHull(L=herso["LWL_m"], B=herso["B_m"], T_F=herso["T_m"], T_A=herso["T_m"],
                       volume=herso["displacement_t"] * 1000 / herso["rho_kg_m3"], lcb=1.0,
                       C_M=0.99, C_WP=0.93)


class StubPropeller(Component):
    """Test-only thrust source: T = rho D^4 (K0 n|n| + K1 |n| u_P / D), u_P = (1 - w) u_r. It
    publishes what CoefficientRudder reads (thrust, u_P) and is mirror-symmetric."""

    name = "propeller"
    requires = ("D_P", "K0", "K1", "w_P0", "t_P")

    def forces(self, ctx):
        p, c, v = ctx.p, ctx.const, ctx.vars
        n, D = ctx.u["n_cmd"], p["D_P"]
        u_P = (1 - p["w_P0"]) * v["u_r"]
        n_abs = ca.sqrt(n**2 + c["n_eps"] ** 2)
        T = c["rho"] * D**4 * (p["K0"] * n * n_abs + p["K1"] * n_abs * u_P / D)
        ctx.publish(n=n, u_P=u_P, thrust=T)
        return (1 - p["t_P"]) * T, 0, 0


def _build(herso, hull, kind="conventional", propeller=True):
    L, d, rho = herso["Lpp_m"], herso["T_m"], herso["rho_kg_m3"]
    P = Parameter
    height = 1.8  # assumed rudder height (m): below the tunnel, within the 2.7 m draught
    k_slip = slipstream_area_fraction(herso["Dp_m"], herso["AR_m2"], herso["n_rudders"], height)
    rud = rudder_parameters(kind, A_R=herso["AR_m2"], aspect_ratio=1.5, x_R=-0.5,
                            n_blades=herso["n_rudders"], propeller=propeller, k_slip=k_slip,
                            w_R=0.2)
    S = hull.wetted_surface
    hm = holtrop_mennen_1982(5.0, hull, rho, NU_FRESH_15C)
    am = momentum_thickness_added_masses(
        rho=rho, S=S, L_WL=hull.L, B_WL=hull.B, L=L, d=d, C_Fx=float(hm["C_F"]),
        C_Rx=float(hm["R_T"] - hm["R_F"]) / (0.5 * rho * 25.0 * S),
        C_Fy=float(ittc57_cf(0.5 * hull.B / NU_FRESH_15C)),
        C_Ry=ufc_deep_water_lateral_drag(hull))
    other = [P("D_P", herso["Dp_m"], "m", 0.1, None, "trial file"),
             P("K0", 0.45, "-", None, None, "test"), P("K1", -0.35, "-", None, None, "test"),
             P("w_P0", 0.25, "-", 0.0, 0.99, "test"), P("t_P", 0.2, "-", 0.0, 0.99, "test"),
             P("m_x", am["m_x"], "-", 0.0, None, "seed 002"),
             P("m_y", am["m_y"], "-", 0.0, None, "seed 002"),
             P("J_z", am["J_z"], "-", 0.0, None, "seed 002"),
             P("x_G", 0.0, "m", None, None, "test"), P("k_zG", 0.25, "-", 0.01, 0.5, "test"),
             P("tau_R", 1.0, "s", 1e-6, None, "test")]
    params = ParameterSet(cross_flow_hull_parameters(hull, rho=rho) + rud + other)
    const = {"L": L, "d": d, "rho": rho, "mass": herso["displacement_t"] * 1000.0,
             **smoothing_widths(L, herso["Dp_m"])}
    comps = [CrossFlowHull(hull)]
    comps += [StubPropeller(), CoefficientRudder()] if propeller else [
        CoefficientRudder(propeller=False)]
    return Ship.build(name="herso1_test", case=1, title="HERSO 1 test instance", particulars={},
                      params=params, components=comps, const=const, U_service=5.0,
                      delta_max=35 * DEG, rudder_rate_default=5 * DEG, has_astern=True)


@pytest.fixture(scope="module")
def ship(herso, hull):
    return _build(herso, hull)


def state(ship, u=0.0, v=0.0, r=0.0, delta=0.0, psi=0.0):
    x = np.zeros(ship.nx)
    x[[0, 1, 2, 5, 6]] = [u, v, r, psi, delta]
    return x


def aux(ship, n=0.0, p=None, **kw):
    return ship.aux_values(state(ship, **kw), ship.controls(0.0, n), p)


def _symbolic(ship, name, wrt, n=0.0):
    """Jacobian of aux output `name` with respect to the states `wrt`, as an SX Function of
    the state (exact derivatives), at propeller revolutions n."""
    xs = ca.SX.sym("x", ship.nx)
    out = ship.aux.call({"x": xs, "u": ca.DM(ship.controls(0.0, n)),
                         "p": ca.DM(ship.params.values), "e": ca.DM.zeros(ship.ne)})[name]
    return ca.Function("f", [xs], [ca.jacobian(out, xs[wrt])])


# -- ITTC 1957 and Holtrop & Mennen 1982 -----------------------------------------------------

def test_ittc57_friction_line_at_a_known_reynolds_number():
    # c_F = 0.075 / (log10 Re - 2)^2: at Re = 1e9 exactly 0.075 / 49 = 0.0015306
    assert ittc57_cf(1e9) == pytest.approx(0.075 / 49, rel=1e-14)
    assert ittc57_cf(1e9) == pytest.approx(0.001531, abs=5e-7)
    Re = ca.SX.sym("Re")
    assert float(ca.Function("c", [Re], [ittc57_cf(Re)])(1e7)) == pytest.approx(0.075 / 25)


#: Holtrop & Mennen (1982), Int. Shipbuilding Progress 29:166-170, Sec. 5 numerical example
#: (inputs and printed results; the printed values as transcribed in a public re-implementation's
#: validation log, found by code search, not read from the paper here).
HM82_INPUT = dict(L=205.0, B=32.0, T_F=10.0, T_A=10.0, volume=37500.0, lcb=-0.75, C_M=0.98,
                  C_WP=0.75, A_BT=20.0, h_B=4.0, A_T=16.0, S_APP=50.0, one_plus_k2=1.5,
                  C_stern=10.0)
HM82_V, HM82_RHO, HM82_NU = 25 * 1852 / 3600, 1025.0, 1.1883e-6
#: name -> (printed value, tolerance, why that tolerance)
HM82_PRINTED = {
    "S": (7381.45, 1e-4, "rel; printed to 0.01 m2"),
    "one_plus_k1": (1.156, 5e-4, "abs; printed to 3 decimals"),
    "L_R": (81.385, 1e-4, "rel; printed to 1 mm"),
    "c12": (0.5102, 1e-4, "abs; 4 decimals"),
    "C_F": (0.001390, 5e-7, "abs; 6 decimals"),
    "iE": (12.08, 0.005, "abs (deg); 2 decimals"),
    "c1": (1.398, 5e-4, "abs; 3 decimals"),
    "c2": (0.7595, 5e-5, "abs"),
    "c3": (0.02119, 5e-6, "abs"),
    "c5": (0.9592, 5e-5, "abs"),
    "m1": (-2.1274, 5e-5, "abs"),
    "m2": (-0.17087, 5e-6, "abs"),
    "lambda": (0.6513, 5e-5, "abs"),
    "C_A": (0.000352, 5e-7, "abs; 6 decimals"),
    "R_F": (869.63e3, 2e-4, "rel"),
    "R_APP": (8.83e3, 1e-3, "rel; printed to 10 N"),
    # R_W = ... exp(m1 Fn^-0.9 ...): the exponent (-6.5) amplifies the rounding of the
    # printed intermediates (iE, c1 to 3-4 digits) about 6-fold
    "R_W": (557.11e3, 2e-3, "rel"),
    "R_B": (0.049e3, 0.001e3, "abs; printed to 1 N"),
    # the printed R_A = 221.98 kN implies C_A = 0.0003548, not the printed 0.000352: the paper
    # appears to apply C_A to S + S_APP (that gives 222.1 kN); the formula here uses S
    "R_A": (221.98e3, 8e-3, "rel"),
    "R_T": (1793.26e3, 2e-3, "rel; R_W and R_A as above"),
}


def test_holtrop_mennen_1982_reproduces_its_worked_example():
    res = holtrop_mennen_1982(HM82_V, HoltropHull(**HM82_INPUT), HM82_RHO, HM82_NU)
    assert res["Fn"] == pytest.approx(0.2868, abs=5e-5)
    # F_nT = 5.4 > 5: no transom resistance, printed 0; the smooth ramp (TRANSOM_EPS) leaves
    # 0.2 N of 1.8 MN
    assert 0.0 <= float(res["R_TR"]) < 1.0
    for name, (printed, tol, why) in HM82_PRINTED.items():
        got = float(res[name])
        if why.startswith("rel"):
            assert got == pytest.approx(printed, rel=tol), (name, got, printed)
        else:
            assert got == pytest.approx(printed, abs=tol), (name, got, printed)


def test_holtrop_is_differentiable_in_speed():
    h = HoltropHull(**HM82_INPUT)
    V = ca.SX.sym("V")
    R = ca.Function("R", [V], [holtrop_mennen_1982(V, h, HM82_RHO, HM82_NU)["R_T"]])
    dR = ca.Function("dR", [V], [ca.jacobian(R(V), V)])
    V0, step = HM82_V, 1e-4
    fd = (float(R(V0 + step)) - float(R(V0 - step))) / (2 * step)
    # central difference error ~ step^2 R''' / 6: far below 1e-6 relative
    assert float(dR(V0)) == pytest.approx(fd, rel=1e-6)
    assert float(R(V0)) == pytest.approx(float(holtrop_mennen_1982(V0, h, HM82_RHO,
                                                                   HM82_NU)["R_T"]), rel=1e-14)


def test_hull_resistance_is_holtrop_in_the_component(ship, hull):
    u = 5.0
    res = holtrop_mennen_1982(u, hull, ship.rho, NU_FRESH_15C)
    expected = -float(res["R_F"] * res["one_plus_k1"] + res["R_W"] + res["R_A"])
    # the component evaluates Holtrop at sqrt(u^2 + U_eps^2) and floors Re: 1e-4 relative
    # covers the U_eps^2/u^2 = 3e-5 change of the speed
    assert aux(ship, u=u)["X_H"] == pytest.approx(expected, rel=1e-4)


def test_resistance_is_odd_in_u_zero_at_rest_and_opposes_motion_astern(ship):
    for u in (0.5, 3.0, 6.0):
        ahead, astern = aux(ship, u=u)["X_H"], aux(ship, u=-u)["X_H"]
        assert ahead < 0 < astern
        assert astern == -ahead  # |u| enters only through smooth even functions
    assert aux(ship)["X_H"] == 0.0


# -- cross-flow hull -------------------------------------------------------------------------

def test_cross_flow_force_opposes_the_lateral_velocity(ship):
    for u in (0.0, 5.0, -3.0):
        for v in (0.3, 1.5):
            Y = aux(ship, u=u, v=v)["Y_H"]
            assert Y < 0, (u, v)
            assert aux(ship, u=u, v=-v)["Y_H"] == -Y  # mirror image, bit for bit


def test_pure_sway_at_rest_is_the_seed_cross_flow_integral(ship):
    # u = r = 0: w = v on the whole length; Y = -(rho/2) c_lat T L v|v| and, for ends at +-L/2,
    # no moment. Gauss-Legendre is exact for a constant; tanh(v/U_eps) = 1 to machine precision.
    v = 1.2
    a = aux(ship, v=v)
    c_lat = ship.params["c_lat"].value
    exact = -0.5 * ship.rho * c_lat * ship.const["d"] * ship.L * v * abs(v)
    assert a["Y_H"] == pytest.approx(exact, rel=1e-12)
    assert abs(a["N_H"]) < 1e-9 * abs(exact) * ship.L
    assert a["Y_lift"] == 0.0  # no lift at rest


def _closed_form(ship, v, r):
    """int w|w| dx and int x w|w| dx over -L/2..L/2, w = v + x r, in closed form."""
    L = ship.L

    def F(w):
        return w * w * abs(w) / (3 * r)

    def G(w):
        return (w**3 * abs(w) / 4 - v * w * w * abs(w) / 3) / r**2

    wa, wf = v - 0.5 * L * r, v + 0.5 * L * r
    return F(wf) - F(wa), G(wf) - G(wa)


@pytest.mark.parametrize("v, r", [(0.0, 0.02), (0.0, -0.05), (0.5, 0.02), (-0.3, 0.01),
                                  (1.0, 0.01)])
def test_cross_flow_quadrature_against_the_closed_form_integral(ship, v, r):
    # 10 Gauss points integrate w|w| (whose second derivative jumps where w = 0) to 0.5 % when
    # the zero of w lies on the hull (measured: < 2e-4 for these cases)
    a = aux(ship, v=v, r=r)
    q = -0.5 * ship.rho * ship.params["c_lat"].value * ship.const["d"]
    IY, IN = _closed_form(ship, v, r)
    assert a["N_H"] == pytest.approx(q * IN, rel=5e-3)
    if abs(v) > 0:
        assert a["Y_H"] == pytest.approx(q * IY, rel=5e-3)
    else:
        assert abs(a["Y_H"]) < 1e-9 * abs(q * IN) / ship.L  # pure yaw: ends at +-L/2 cancel


@pytest.mark.parametrize("u", [0.0, 2.0, 5.0, -3.0])
def test_yaw_is_damped_in_pure_yaw(ship, u):
    for r in (0.01, 0.05):
        N = aux(ship, u=u, r=r)["N_H"]
        assert N < 0, (u, r)
        assert aux(ship, u=u, r=-r)["N_H"] == -N


def test_linear_terms_are_the_slender_body_values(ship):
    # Slender-body theory of a plate of draught T, ends at +-L/2 (Newman 1977): in the primes
    # of (rho/2) L T U^2 and (rho/2) L^2 T U^2, Y'_v = -pi T/L, Y'_r = pi T/(2L),
    # N'_v = -pi T/(2L), N'_r = -pi T/(4L) (the leading terms of Clarke et al. 1983). The
    # cross-flow term is quadratic and adds nothing at v = r = 0.
    U, L, T, rho = 5.0, ship.L, ship.const["d"], ship.rho
    x = state(ship, u=U)
    dY = _symbolic(ship, "Y_H", [1, 2])(x).full().ravel()
    dN = _symbolic(ship, "N_H", [1, 2])(x).full().ravel()
    q = 0.5 * rho * L * T * U
    prime = {"Y_v": dY[0] / q, "Y_r": dY[1] / (q * L), "N_v": dN[0] / (q * L),
             "N_r": dN[1] / (q * L**2)}
    slender = {"Y_v": -math.pi * T / L, "Y_r": math.pi * T / (2 * L),
               "N_v": -math.pi * T / (2 * L), "N_r": -math.pi * T / (4 * L)}
    for k in slender:
        assert prime[k] == pytest.approx(slender[k], rel=1e-9), k
    # C_lift scales the lift linearly
    twice = ship.with_params(C_lift=2.0)
    xs = state(ship, u=U, v=0.01)
    assert (aux(twice, u=U, v=0.01)["Y_lift"]
            == pytest.approx(2 * ship.aux_values(xs, ship.controls(0, 0))["Y_lift"], rel=1e-12))


def test_lift_goes_astern_with_the_roles_of_bow_and_stern_swapped(ship):
    # astern the flow separates at the bow: the lift still opposes v and the yaw is still
    # damped, and for a fore-aft symmetric lateral plane the Munk moment changes sign with u
    U = 3.0
    ahead = _symbolic(ship, "N_lift", [1, 2])(state(ship, u=U)).full().ravel()
    astern = _symbolic(ship, "N_lift", [1, 2])(state(ship, u=-U)).full().ravel()
    Yv_astern = _symbolic(ship, "Y_lift", [1])(state(ship, u=-U)).full().item()
    assert Yv_astern == pytest.approx(-0.5 * math.pi * ship.rho * ship.const["d"] ** 2 * U,
                                      rel=1e-12)
    assert astern[0] == pytest.approx(-ahead[0], rel=1e-12)
    assert astern[1] < 0 and ahead[1] < 0


# -- rudder ----------------------------------------------------------------------------------

def test_positive_rudder_pushes_the_stern_to_port_and_turns_to_starboard(ship):
    n = ship.self_propulsion_rps(5.0)
    for d in (5, 20, 35):
        a = aux(ship, n=n, u=5.0, delta=d * DEG)
        assert a["Y_R"] < 0 < a["N_R"] and a["X_R"] < 0
        assert a["N_R"] == pytest.approx(ship.params["x_R"].value * ship.L * a["Y_R"],
                                         rel=1e-14)


def test_rudder_side_force_odd_and_drag_even_in_delta(ship):
    n = ship.self_propulsion_rps(5.0)
    for d in np.linspace(0.5, 70, 29):
        plus, minus = aux(ship, n=n, u=5.0, delta=d * DEG), aux(ship, n=n, u=5.0, delta=-d * DEG)
        assert minus["Y_R"] == -plus["Y_R"] and minus["N_R"] == -plus["N_R"]
        assert minus["X_R"] == plus["X_R"]
    assert aux(ship, n=n, u=5.0)["Y_R"] == 0.0


def _coefficients(kind, aspect_ratio=1.5):
    p = {q.name: q.value for q in rudder_parameters(kind, A_R=1.0, aspect_ratio=aspect_ratio,
                                                     x_R=-0.5)}

    def f(delta):
        return rudder_coefficients(delta, p["rudder_CL_a"], p["rudder_CL_stall"],
                                   p["rudder_alpha_stall"], p["rudder_CL_post"],
                                   p["rudder_CD_0"], p["rudder_CD_k"], p["rudder_CD_90"],
                                   STALL_WIDTH)
    return f, p


def test_fishtail_and_jenckel_against_conventional():
    # the assumptions of RUDDER_TYPES: fishtail and Jenckel 1.3 x the lift slope and a later
    # stall; fishtail more profile drag; Jenckel more drag when deflected
    conv, pc = _coefficients("conventional")
    fish, pf = _coefficients("fishtail")
    jenk, pj = _coefficients("jenckel")
    small = 1 * DEG
    assert fish(small)[0] / conv(small)[0] == pytest.approx(1.3, rel=0.01)
    assert pf["rudder_CD_0"] > pc["rudder_CD_0"] == pj["rudder_CD_0"]
    assert jenk(30 * DEG)[1] > fish(30 * DEG)[1] and jenk(30 * DEG)[1] > conv(30 * DEG)[1]
    grid = np.linspace(0, 70, 1401) * DEG

    def peak(f):
        return grid[np.argmax([float(f(d)[0]) for d in grid])]

    assert peak(fish) > peak(conv) + 5 * DEG
    assert max(float(fish(d)[0]) for d in grid) > max(float(conv(d)[0]) for d in grid)


#: Conventional ("normal") rudder, open water: AVEVA Hull & Outfitting manual, 'Default Rudder
#: Data' (docs.aveva.com/bundle/hull-and-outfitting/page/1122982.html, citing its Ref. 53):
#: aspect ratio -> [(angle deg, C_L, C_D)]
AVEVA_RUDDER = {
    1.0: [(5, .125, .016), (10, .265, .038), (15, .420, .078), (20, .600, .140),
          (25, .790, .234), (30, .980, .355)],
    2.0: [(5, .210, .016), (10, .435, .044), (15, .675, .090), (20, .930, .160),
          (25, 1.160, .252), (30, 1.375, .352)],
}


@pytest.mark.parametrize("aspect_ratio", sorted(AVEVA_RUDDER))
def test_conventional_rudder_against_a_published_table(aspect_ratio):
    # a two-term formula against model tests: lift within 10 % up to 30 deg, drag within 20 %
    # from 10 deg (below, C_D is the 0.01-0.02 profile drag, where 20 % is 0.003)
    f, _ = _coefficients("conventional", aspect_ratio)
    for angle, CL, CD in AVEVA_RUDDER[aspect_ratio]:
        got_L, got_D = (float(c) for c in f(angle * DEG))
        assert got_L == pytest.approx(CL, rel=0.10), (angle, got_L, CL)
        assert got_D == pytest.approx(CD, rel=0.20 if angle >= 10 else 0.25), (angle, got_D, CD)


@pytest.mark.parametrize("kind", ["conventional", "fishtail", "jenckel"])
def test_stall_is_smooth(kind):
    f, p = _coefficients(kind)
    d = ca.SX.sym("d")
    CL, CD = f(d)
    fun = ca.Function("c", [d], [CL, CD, ca.jacobian(CL, d), ca.jacobian(CD, d)])
    half = np.linspace(0, 70, 1401) * DEG  # 0.05 deg
    grid = np.concatenate([-half[:0:-1], half])  # exactly symmetric about 0
    vals = np.array([[float(v) for v in fun(g)] for g in grid])
    assert np.all(np.isfinite(vals))
    # no jump: neighbours 0.05 deg apart differ by less than 0.01
    assert np.max(np.abs(np.diff(vals[:, 0]))) < 0.01
    # the slope never exceeds 2.5 x the small-angle lift slope: a drop over about 2 stall
    # widths, not a cliff
    assert np.max(np.abs(vals[:, 2])) < 2.5 * p["rudder_CL_a"]
    # the exact derivative agrees with central differences everywhere (no kink hidden)
    fd = np.gradient(vals[:, 0], grid)
    assert np.max(np.abs(fd[1:-1] - vals[1:-1, 2])) < 1e-3 * p["rudder_CL_a"]
    # odd lift, even drag
    mid = len(grid) // 2
    assert np.array_equal(vals[mid + 1:, 0], -vals[mid - 1::-1, 0])
    assert np.array_equal(vals[mid + 1:, 1], vals[mid - 1::-1, 1])


def test_aspect_ratio_lift_slope_grows_towards_the_2d_value():
    slopes = [aspect_ratio_lift_slope(a) for a in (0.5, 1, 2, 4, 100)]
    assert all(b > a for a, b in zip(slopes, slopes[1:]))
    assert slopes[-1] == pytest.approx(2 * math.pi, rel=0.03)


def test_slipstream_is_the_momentum_theory_far_field(ship):
    # At V_A = 0 the far slipstream has (rho/2) V_inf^2 = T / A_0 (momentum theory): the
    # rudder's dynamic pressure is k_slip A_R T / A_0, linear in T.
    A0 = math.pi * ship.params["D_P"].value ** 2 / 4
    k, A_R = ship.params["k_slip"].value, ship.params["A_R"].value
    for n in (2.0, 4.0):
        a = aux(ship, n=n)
        assert a["q_R"] == pytest.approx(k * A_R * a["thrust"] / A0, rel=1e-12)
    # with headway the ship's part adds (rho/2) A_R V_A^2
    n, u = 4.0, 3.0
    a = aux(ship, n=n, u=u)
    V_A = (1 - ship.params["w_P0"].value) * u
    assert a["q_R"] == pytest.approx(0.5 * ship.rho * A_R * V_A**2 + k * A_R * a["thrust"] / A0,
                                     rel=1e-9)


def test_slipstream_area_fraction_of_the_herso_rudders(herso):
    # one blade of four (chord 10.08 / (4 x 1.8) = 1.4 m) cut by the 1.55 m nozzle jet
    f = slipstream_area_fraction(herso["Dp_m"], herso["AR_m2"], 4, 1.8)
    assert f == pytest.approx(1.55 * 1.4 / 10.08, rel=1e-12)
    assert slipstream_area_fraction(1.55, 1.0, 1, 1.0) == 1.0  # capped


def test_rudder_force_reverses_with_flow_from_astern(ship):
    a = aux(ship, u=-3.0, delta=20 * DEG)
    assert a["q_R"] < 0 and a["Y_R"] > 0 and a["X_R"] > 0  # drag still opposes the motion


def test_without_gamma_the_rudder_sees_delta_only(herso, hull, ship):
    seed = ship.with_params(gamma_R=0.0)
    n = ship.self_propulsion_rps(5.0)
    base = aux(seed, n=n, u=5.0, delta=20 * DEG)
    moving = aux(seed, n=n, u=5.0, v=-0.8, r=0.03, delta=20 * DEG)
    assert moving["Y_R"] == base["Y_R"] and moving["alpha_R"] == 20 * DEG
    # with flow straightening a starboard turn (stern moving to port) reduces the rudder's
    # angle of attack: the rudder damps the yaw, dN_R/dr < 0
    dNr = _symbolic(ship, "N_R", [2], n=n)(state(ship, u=5.0, delta=20 * DEG)).full().item()
    assert dNr < 0
    assert aux(ship, n=n, u=5.0, r=0.03, delta=20 * DEG)["alpha_R"] < 20 * DEG


def test_rudder_without_propeller_uses_its_own_wake(herso, hull):
    s = _build(herso, hull, propeller=False)
    a = s.aux_values(state(s, u=4.0, delta=10 * DEG), s.controls(0.0, 0.0))
    assert a["q_R"] == pytest.approx(0.5 * s.rho * s.params["A_R"].value * (0.8 * 4.0) ** 2,
                                     rel=1e-9)
    assert "k_slip" not in s.params and "w_R" in s.params


def test_rudder_needs_a_propeller_before_it(herso, hull, ship):
    with pytest.raises(ValueError, match="needs a propeller component before it"):
        Ship.build(name="x", case=None, title="x", particulars={}, params=ship.params,
                   components=[CrossFlowHull(hull), CoefficientRudder()], const=ship.const,
                   U_service=5.0, delta_max=0.6, rudder_rate_default=0.1, has_astern=True)


def test_parameters_have_sources_units_and_the_names_the_components_read(ship):
    assert set(RUDDER_PARAMS) <= set(ship.params.names)
    for p in ship.params:
        assert p.source and p.unit
    for kind in ("fishtail", "jenckel"):
        assert {p.name for p in rudder_parameters(kind, A_R=6.5, aspect_ratio=1.5, x_R=-0.5)} \
            == set(RUDDER_PARAMS) | {"k_slip"}
    with pytest.raises(ValueError, match="unknown rudder type"):
        rudder_parameters("becker", A_R=1.0, aspect_ratio=1.0, x_R=-0.5)


# -- the assembled ship: finite, symmetric, exact derivatives, turns the right way ------------

def _finite_everywhere(ship, x, u):
    assert np.all(np.isfinite(ship.xdot(x, u)))
    assert all(math.isfinite(v) for v in ship.aux_values(x, u).values())
    xs = ca.SX.sym("x", ship.nx)
    ps = ca.SX.sym("p", ship.np)
    f = ship.rhs(xs, u, ps, np.zeros(ship.ne))
    jac = ca.Function("j", [xs, ps], [ca.jacobian(f, xs), ca.jacobian(f, ps)])
    for J in jac(x, ship.params.values):
        assert np.all(np.isfinite(J.full()))


@pytest.mark.parametrize("where", ["rest", "rest_thrust", "astern", "astern_reversed",
                                   "crash_ahead", "tiny_u", "spin", "sway"])
def test_finite_at_rest_at_zero_revolutions_and_astern(ship, where):
    n = ship.self_propulsion_rps(5.0)
    cases = {
        "rest": (state(ship), 0.0, 0.0),
        "rest_thrust": (state(ship, delta=35 * DEG), n, 35 * DEG),
        "astern": (state(ship, u=-3.0, v=0.3, r=0.01, delta=0.3), 0.0, -0.3),
        "astern_reversed": (state(ship, u=-3.0, v=0.3, r=0.01, delta=0.3), -n, 0.3),
        "crash_ahead": (state(ship, u=5.0, delta=0.6), -n, 0.6),  # T < 0 with headway
        "tiny_u": (state(ship, u=1e-9, delta=0.1), n, 0.1),
        "spin": (state(ship, r=0.05, delta=-0.5), n, -0.5),
        "sway": (state(ship, v=1.0), 0.0, 0.0),
    }
    x, rps, dcmd = cases[where]
    _finite_everywhere(ship, x, ship.controls(dcmd, rps))


def test_at_rest_with_no_thrust_nothing_moves(ship):
    assert np.all(ship.xdot(state(ship), ship.controls(0.0, 0.0)) == 0.0)


def test_mirror_symmetry_is_exact(ship):
    n = ship.self_propulsion_rps(5.0)
    x = state(ship, u=4.5, v=-0.4, r=0.02, delta=0.3, psi=0.7)
    x[3:5] = [3.0, 2.0]
    u = ship.controls(0.35, n)
    mirror = np.array([1, -1, -1, 1, -1, -1, -1])
    xm, um = x * mirror, u * np.array([-1, 1, 1])
    assert np.array_equal(ship.xdot(xm, um), ship.xdot(x, u) * mirror)


def test_exact_derivatives_agree_with_finite_differences(ship):
    n = ship.self_propulsion_rps(5.0)
    x0 = state(ship, u=4.0, v=-0.5, r=0.015, delta=25 * DEG)
    u = ship.controls(0.4, n)
    p0 = ship.params.values
    xs, ps = ca.SX.sym("x", ship.nx), ca.SX.sym("p", ship.np)
    f = ship.rhs(xs, u, ps, np.zeros(ship.ne))
    jx, jp = (J.full() for J in ca.Function("j", [xs, ps], [ca.jacobian(f, xs),
                                                             ca.jacobian(f, ps)])(x0, p0))
    # central differences with relative steps 1e-6: truncation ~1e-12 and round-off ~1e-10
    # of the scale; 1e-6 of each column's scale leaves room for both
    for i in (0, 1, 2, 6):
        h = 1e-6 * max(1.0, abs(x0[i]))
        e = np.zeros(ship.nx)
        e[i] = h
        fd = (ship.xdot(x0 + e, u) - ship.xdot(x0 - e, u)) / (2 * h)
        assert np.allclose(jx[:, i], fd, rtol=1e-5, atol=1e-6 * np.max(np.abs(fd)) + 1e-12)
    for name in ("c_lat", "C_lift", "k_form", "C_W_scale", "gamma_R", "k_slip", "rudder_CL_a",
                 "rudder_CL_stall", "rudder_alpha_stall", "rudder_CD_k", "m_y"):
        j = ship.params.index(name)
        h = 1e-6 * max(1.0, abs(p0[j]))
        e = np.zeros(ship.np)
        e[j] = h
        fd = (ship.xdot(x0, u, p0 + e) - ship.xdot(x0, u, p0 - e)) / (2 * h)
        assert np.allclose(jp[:, j], fd, rtol=1e-5, atol=1e-6 * np.max(np.abs(fd)) + 1e-12), \
            name


def test_positive_rudder_turns_the_ship_to_starboard(ship):
    n = ship.self_propulsion_rps(5.0)
    x = ship.initial_state(5.0)
    u = ship.controls(20 * DEG, n)
    dt = 0.5
    for _ in range(120):  # 60 s, RK4
        k1 = ship.xdot(x, u)
        k2 = ship.xdot(x + dt / 2 * k1, u)
        k3 = ship.xdot(x + dt / 2 * k2, u)
        k4 = ship.xdot(x + dt * k3, u)
        x = x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    assert x[2] > 0 and x[5] > 0 and x[4] > 0  # r, psi and y0 to starboard
    assert x[1] < 0  # drifting out of the turn: the bow points inside the circle


# -- seed-002 added masses -------------------------------------------------------------------

def test_the_seeds_5_14_is_the_turbulent_boundary_layer_thickness():
    # Prandtl's 1/7-power law for a flat plate (Schlichting): delta/L = 0.37 Re^-0.2 and
    # C_F = 0.072 Re^-0.2. With C_R = 0, lambda11 = (rho/8) S L 5.14 C_F = rho S delta / 8:
    # the formula holds one eighth of the boundary layer; 5.14 vs 0.37/0.072 = 5.139: 0.02 %
    rho, S, L, Re = 1000.0, 1000.0, 80.0, 4e8
    lam = added_mass_surge(rho, S, L, 0.072 * Re**-0.2, 0.0)
    assert lam == pytest.approx(rho * S * 0.37 * L * Re**-0.2 / 8, rel=5e-4)


def test_yaw_added_inertia_of_a_uniform_distribution():
    # k66 = 1/12: lambda22 spread evenly over L_WL has yaw inertia int (lambda22/L) x^2 dx
    l22, L = 9e5, 84.5
    x, w = np.polynomial.legendre.leggauss(4)
    uniform = np.sum(0.5 * L * w * (l22 / L) * (0.5 * L * x) ** 2)
    assert added_inertia_yaw(l22, L) == pytest.approx(uniform, rel=1e-12)


def test_herso_added_masses_have_the_order_of_published_ones(ship, herso):
    # The seed gives no values. Compare the mass ratios with the MMG standard's KVLCC2
    # (m_x/m = 0.075, m_y/m = 0.76 from m'_x = 0.022, m'_y = 0.223, m' = 0.2935): the same
    # order (factor 2.5) for a much fuller, shallower hull is all that can be asked.
    m_nd = 2 * ship.mass / (ship.rho * ship.L**2 * ship.const["d"])
    mx, my = ship.params["m_x"].value / m_nd, ship.params["m_y"].value / m_nd
    assert 0.075 / 2.5 < mx < 0.075 * 2.5
    assert 0.76 / 2.5 < my < 0.76 * 2.5
    out = momentum_thickness_added_masses(rho=1000.0, S=1.0, L_WL=2.0, B_WL=1.0, L=2.0, d=1.0,
                                          C_Fx=0.0, C_Rx=8.0, C_Fy=0.0, C_Ry=8.0)
    assert (out["lambda11"], out["lambda22"], out["lambda66"]) == (2000.0, 1000.0,
                                                                  pytest.approx(1000 / 3))
    assert out["m_x"] == pytest.approx(2000.0 / (500.0 * 4.0))
    assert out["J_z"] == pytest.approx(out["lambda66"] / (500.0 * 16.0))
