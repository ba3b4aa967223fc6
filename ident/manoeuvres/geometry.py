"""Measuring a trajectory: the crossings, interpolations, path lengths and circle fits that
the manoeuvres' metrics (`Manoeuvre.measure`) are made of. Pure numpy, no model code: the
simulator produces the trajectory, the manoeuvres only measure it, with the names and units of
the metric registry (`shipident.registry`, ../shared/CONTRACT.md).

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

from bisect import bisect_left

import numpy as np

__all__ = ["Traj", "crossing_time", "value_at", "track_length", "fit_circle", "pitch_columns",
           "lateral_speed", "lateral_peak_time", "SPEED_FRACTION", "LATERAL_PEAK_EVENT"]

#: rows in the first window of a crossing search (`_bracket`)
SCAN_WINDOW = 64
#: fraction of the final (or maximum) speed that defines time_to_speed_s
SPEED_FRACTION = 0.95
#: the name of the transcription's event at the largest lateral speed |v| (lateral_speed_pct)
LATERAL_PEAK_EVENT = "lateral_peak"
#: the largest correction `peak_value` makes to the rows' maximum, relative: the sampling error
#: y'' dt^2 / 8 of a smooth peak is below 1e-3 of it for every run of the regression table (at
#: 25 rows per L/U)
PEAK_RISE = 1e-3


# --------------------------------------------------------------------------- helpers

def _hits(lo, hi, direction):
    """Where a step from lo to hi (values minus the level) crosses it in `direction`. A row
    exactly at the level (an event row) ends the bracket that reaches it; a series that merely
    starts at the level has not crossed it."""
    if direction > 0:
        return (lo < 0) & (hi >= 0)
    if direction < 0:
        return (lo > 0) & (hi <= 0)
    return ((lo < 0) & (hi >= 0)) | ((lo > 0) & (hi <= 0))


def _bracket(t, y, level, direction=0, after=None, brackets=None):
    """(time, i, frac) of the first crossing of `level` by `y`, or None.

    Only crossings strictly after `after` count (None: anywhere in the series). The series is
    cut at `after` by inserting the interpolated value there, so a bracket that straddles
    `after` is still found. `i` and `frac` refer to the cut series and are only meaningful
    inside this module. `brackets`, if given, is every k at which rows k, k + 1 of the whole
    series cross (`_hits`), in order: searches of one series for one level then share a
    single scan (`Traj.cross_col`).
    """
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    if t.shape != y.shape or t.ndim != 1:
        raise ValueError("t and y must be 1-D arrays of the same length")
    head = None  # the cut point (after, y(after)), when the series is cut
    i0 = 0
    if after is not None:
        if t.size == 0 or after > t[-1]:
            return None
        if after > t[0]:
            i0 = int(t.searchsorted(after, side="right"))  # the first row later than after
            head = (float(after), value_at(t, y, after))
    n = t.size - i0 + (head is not None)
    if n < 2:
        return None

    if head is not None:  # the bracket from the cut point to the first later row
        lo, hi = head[1] - level, float(y[i0]) - level
        if _hits(lo, hi, direction):
            frac = -lo / (hi - lo)
            return head[0] + frac * (float(t[i0]) - head[0]), 0, frac
    if brackets is not None:
        j = int(brackets.searchsorted(i0))
        if j == brackets.size:
            return None
        i = int(brackets[j])
        lo, hi = y[i] - level, y[i + 1] - level
        frac = float(-lo / (hi - lo))
        return float(t[i] + frac * (t[i + 1] - t[i])), i - i0 + (head is not None), frac
    # The rows are scanned in windows growing fourfold from SCAN_WINDOW: the first crossing
    # is mostly a few dozen rows on (the next event of a zig-zag or a turn), where a scan of
    # the whole series would cost more than the rest of the call. Windows overlap by a row,
    # so every bracket is tested once, in order.
    start, width = i0, SCAN_WINDOW
    while start < t.size - 1:
        stop = min(t.size, start + width + 1)
        d = y[start:stop] - level
        idx = np.flatnonzero(_hits(d[:-1], d[1:], direction))
        if idx.size:
            j = int(idx[0])
            frac = float(-d[j] / (d[j + 1] - d[j]))
            i = start + j
            return float(t[i] + frac * (t[i + 1] - t[i])), i - i0 + (head is not None), frac
        start, width = stop - 1, 4 * width
    return None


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
    # Python floats (.item): the same IEEE arithmetic as numpy's scalars, at a third the cost
    if t.size == 0 or not (t.item(0) <= t_star <= t.item(-1)):
        raise ValueError(f"t_star={t_star!r} is outside the time range of the trajectory")
    i = int(t.searchsorted(t_star, side="left"))
    t_hi = t.item(i)
    if t_hi == t_star:
        return y.item(i)
    t_lo, y_lo = t.item(i - 1), y.item(i - 1)
    return y_lo + (t_star - t_lo) / (t_hi - t_lo) * (y.item(i) - y_lo)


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


# --------------------------------------------------------------------------- a trajectory

class Traj:
    """A trajectory as the manoeuvres measure it: column access and the pieces every
    manoeuvre uses, measured from t = 0 (`t_start`; approach rows before it are ignored).

    Parameters
    ----------
    traj : pandas.DataFrame or mapping of arrays
        Time-ordered rows with the columns listed in this module's docstring.

    Raises
    ------
    ValueError
        If the rows are not in time order.
    """

    def __init__(self, traj):
        self.df = traj
        self.t = _col(traj, "t")
        if self.t.size and (self.t[1:] < self.t[:-1]).any():
            raise ValueError("trajectory rows must be in time order")
        # Metrics count from the first order at t = 0; any approach rows before it are
        # ignored by starting every search there.
        self.t_start = max(float(self.t[0]), 0.0) if self.t.size else 0.0
        self._track = None
        self._cols = {}
        self._brackets = {}  # (column, sign, level, direction) -> (series, bracket indices)

    def col(self, name):
        if name not in self._cols:  # pandas column access is slow; each column is read often
            self._cols[name] = _col(self.df, name)
        return self._cols[name]

    def has(self, name):
        return name in _names(self.df)

    def cross(self, y, level, direction=0, after=None):
        return crossing_time(self.t, y, level, direction,
                             self.t_start if after is None else after)

    def _value(self, y, t_star):
        """`value_at(self.t, y, t_star)` (y a float array: its conversion costs nothing)."""
        return value_at(self.t, y, t_star)

    def cross_col(self, name, level, direction=0, after=None, sign=1.0):
        """`cross` of the column `name` times `sign` (+1 or -1, exact), the same time to the
        last bit: the series' brackets of `level` are found in one scan and kept, for
        manoeuvres that search one series for one level many times (a zig-zag's executes and
        overshoots); each search is then `_bracket`'s arithmetic at one bracket."""
        key = (name, sign, level, direction)
        hit = self._brackets.get(key)
        if hit is None:
            # sign * y - level has the sign of y - sign * level times sign (negation is exact,
            # and a difference of two doubles is zero only where they are equal): the
            # brackets of `_hits` on sign * y - level, found on y itself
            col = self.col(name)
            lo, hi, lev, up = col[:-1], col[1:], sign * level, sign * direction
            if up > 0:
                found = (lo < lev) & (hi >= lev)
            elif up < 0:
                found = (lo > lev) & (hi <= lev)
            else:
                found = ((lo < lev) & (hi >= lev)) | ((lo > lev) & (hi <= lev))
            hit = self._brackets[key] = (col, found.nonzero()[0].tolist())
        t, (col, brackets) = self.t, hit
        after = self.t_start if after is None else after
        if t.size == 0 or after > t.item(-1):
            return None
        i0 = 0
        if after > t.item(0):  # the series cut at `after`, as `_bracket` cuts it
            i0 = int(t.searchsorted(after, side="right"))
            if i0 == t.size:
                return None  # only the cut point itself is left
            lo, hi = sign * self._value(col, after) - level, sign * col.item(i0) - level
            if _hits(lo, hi, direction):
                frac = -lo / (hi - lo)
                return after + frac * (t.item(i0) - after)
        elif t.size < 2:
            return None
        # the brackets as a list: bisect on a few dozen ints beats a numpy call
        j = bisect_left(brackets, i0)
        if j == len(brackets):
            return None
        i = brackets[j]
        lo, hi = sign * col.item(i) - level, sign * col.item(i + 1) - level
        frac = -lo / (hi - lo)
        t_i = t.item(i)
        return t_i + frac * (t.item(i + 1) - t_i)

    def at(self, name, t_star):
        return self._value(self.col(name), t_star)

    def track_to(self, t_star):
        """Path length (m) from t = 0 to t_star."""
        # only the rows up to the first past t_star: a cumulative sum's prefix is the sum of
        # the prefix, to the last bit, and a zig-zag's initial turning track is an early part
        k = min(int(self.t.searchsorted(t_star, side="right")) + 1, self.t.size)
        if self._track is None or self._track.size < k:
            self._track = track_length(self.col("x0")[:k], self.col("y0")[:k])
        t = self.t[:self._track.size]
        return value_at(t, self._track, t_star) - value_at(t, self._track, self.t_start)

    def reach_time(self, y, level):
        """First time y reaches `level` from below, t = 0 if it is there already."""
        if value_at(self.t, y, self.t_start) >= level:
            return self.t_start
        return self.cross(y, level, +1)


def lateral_speed(tr: Traj, U0: float) -> dict:
    """{"lateral_speed_pct": 100 max |v| / U0} over the run from t = 0 (U0 in m/s), or {}
    without a lateral speed column or approach speed. A maximum between rows is refined by
    `peak_value`, so the value does not depend on where the rows fall on the peak."""
    if U0 > 0 and tr.has("v"):
        k0 = int(np.searchsorted(tr.t, tr.t_start, side="left"))  # rows are in time order
        v = tr.col("v")[k0:]
        if v.size:
            ends = None
            if tr.has("event"):
                ev = tr.df["event"]
                at = ev.iloc.__getitem__ if hasattr(ev, "iloc") else ev.__getitem__
                ends = lambda j: bool(at(k0 + j))  # noqa: E731
            return {"lateral_speed_pct": 100.0 * peak_value(tr.t[k0:], np.abs(v), ends) / U0}
    return {}


def lateral_peak_time(tr: Traj) -> float | None:
    """The time (s) of the row with the largest |v| from t = 0, where lateral_speed_pct is
    measured, if it lies strictly inside the run (|v| rises to it and falls after it, so the
    rate of v is zero there); None when the largest |v| is on the first or last row, or the
    trajectory has no lateral speed."""
    if not tr.has("v"):
        return None
    inside = tr.t >= tr.t_start
    v, t = np.abs(tr.col("v")[inside]), tr.t[inside]
    if v.size < 3:
        return None
    k = int(np.argmax(v))
    return float(t[k]) if 0 < k < v.size - 1 and v[k] > 0 else None
def peak_value(t, y, ends=None):
    """max(y) over rows (t, y), refined by the vertex of a parabola through three rows
    around the largest: the rows' maximum misses a smooth peak by y'' dt^2 / 8 (1e-4
    relative on a zig-zag's sway peak at 25 rows per L/U), the vertex by O(dt^3).

    `ends(j)` is true for a row where a phase ends (an event: the orders change and y'' jumps
    there); a parabola is fitted only to three rows with no such row in the middle, so it never
    straddles the jump. A vertex counts only between its outer rows and above
    the rows' maximum, and only where it rises above its row by at most a quarter of that row's
    drop to its lower neighbour (so on any parabola sampled evenly with its largest sample in
    the middle) and by at most PEAK_RISE of its value: rows that do not resolve a smooth peak
    (a kink such as |v| through zero, a jump, noise in measured rows) keep the rows' maximum."""
    t, y = np.asarray(t, dtype=float), np.asarray(y, dtype=float)
    i = int(np.argmax(y))
    best = y.item(i)
    for j in (i - 1, i, i + 1):
        if not 0 < j < len(y) - 1 or (ends is not None and ends(j)):
            continue
        t0, t1, t2 = t.item(j - 1), t.item(j), t.item(j + 1)
        y0, y1, y2 = y.item(j - 1), y.item(j), y.item(j + 1)
        a, b = t1 - t0, t2 - t1
        if not min(a, b) > 1e-6 * max(a, b):
            continue
        # y = y1 + s (t - t1) + c (t - t1)^2 through the three rows
        s = ((y2 - y1) * a * a + (y1 - y0) * b * b) / (a * b * (a + b))
        c = ((y2 - y1) * a - (y1 - y0) * b) / (a * b * (a + b))
        rise = -s * s / (4 * c) if c < 0 else 0.0
        drop = y1 - min(y0, y2)
        if c < 0 and -a <= -s / (2 * c) <= b and rise <= 0.25 * drop \
                and rise <= PEAK_RISE * abs(y1):
            best = max(best, y1 + rise)
    return best
