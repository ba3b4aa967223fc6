"""The fit report's figures: drawn with matplotlib (imported on first use, Agg backend, by
`shipident.plots.pyplot`), rendered to PNG bytes carrying the fit's id (written as
DIR/figures/NAME.png by `shipident.fitdir`) and base64-encoded for embedding in report.html."""

from __future__ import annotations

import base64
import io

import numpy as np

from .outputs import FIT_ID_KEY
from .plots import plot_simulation, pyplot


def png_data(fig, fit_id: str | None = None) -> bytes:
    """The matplotlib figure `fig` as PNG bytes (100 dpi), closed; `fit_id` in its text chunk.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.
    fit_id : str, optional
        The fit it belongs to, as the PNG text ``shipident-fit-id`` (`shipident.fitdir`).

    Returns
    -------
    bytes
        The PNG file's content (written by `shipident.fitdir.commit_report`).
    """
    plt = pyplot()
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=100,
                metadata={FIT_ID_KEY: fit_id} if fit_id else None)
    plt.close(fig)
    return buf.getvalue()


def embedded(name: str, data: bytes) -> tuple[str, str]:
    """(name, the PNG bytes base64-encoded as ASCII), as `report_html.img` takes it."""
    return name, base64.b64encode(data).decode("ascii")


def residuals_figure(residuals: list[dict]):
    """Bar chart of (measured - fitted) / sigma per fitted value, beyond 3 sigma in red.

    Parameters
    ----------
    residuals : list of dict
        The fit record's residuals (trial, quantity, index, z; z dimensionless).

    Returns
    -------
    matplotlib.figure.Figure
    """
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(9, 3.2))
    zs = [r["z"] for r in residuals]
    labels = [f"{r['trial']}:{r['quantity']}{'' if not r.get('index') else r['index']}"
              for r in residuals]
    ax.bar(range(len(zs)), zs, color=["tab:red" if abs(z) > 3 else "tab:blue" for z in zs])
    ax.axhline(3, color="k", lw=0.5, ls="--")
    ax.axhline(-3, color="k", lw=0.5, ls="--")
    ax.set_xticks(range(len(zs)))
    ax.set_xticklabels(labels, rotation=90, fontsize=6)
    ax.set_ylabel("(measured - fitted) / sigma")
    fig.tight_layout()
    return fig


def correlation_figure(matrix, free: list[str]):
    """Heat map of the free parameters' correlation matrix, each coefficient written in.

    Parameters
    ----------
    matrix : array-like, shape (n, n)
        Correlation coefficients (dimensionless, -1 to 1).
    free : list of str
        The n parameter names, in the matrix's order.

    Returns
    -------
    matplotlib.figure.Figure
    """
    plt = pyplot()
    C = np.array(matrix, dtype=float)
    fig, ax = plt.subplots(figsize=(1.0 + 0.6 * len(free), 0.8 + 0.6 * len(free)))
    im = ax.imshow(C, vmin=-1, vmax=1, cmap="RdBu_r")
    ax.set_xticks(range(len(free)))
    ax.set_yticks(range(len(free)))
    ax.set_xticklabels(free, rotation=90, fontsize=8)
    ax.set_yticklabels(free, fontsize=8)
    for i in range(len(free)):
        for j in range(len(free)):
            ax.text(j, i, f"{C[i, j]:.2f}", ha="center", va="center", fontsize=6)
    fig.colorbar(im, ax=ax, shrink=0.8)
    ax.set_title("correlation", fontsize=9)
    fig.tight_layout()
    return fig


def trial_figure(result, measured: list[tuple[str, float]]):
    """Track and time histories of a fitted trial's run with its measured values marked.

    Parameters
    ----------
    result : SimulationResult
        The fitted model's nominal run of the trial.
    measured : list of (str, float)
        (quantity label, value in the registry unit) of the trial file.

    Returns
    -------
    matplotlib.figure.Figure
    """
    return plot_simulation(result, None, measured=measured)
