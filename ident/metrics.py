"""Manoeuvre metrics computed from a simulated trajectory, named and unit-ed as the metric
registry (`shipident.registry`, docs/cli.md) says.

Definitions follow IMO MSC/Circ.1053 (turning circle, zig-zag, stopping) and ITTC 7.5-04-02-01
(speed loss, drift angle). Pure numpy/pandas, no model code: the simulator produces the
trajectory, this module only measures it.

The trajectory (`traj`, a pandas DataFrame, time-ordered rows):

    t        s     0 at the first rudder/engine order (rows before 0, if any, are the approach)
    u, v     m/s   ship axes at midship, v to starboard
    r        rad/s positive turning to starboard
    x0, y0   m     earth axes, x0 along the initial heading, y0 to starboard
    psi      rad   heading from the initial heading, + to starboard, unwrapped
    delta    rad   rudder angle
    U        m/s   speed through water
    pitch_pct or pitch_pct_1, pitch_pct_2, ...   % of design pitch, per shaft (optional)
    event    str   name of the event the simulator located exactly at this row, else ""

Every crossing ("when psi first reaches 90 deg", "when u first crosses zero") is a linear
interpolation in the crossing variable between the two rows that bracket it. The simulator puts
a row exactly at each event it locates, where that interpolation is exact; on a plain dense
trajectory it is accurate to O(dt^2).

A metric that the trajectory does not let us define is absent from the result, never None or
NaN (a turn that never reaches 180 deg has no tactical diameter).
"""

import math

import numpy as np

__all__ = ["compute_metrics", "crossing_time", "value_at", "track_length",
           "geometric_turning_radius", "fit_circle", "pitch_columns"]

#: heading change (rad) a turn must reach before its last row counts as the steady turn. The
#: tolerance absorbs round-off when the simulator stops exactly at a 360 deg event.
STEADY_TURN_HEADING_RAD = 2.0 * math.pi
_HEADING_TOL_RAD = 1e-9

#: fraction of the final (or maximum) speed that defines time_to_speed_s
SPEED_FRACTION = 0.95


# --------------------------------------------------------------------------- helpers

def _bracket(t, y, level, direction=0, after=None):
    """(time, i, frac) of the first crossing of `level` by `y`, or None.

    Only crossings strictly after `after` count (None: anywhere in the series). The series is
    cut at `after` by inserting the interpolated value there, so a bracket that straddles
    `after` is still found. `i` and `frac` refer to the cut series and are only meaningful
    inside this module.
    """
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    if t.shape != y.shape or t.ndim != 1:
        raise ValueError("t and y must be 1-D arrays of the same length")
    if after is not None:
        if t.size == 0 or after > t[-1]:
            return None
        if after > t[0]:
            keep = t > after
            y_after = value_at(t, y, after)
            t = np.concatenate(([after], t[keep]))
            y = np.concatenate(([y_after], y[keep]))
    if t.size < 2:
        return None
    d = y - level
    lo, hi = d[:-1], d[1:]
    # A row exactly at the level (an event row) ends the bracket that reaches it; a series
    # that merely starts at the level has not crossed it.
    up = (lo < 0) & (hi >= 0)
    down = (lo > 0) & (hi <= 0)
    if direction > 0:
        hit = up
    elif direction < 0:
        hit = down
    else:
        hit = up | down
    idx = np.flatnonzero(hit)
    if idx.size == 0:
        return None
    i = int(idx[0])
    frac = float(-lo[i] / (hi[i] - lo[i]))
    return float(t[i] + frac * (t[i + 1] - t[i])), i, frac


def crossing_time(t, y, level, direction=0, after=None):
    """First time (s, the unit of `t`) at which `y` crosses `level`, or None if it never does.

    Linear interpolation between the two rows that bracket the crossing, so a row placed
    exactly on the level gives that row's time exactly. `direction`: +1 upward only, -1
    downward only, 0 either. Reaching the level counts as crossing it (a series that touches
    the level and turns back has reached it); a series that starts on the level has not
    crossed it until it leaves and comes back. `after` (same unit as `t`): only crossings
    strictly later than this time count. `t` must be non-decreasing; `y` and `level` share
    any unit.
    """
    hit = _bracket(t, y, level, direction, after)
    return None if hit is None else hit[0]


def value_at(t, y, t_star):
    """`y` linearly interpolated at time `t_star` (units of `y`; `t`, `t_star` in s).

    `t` must be non-decreasing; at a repeated time (a row duplicated at a phase boundary) the
    first of the rows is used. Raises ValueError if `t_star` lies outside [t[0], t[-1]].
    """
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    if t.size == 0 or not (t[0] <= t_star <= t[-1]):
        raise ValueError(f"t_star={t_star!r} is outside the time range of the trajectory")
    i = int(np.searchsorted(t, t_star, side="left"))
    if t[i] == t_star:
        return float(y[i])
    t_lo, t_hi = t[i - 1], t[i]
    return float(y[i - 1] + (t_star - t_lo) / (t_hi - t_lo) * (y[i] - y[i - 1]))


def track_length(x0, y0):
    """Cumulative path length (m) along the positions x0, y0 (m): 0 at the first row.

    The length of the polygon through the rows, which is the trapezoid rule for the
    integral of sqrt(x0'^2 + y0'^2) dt to second order in the step; on a circle of radius R
    the relative error is (ds/R)^2 / 24 for a step ds along the track.
    """
    x0 = np.asarray(x0, dtype=float)
    y0 = np.asarray(y0, dtype=float)
    steps = np.hypot(np.diff(x0), np.diff(y0))
    return np.concatenate(([0.0], np.cumsum(steps)))


def fit_circle(x, y):
    """Least-squares circle through points x, y (m): (xc, yc, radius), radius = mean distance
    of the points from the centre (m).

    The algebraic (Kasa) fit: solve x^2 + y^2 = 2 a x + 2 b y + c for the centre (a, b). It is
    exact for points on a circle and needs at least three points not on a line.
    """
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    if x.size < 3:
        raise ValueError("a circle fit needs at least three points")
    # Centre the data first: the normal equations are then well conditioned even far from
    # the origin.
    mx, my = x.mean(), y.mean()
    xs, ys = x - mx, y - my
    A = np.column_stack((2.0 * xs, 2.0 * ys, np.ones_like(xs)))
    (a, b, _), *_ = np.linalg.lstsq(A, xs * xs + ys * ys, rcond=None)
    xc, yc = a + mx, b + my
    return float(xc), float(yc), float(np.mean(np.hypot(x - xc, y - yc)))


def _col(traj, name):
    """Column `name` of a trajectory (a DataFrame or a mapping of arrays) as float array."""
    return np.asarray(traj[name], dtype=float)


def _names(traj):
    return traj.columns if hasattr(traj, "columns") else traj.keys()


def pitch_columns(traj):
    """Names of the per-shaft pitch columns (% of design pitch), port first: `pitch_pct` for a
    single shaft, or `pitch_pct_1`, `pitch_pct_2`, ... sorted by shaft number."""
    cols = [c for c in _names(traj) if isinstance(c, str) and c.startswith("pitch_pct")]
    single = [c for c in cols if c == "pitch_pct"]
    numbered = []
    for c in cols:
        suffix = c[len("pitch_pct_"):] if c.startswith("pitch_pct_") else ""
        if suffix.isdigit():
            numbered.append((int(suffix), c))
    return single + [c for _, c in sorted(numbered)]


def _turn_sign(spec, psi):
    """+1 for a turn to starboard, -1 to port: the sign of the steering angle, or, for
    `turn:0` (turning on differential thrust), the sign of the heading change at the end."""
    if spec.delta_deg:
        return 1.0 if spec.delta_deg > 0 else -1.0
    return -1.0 if psi[-1] < 0 else 1.0


def geometric_turning_radius(spec, traj):
    """Radius (m) of the circle fitted by least squares to the midship positions over the
    last full revolution (heading within 360 deg of its final value), or None if the heading
    did not change by 360 deg.

    A check on `turning_radius_m` = U/|r| at the last row: both agree when the turn is steady
    and there is no current (a current drifts the track and distorts the circle, so the fitted
    circle then differs from U/r). Not a registry metric; the simulator may compare the two.
    """
    psi = _col(traj, "psi")
    if psi.size < 3:
        return None
    heading = _turn_sign(spec, psi) * psi
    if heading.max() < STEADY_TURN_HEADING_RAD - _HEADING_TOL_RAD:
        return None
    last = heading >= heading[-1] - 2.0 * math.pi
    _, _, radius = fit_circle(_col(traj, "x0")[last], _col(traj, "y0")[last])
    return radius


# --------------------------------------------------------------------------- metrics

class _Traj:
    """Column access and the pieces every manoeuvre uses, measured from t = 0."""

    def __init__(self, traj):
        self.df = traj
        self.t = _col(traj, "t")
        if self.t.size and np.any(np.diff(self.t) < 0):
            raise ValueError("trajectory rows must be in time order")
        # Metrics count from the first order at t = 0; any approach rows before it are
        # ignored by starting every search there.
        self.t_start = max(float(self.t[0]), 0.0) if self.t.size else 0.0
        self._track = None
        self._cols = {}

    def col(self, name):
        if name not in self._cols:  # pandas column access is slow; each column is read often
            self._cols[name] = _col(self.df, name)
        return self._cols[name]

    def has(self, name):
        return name in _names(self.df)

    def cross(self, y, level, direction=0, after=None):
        return crossing_time(self.t, y, level, direction,
                             self.t_start if after is None else after)

    def at(self, name, t_star):
        return value_at(self.t, self.col(name), t_star)

    def track_to(self, t_star):
        """Path length (m) from t = 0 to t_star."""
        if self._track is None:
            self._track = track_length(self.col("x0"), self.col("y0"))
        return (value_at(self.t, self._track, t_star)
                - value_at(self.t, self._track, self.t_start))

    def reach_time(self, y, level):
        """First time y reaches `level` from below, t = 0 if it is there already."""
        if value_at(self.t, y, self.t_start) >= level:
            return self.t_start
        return self.cross(y, level, +1)


def _lateral_speed(tr, U0):
    if U0 > 0 and tr.has("v"):
        v = tr.col("v")[tr.t >= tr.t_start]
        if v.size:
            return {"lateral_speed_pct": 100.0 * float(np.max(np.abs(v))) / U0}
    return {}


def _turn(spec, tr, L, U0):
    psi = tr.col("psi")
    s = _turn_sign(spec, psi)
    heading = s * psi  # heading change in the turning direction, rad
    out = {}
    t90 = tr.cross(heading, math.pi / 2, +1)
    if t90 is not None:
        out["advance_m"] = tr.at("x0", t90)
        out["transfer_m"] = abs(tr.at("y0", t90))
    t180 = tr.cross(heading, math.pi, +1)
    if t180 is not None:
        out["tactical_diameter_m"] = abs(tr.at("y0", t180))
    if heading[tr.t >= tr.t_start].max() >= STEADY_TURN_HEADING_RAD - _HEADING_TOL_RAD:
        u, v, r, U = (float(tr.col(c)[-1]) for c in ("u", "v", "r", "U"))
        if r != 0.0:
            out["turning_radius_m"] = U / abs(r)
            out["turning_diameter_m"] = 2.0 * U / abs(r)
        if U0 > 0:
            out["speed_loss_pct"] = 100.0 * (1.0 - U / U0)
        out["drift_angle_deg"] = abs(math.degrees(math.atan2(-v, u)))
        if U > 0:
            out["yaw_rate_nd"] = abs(r) * L / U
        cols = pitch_columns(tr.df)
        if cols:
            out["pitch_ratio_pct"] = [float(tr.col(c)[-1]) for c in cols]
    out.update(_lateral_speed(tr, U0))
    return out


def _zigzag(spec, tr, U0):
    psi = tr.col("psi")
    r = tr.col("r")
    PSI = math.radians(spec.psi_deg)
    side = 1.0 if spec.first == "starboard" else -1.0
    out = {}
    executes, overshoots = [], []
    after = tr.t_start
    # The k-th execute (k = 2, 3, ...) is where the heading passes the threshold on the side
    # the rudder last pointed to; the swing then stops where the yaw rate changes sign, and
    # the next execute is on the other side.
    while len(executes) < spec.n:
        t_exec = tr.cross(side * psi, PSI, +1, after)
        if t_exec is None:
            break
        executes.append(t_exec)
        t_peak = tr.cross(side * r, 0.0, -1, t_exec)
        if t_peak is None:
            break
        overshoots.append(math.degrees(abs(tr.at("psi", t_peak)) - PSI))
        after, side = t_peak, -side
    if executes:
        out["execute_time_s"] = executes
    if overshoots:
        out["overshoot_deg"] = overshoots
    t_first = tr.cross(np.abs(psi), PSI, +1)
    if t_first is not None:
        out["initial_turning_track_m"] = tr.track_to(t_first)
    out.update(_lateral_speed(tr, U0))
    return out


def _stop(tr, U0):
    out = {}
    t_stop = tr.cross(tr.col("u"), 0.0, -1)
    if t_stop is not None:
        out["stop_time_s"] = t_stop
        out["head_reach_m"] = tr.at("x0", t_stop)
        out["track_reach_m"] = tr.track_to(t_stop)
    times = [tr.cross(tr.col(c), 0.0, 0) for c in pitch_columns(tr.df)]
    times = [x for x in times if x is not None]
    if times:
        out["zero_pitch_time_s"] = min(times)
    out.update(_lateral_speed(tr, U0))
    return out


def _straightrun(spec, tr):
    t_run = tr.cross(tr.col("x0"), spec.distance_m, +1)
    if t_run is None or t_run <= 0:
        return {}
    U = tr.col("U")
    inside = (tr.t >= tr.t_start) & (tr.t <= t_run)
    u_max = max([tr.at("U", t_run), *U[inside]])
    out = {"run_time_s": t_run, "max_speed_m_s": float(u_max),
           "mean_speed_m_s": spec.distance_m / t_run}
    t_speed = tr.reach_time(U, SPEED_FRACTION * u_max)
    if t_speed is not None:
        out["time_to_speed_s"] = t_speed
    return out


def _accel(tr):
    U = tr.col("U")[tr.t >= tr.t_start]
    out = {"max_speed_m_s": float(U.max())}
    t_speed = tr.reach_time(tr.col("U"), SPEED_FRACTION * float(U[-1]))
    if t_speed is not None:
        out["time_to_speed_s"] = t_speed
    return out


def _williamson(tr, U0):
    out = {}
    # The Williamson turn swings to one side and then through the original heading to the
    # other, so the 90 deg point may be on either side: the first time |psi| gets there.
    t90 = tr.cross(np.abs(tr.col("psi")), math.pi / 2, +1)
    if t90 is not None:
        out["advance_m"] = tr.at("x0", t90)
        out["transfer_m"] = abs(tr.at("y0", t90))
    out.update(_lateral_speed(tr, U0))
    return out


def compute_metrics(spec, traj, L, U0):
    """Registry metrics of the manoeuvre `spec` (a `ManoeuvreSpec`) measured on `traj`.

    `L` ship length (m), `U0` approach speed (m/s). Returns {registry name: value} in registry
    units (m, s, deg, %, m/s, - for `_nd`), list metrics as lists of floats. Only metrics the
    trajectory defines are present. Distances and angles are magnitudes, so a port turn gives
    the same values as its mirror image to starboard.

    turn (`turn:DELTA`, DELTA < 0 to port; for `turn:0`, turning on differential thrust, the
    direction is the sign of the final heading change):
        advance_m            x0 when the heading change first reaches 90 deg
        transfer_m           |y0| at that moment
        tactical_diameter_m  |y0| when the heading change first reaches 180 deg
      steady quantities, taken at the LAST ROW and reported only when the heading change has
      reached at least 360 deg (the simulator runs the turn on until it is steady):
        turning_radius_m     U / |r| (midship moves on a circle of radius U/r when steady);
                             `geometric_turning_radius` gives the circle fitted to the last
                             revolution as a check, and agrees without current
        turning_diameter_m   2 turning_radius_m
        speed_loss_pct       100 (1 - U / U0)
        drift_angle_deg      |atan2(-v, u)|
        yaw_rate_nd          |r| L / U
        pitch_ratio_pct      final pitch per shaft (% of design), if pitch columns exist
      lateral_speed_pct      100 max|v| / U0 over the run (also zigzag, stop, williamson)

    zigzag (`zigzag:DELTA/PSI`, first to `spec.first`):
        execute_time_s       times of the 2nd, 3rd, ... rudder executes: the heading passes
                             +PSI, -PSI, +PSI, ... (-PSI first for first=port), each side
                             searched after the previous swing has turned back
        overshoot_deg        for each of those executes, |psi| at the next zero of the yaw
                             rate minus PSI
        initial_turning_track_m  path length from t = 0 until |psi| first reaches PSI
      Both lists hold at most `spec.n` values, as many as the trajectory contains; an
      execute whose swing has not turned back by the last row has no overshoot yet.

    crashstop / stop:
        stop_time_s          when u first crosses zero downward
        head_reach_m         x0 then;  track_reach_m: path length from t = 0 until then
        zero_pitch_time_s    first time any shaft's pitch crosses zero (pitch columns only)

    straightrun (`straightrun:DISTANCE`, from rest):
        run_time_s           when x0 reaches DISTANCE
        max_speed_m_s        max U up to then;  mean_speed_m_s = DISTANCE / run_time_s
        time_to_speed_s      first time U reaches 95 % of max_speed_m_s

    accel: max_speed_m_s = max U; time_to_speed_s = first time U reaches 95 % of the speed
    at the last row (the final steady speed).

    williamson: advance_m, transfer_m when |psi| first reaches 90 deg (the simulator handles
    the rudder logic), lateral_speed_pct.

    spiral: defined later; returns an empty dict for now.

    Rows before t = 0 (an approach, if the simulator includes one) are not measured; path
    lengths start at t = 0.
    """
    if len(traj) == 0:
        return {}
    tr = _Traj(traj)
    kind = spec.kind
    if kind == "turn":
        out = _turn(spec, tr, L, U0)
    elif kind == "zigzag":
        out = _zigzag(spec, tr, U0)
    elif kind in ("crashstop", "stop"):
        out = _stop(tr, U0)
    elif kind == "straightrun":
        out = _straightrun(spec, tr)
    elif kind == "accel":
        out = _accel(tr)
    elif kind == "williamson":
        out = _williamson(tr, U0)
    else:  # spiral: the reverse spiral's r'(delta) curve is defined with its own protocol
        out = {}
    # A non-finite number means an undefined metric, and the registry says undefined is absent.
    clean = {}
    for name, value in out.items():
        if isinstance(value, list):
            value = [float(x) for x in value]
            if value and all(math.isfinite(x) for x in value):
                clean[name] = value
        elif value is not None and math.isfinite(value):
            clean[name] = float(value)
    return clean
