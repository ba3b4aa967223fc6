"""Operating conditions shared by `simulate`, `synth`, `compare`, `predict` and trial files
(docs/cli.md, "Operating conditions").

Values are accepted as the command line spells them (`"1940/600"`, `"1.5@60"`, `"1/15@90"`,
`"on"`) or as YAML numbers and lists. Internally everything is SI: m/s, rev/s, m, rad for
directions is *not* used here -- directions stay in degrees, as the contract defines them
(where wind and waves come from, where a current flows to, clockwise from the initial heading).
"""

import math
from dataclasses import dataclass, field

from .errors import UserError, short_repr
from .units import convert

KEYS = ("u0", "rps", "rpm", "pitch", "lever", "csp", "rudder_rate", "depth", "current", "wind",
        "waves")


@dataclass(frozen=True)
class Conditions:
    """Operating conditions in SI. Per-shaft lists are port first; None means not given."""

    u0: float | None = None  # approach speed, m/s
    rps: tuple | None = None  # propeller revolutions per shaft, 1/s
    rpm: tuple | None = None  # engine revolutions per shaft, 1/min
    pitch: tuple | None = None  # pitch per shaft, percent of design pitch
    lever: float | None = None  # lever position, percent
    csp: bool | None = None  # crash-stop program on/off
    rudder_rate: float | None = None  # steering rate, deg/s
    depth: float | None = None  # water depth, m (None: deep water)
    current: tuple | None = None  # (speed m/s, direction deg, flowing to)
    wind: tuple | None = None  # (speed m/s, direction deg, coming from)
    waves: tuple | None = None  # (height m, length m, direction deg, coming from)
    given: dict = field(default_factory=dict, compare=False)  # as written, for JSON output

    def replace(self, **changes):
        """A copy with some fields changed (SI values)."""
        values = {k: getattr(self, k) for k in KEYS}
        values.update(changes)
        return Conditions(**values, given=dict(self.given))


def _num(value, key, lo=None, hi=None, allow_zero=True):
    if isinstance(value, bool):
        raise UserError(f"condition {key!r}: {short_repr(value)} is not a number")
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise UserError(f"condition {key!r}: {short_repr(value)} is not a number") from None
    if not math.isfinite(x):
        raise UserError(f"condition {key!r}: value must be finite, got {short_repr(value)}")
    if lo is not None and x < lo or hi is not None and x > hi or (not allow_zero and x == 0):
        raise UserError(f"condition {key!r}: {x:g} is outside its range [{lo}, {hi}]")
    return x


def _per_shaft(value, key, lo, hi):
    if isinstance(value, (list, tuple)):
        parts = list(value)
    else:
        parts = str(value).split("/")
    if not parts or len(parts) > 8:
        raise UserError(f"condition {key!r}: expected VALUE or VALUE/VALUE/..., "
                        f"got {short_repr(value)}")
    return tuple(_num(p, key, lo, hi) for p in parts)


def _speed(value, key):
    """A speed: a number in m/s, or a string with a unit ("22.5 kn", "11 km/h", "3 m/s")."""
    if isinstance(value, str):
        text = value.strip()
        for unit in ("km/h", "m/s", "kn"):
            if text.endswith(unit):
                x = _num(text[: -len(unit)], key)
                return convert(x, unit, "m/s")
    return _num(value, key)


def _at(value, key, n_before):
    """Parse "A@DIR" or "A/B@DIR" (or a mapping) into floats."""
    if isinstance(value, dict):
        names = ("speed", "direction") if n_before == 1 else ("height", "length", "direction")
        missing = [n for n in names if n not in value]
        if missing:
            raise UserError(f"condition {key!r}: missing {', '.join(missing)}")
        return tuple(value[n] for n in names)
    text = str(value)
    if "@" not in text:
        form = "SPEED@DIR" if n_before == 1 else "HEIGHT/LENGTH@DIR"
        raise UserError(f"condition {key!r}: expected {form}, got {short_repr(value)}")
    head, direction = text.split("@", 1)
    parts = head.split("/") if n_before > 1 else [head]
    if len(parts) != n_before:
        raise UserError(f"condition {key!r}: expected HEIGHT/LENGTH@DIR, got {short_repr(value)}")
    return (*parts, direction)


def parse_conditions(given):
    """Validate a mapping of condition options (as written) into a Conditions object.

    Raises UserError naming the condition and the problem.
    """
    if given is None:
        given = {}
    if not isinstance(given, dict):
        raise UserError(f"conditions must be a mapping, got {type(given).__name__}")
    out = {}
    for key, value in given.items():
        if key not in KEYS:
            raise UserError(f"unknown condition {short_repr(key)}; known: {', '.join(KEYS)}")
        if value is None:
            continue
        if key == "u0":
            out[key] = _speed(value, key)
            if not 0 <= out[key] <= 40:
                raise UserError(f"condition 'u0': {out[key]:g} m/s is outside [0, 40]")
        elif key == "rps":
            out[key] = _per_shaft(value, key, -100, 100)
        elif key == "rpm":
            out[key] = _per_shaft(value, key, -6000, 6000)
        elif key == "pitch":
            out[key] = _per_shaft(value, key, -150, 150)
        elif key == "lever":
            out[key] = _num(value, key, -100, 100)
        elif key == "csp":
            if value in (True, "on", "true", "yes", 1):
                out[key] = True
            elif value in (False, "off", "false", "no", 0):
                out[key] = False
            else:
                raise UserError(f"condition 'csp': expected on or off, got {short_repr(value)}")
        elif key == "rudder_rate":
            out[key] = _num(value, key, 0, 90, allow_zero=False)
        elif key == "depth":
            out[key] = _num(value, key, 0, 1e5, allow_zero=False)
        elif key in ("current", "wind"):
            speed, direction = _at(value, key, 1)
            out[key] = (_speed(speed, key), _num(direction, key, -360, 360))
            if out[key][0] < 0:
                raise UserError(f"condition {key!r}: speed must not be negative")
        elif key == "waves":
            h, length, direction = _at(value, key, 2)
            out[key] = (_num(h, key, 0, 30), _num(length, key, 0, 2000, allow_zero=False),
                        _num(direction, key, -360, 360))
    return Conditions(**out, given=dict(given))


def conditions_to_json(cond):
    """The conditions as given (JSON-safe), for the contract's `conditions` field."""
    return {k: (list(v) if isinstance(v, tuple) else v) for k, v in cond.given.items()}


__all__ = ["Conditions", "parse_conditions", "conditions_to_json", "KEYS"]
