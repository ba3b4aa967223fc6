"""Data selection: which table values of a trial set a fit uses (`fit_selection`), each as a
`DataPoint` with its sigma, and how a simulator's metrics give a table value
(`table_value`)."""

from __future__ import annotations

from collections.abc import Collection, Iterable, Mapping
from dataclasses import dataclass

from ..errors import UserError
from ..registry import default_sigma
from ..shooting import FITTABLE
from ..trials import Trial, TrialSet

KINDS = ("sea_trial", "simulation", "estimate")


@dataclass
class DataPoint:
    """One fitted table value.

    Attributes
    ----------
    trial : str
        The trial's id.
    quantity : str
        A registry quantity (its registry unit).
    index : int or None
        The 1-based element of a list quantity (the n-th overshoot), None for a scalar.
    target : float
        The measured value, in the quantity's unit.
    sigma : float
        Its standard deviation, same unit.
    kind : str
        The record's kind: sea_trial, simulation or estimate.
    """

    trial: str
    quantity: str
    index: int | None
    target: float
    sigma: float
    kind: str


def table_value(metrics: Mapping, quantity: str, index: int | None) -> float | None:
    """A simulator's value of one table entry: metrics[quantity], its index-th element
    (1-based) for a list quantity; None where the run does not give it."""
    v = metrics.get(quantity)
    if isinstance(v, list):
        return v[index - 1] if index and index <= len(v) else None
    return v


def forward_ids(spec: Mapping, forward: Iterable[str] | None) -> set:
    """The trial ids fitted by forward simulation: `forward`, or the file's fit.forward."""
    return set(spec.get("forward") or ()) if forward is None else set(forward)


def select_data(ts: TrialSet, trials: Iterable[Trial], kinds: Collection[str],
                forward: Collection[str] = (), soft: Collection[tuple] = ()
                ) -> tuple[list[DataPoint], list[str]]:
    """The table values to fit and the entries left out.

    Parameters
    ----------
    ts : TrialSet
        The trial set (for its name in messages).
    trials : iterable of Trial
        The trials to take values from.
    kinds : collection of str
        Record kinds to fit.
    forward : collection of str
        Ids of trials fitted by forward simulation: any quantity the simulator reports can be
        fitted there.
    soft : collection of (trial, quantity)
        Entries fitted whatever their kind (soft targets: the record's own, wide sigma).

    Returns
    -------
    data : list of DataPoint
    skipped : list of str
        "trial:quantity" entries the transcription cannot express at phase boundaries yet
        (reported in the result's notes, never silently).
    """
    data, skipped = [], []
    for t in trials:
        for q in t.measured:
            if q.kind not in kinds and (t.id, q.quantity) not in soft:
                continue
            if t.id not in forward and q.quantity not in FITTABLE.get(t.spec.kind, ()):
                skipped.append(f"{t.id}:{q.quantity}")
                continue
            sigma = q.sigma if q.sigma is not None else default_sigma(q.quantity, q.target)
            data.append(DataPoint(t.id, q.quantity, q.index, q.target, sigma, q.kind))
    return data, skipped


def fit_selection(ts: TrialSet, case: int | None = None, only: Collection[str] | None = None,
                  exclude: Collection[str] | None = None, kinds: Collection[str] | None = None,
                  forward: Collection[str] | None = None
                  ) -> tuple[list[Trial], list[DataPoint], list[str]]:
    """The trials and table values a fit with these options uses.

    kinds default to the file's fit.kinds, else sea_trial; forward (trial ids fitted by
    forward simulation) to the file's fit.forward; the file's fit.soft records join whatever
    their kind, and its fit.sigma replaces the sigma of a quantity.

    Returns
    -------
    trials : list of Trial
        The trials with data, in file order.
    data : list of DataPoint
    skipped : list of str
        Quantities not yet expressible at phase boundaries.

    Raises
    ------
    UserError
        For an unknown kind or trial id, or when nothing is left to fit.
    """
    spec = ts.fit or {}
    forward = forward_ids(spec, forward)
    soft = {tuple(str(k).split(":", 1)) for k in spec.get("soft") or ()}
    kinds = tuple(kinds or spec.get("kinds") or ("sea_trial",))
    for k in kinds:
        if k not in KINDS:
            raise UserError(f"--kinds: unknown kind {k!r} (sea_trial, simulation, estimate)")
    trials = [t for t in ts.trials if (case is None or t.case in (None, case))]
    ids = {t.id for t in ts.trials}
    for name, sel in (("--only", only), ("--exclude", exclude), ("fit.forward", forward),
                      ("fit.soft", [tid for tid, _ in soft])):
        for tid in sel or ():
            if tid not in ids:
                raise UserError(f"{name}: trial set {ts.name} has no trial {tid!r}; trials: "
                                f"{', '.join(sorted(ids))}")
    if only:
        trials = [t for t in trials if t.id in only]
    if exclude:
        trials = [t for t in trials if t.id not in exclude]
    data, skipped = select_data(ts, trials, kinds, forward, soft)
    if not data:
        raise UserError(f"{ts.file}: no {'/'.join(kinds)} quantities to fit in the chosen trials")
    sigma_override = spec.get("sigma") or {}
    for d in data:
        if d.quantity in sigma_override:
            d.sigma = float(sigma_override[d.quantity])
    used = {d.trial for d in data}
    return [t for t in trials if t.id in used], data, skipped
