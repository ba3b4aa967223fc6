"""Figures of simulated manoeuvres. matplotlib is imported here only, on first use, with the
non-interactive Agg backend (no screen on the machines this runs on)."""

import math
from types import ModuleType

from .outputs import save_figure


def pyplot() -> ModuleType:
    """matplotlib.pyplot, imported on first use (start-up cost) with the Agg backend.

    Returns
    -------
    module
        ``matplotlib.pyplot``.
    """
    import matplotlib  # start-up cost: only when a figure is drawn

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def plot_simulation(result, path=None, measured=None):
    """Track (earth axes, in ship lengths) and time histories of heading, rudder, speed and yaw
    rate of a SimulationResult. `measured` is an optional list of (quantity, value) to annotate.
    Saves it to `path` if given (.png, .pdf or .svg, atomically: `shipident.outputs`); returns
    the figure."""
    plt = pyplot()
    df = result.trajectory
    L = result.L
    fig, axes = plt.subplots(2, 2, figsize=(11, 8))
    ax = axes[0, 0]
    ax.plot(df["y0"] / L, df["x0"] / L, lw=1.5)
    ev = df[df["event"] != ""]
    ax.plot(ev["y0"] / L, ev["x0"] / L, "o", ms=4, color="tab:red")
    ax.set_xlabel("y0 / L (to starboard)")
    ax.set_ylabel("x0 / L (initial heading)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_title(f"{result.ship}: {result.spec.text}, track")
    ax.grid(True, alpha=0.3)

    ax = axes[0, 1]
    ax.plot(df["t"], df["psi"] * 180 / math.pi, label="heading psi (deg)")
    ax.plot(df["t"], df["delta"] * 180 / math.pi, label="rudder delta (deg)")
    ax.set_xlabel("t (s)")
    ax.legend(loc="best")
    ax.grid(True, alpha=0.3)

    ax = axes[1, 0]
    ax.plot(df["t"], df["U"], label="U (m/s)")
    ax.plot(df["t"], df["u"], label="u (m/s)", lw=0.8)
    ax.plot(df["t"], df["v"], label="v (m/s)", lw=0.8)
    ax.set_xlabel("t (s)")
    ax.legend(loc="best")
    ax.grid(True, alpha=0.3)

    ax = axes[1, 1]
    ax.plot(df["t"], df["r"] * 180 / math.pi, label="r (deg/s)")
    ax.set_xlabel("t (s)")
    ax.legend(loc="best")
    ax.grid(True, alpha=0.3)
    if measured:
        _mark_measured(result, axes, measured)
    lines = [f"{k} = {_fmt(v)}" for k, v in result.metrics.items()]
    if measured:
        lines += [f"measured {q} = {_fmt(v)}" for q, v in measured]
    fig.text(0.01, 0.005, "; ".join(lines), fontsize=7, wrap=True)
    fig.tight_layout(rect=(0, 0.04, 1, 1))
    if path is not None:
        try:
            save_figure(fig, path, dpi=110)
        finally:
            plt.close(fig)
    return fig


def _fmt(v):
    if isinstance(v, list):
        return "[" + ", ".join(f"{x:.3g}" for x in v) + "]"
    return f"{v:.4g}"


def _mark_measured(result, axes, measured):
    """Draw the measured table values where they belong: advance and reaches as lines across
    the track (in L), tactical and turning diameters as the transfer they imply, overshoots as
    the heading they imply at the model's overshoot times, times as vertical lines."""
    L = result.L
    track, heading = axes[0, 0], axes[0, 1]
    spec = result.spec
    side = 1.0
    if spec.kind == "turn":
        side = 1.0 if (spec.delta_deg or 0) > 0 or (
            spec.delta_deg == 0 and result.trajectory["psi"].iloc[-1] > 0) else -1.0
    style = dict(color="tab:red", ls="--", lw=1.0)
    over_times = [t for name, t, _ in result.events if name.startswith("overshoot")]
    for q, v in measured:
        name = q.split("[")[0]
        if name in ("advance_m", "head_reach_m", "track_reach_m"):
            track.axhline(v / L, **style)
            track.annotate(f"measured {name}", (track.get_xlim()[0], v / L), fontsize=7,
                           color="tab:red", va="bottom")
        elif name in ("tactical_diameter_m", "transfer_m", "turning_diameter_m"):
            track.axvline(side * v / L, **style)
            track.annotate(f"measured {name}", (side * v / L, track.get_ylim()[0]), fontsize=7,
                           color="tab:red", rotation=90, va="bottom")
        elif name == "overshoot_deg" and "[" in q:
            k = int(q.split("[")[1].rstrip("]"))
            if k <= len(over_times):
                first = 1.0 if spec.first == "starboard" else -1.0
                sign = first * (-1) ** (k - 1)
                heading.plot([over_times[k - 1]], [sign * (spec.psi_deg + v)], "x",
                             color="tab:red", ms=7)
        elif name.endswith("_s") and "[" not in q:
            for ax in (heading, axes[1, 0], axes[1, 1]):
                ax.axvline(v, **style)
