"""The public Python API of shipident (the contract's Python section).

Each function here is a thin, typed front for the layer that does the work: ships from
`shipident.ships`, simulation from `shipident.simulation`, synthetic trial files from
`shipident.synth`, fits from `shipident.identification` (`fit`, `load_fit`, `FitResult`).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

from .conditions import KEYS as CONDITION_KEYS
from .errors import UserError
from .identification.fitting import fit as _fit
from .identification.result import FitResult
from .models.ship import Ship
from .outputs import check_output_file
from .predict import load_fit as _read_fit
from .ships import ship_from
from .simulation import SimulationResult
from .simulation import simulate as _simulate
from .synth import synth_trialset, write_synth
from .trials import TrialSet

#: The keywords `fit` accepts besides free, kinds and prior_weight.
FIT_OPTIONS = ("only", "exclude", "case", "start", "quiet", "convex_start", "ship", "forward",
               "method", "starts", "seed", "solver", "gauss_newton", "ipopt", "least_squares",
               "polish", "cluster")


def load_ship(name_or_file: str | Path, case: int | None = None) -> Ship:
    """A ship by built-in name (``"kvlcc2_l7"``) or from a trial file.

    Parameters
    ----------
    name_or_file : str or Path
        A built-in ship (``shipident ships`` lists them) or the path of a trial file whose
        ``ship:`` names one; the file's particulars are the ones the ship is built with.
    case : int, optional
        The ship's case, for ships that have cases (HERSO 1: 1..5).

    Returns
    -------
    Ship
        The assembled model: parameters, right-hand side, operation.
    """
    return ship_from(str(name_or_file), case)


def _conditions(conditions: Mapping) -> dict:
    unknown = sorted(set(conditions) - set(CONDITION_KEYS) - {"case"})
    if unknown:
        raise UserError(f"unknown condition {unknown[0]!r}; known: {', '.join(CONDITION_KEYS)}, "
                        "case")
    return dict(conditions)


def simulate(ship: Ship | str, spec: str, *, overrides: Mapping[str, float] | None = None,
             **conditions) -> SimulationResult:
    """Simulate one standard manoeuvre.

    Parameters
    ----------
    ship : Ship or str
        A ship, a built-in ship's name or a trial file's path.
    spec : str
        A manoeuvre spec: ``"turn:35"``, ``"zigzag:20/20"``, ``"crashstop"``, ...
    overrides : mapping, optional
        Model parameter values by name, in the units ``shipident params`` lists.
    **conditions
        Operating conditions by their contract names, as on the command line: ``u0`` (m/s),
        ``rps`` (1/s), ``rpm`` (1/min, ``"1940/600"`` per shaft), ``pitch`` (%), ``lever``
        (%), ``csp`` (on/off), ``rudder_rate`` (deg/s), ``depth`` (m), ``current``,
        ``wind`` (``"SPEED@DIR"``, m/s and deg), ``waves`` (``"H/LENGTH@DIR"``, m, m, deg),
        ``case``. An unknown keyword is a UserError naming it.

    Returns
    -------
    SimulationResult
        ``.metrics`` (registry names, registry units), ``.to_pandas()``, ``.plot()``.
    """
    cond = _conditions(conditions)
    case = cond.pop("case", None)
    if not isinstance(ship, Ship):
        ship = load_ship(ship, case)
    return _simulate(ship, spec, conditions=cond, **dict(overrides or {}))


def synth(ship: str | Path, manoeuvres: Sequence[str], overrides: Mapping[str, float] | None = None,
          out: str | Path | None = None, **conditions) -> dict:
    """A synthetic trial file: the manoeuvres simulated with a chosen truth.

    Parameters
    ----------
    ship : str or Path
        A built-in ship's name or a trial file's path (the document keeps that file's
        ``ship:``, particulars, cases and sources; the ship is built from its particulars).
    manoeuvres : sequence of str
        Manoeuvre specs, one trial each.
    overrides : mapping, optional
        The truth: parameter values by name (recorded in the file's ``sources``).
    out : str or Path, optional
        Where to write the YAML file (its name becomes the trial set's name).
    **conditions
        Operating conditions for every manoeuvre, as for `simulate` (``case`` included).

    Returns
    -------
    dict
        The trial-file document.
    """
    if not manoeuvres:
        raise UserError("synth: name at least one manoeuvre")
    cond = _conditions(conditions)
    case = cond.pop("case", None)
    if out is not None:  # before any work: its directory must exist and accept a file
        check_output_file(out, "out")
    name = Path(out).stem if out is not None else None
    doc = synth_trialset(str(ship), list(manoeuvres), conditions=cond or None,
                         overrides=overrides, name=name, case=case)
    if out is not None:
        write_synth(doc, str(out))
    return doc


def fit(trialset: str | Path | TrialSet, free: Sequence[str] | None = None,
        kinds: Sequence[str] | None = None, prior_weight: float = 1.0, **options) -> FitResult:
    """Fit free model parameters to a trial set (MAP, direct multiple shooting).

    Parameters
    ----------
    trialset : str, Path or TrialSet
        A trial set's name, a trial file or a loaded TrialSet.
    free : sequence of str, optional
        The free parameters (default: the file's ``fit.free``).
    kinds : sequence of str, optional
        Record kinds to fit: sea_trial, simulation, estimate (default the file's
        ``fit.kinds``, else sea_trial).
    prior_weight : float
        Multiplies the prior term; 0 switches it off.
    **options
        ``only``, ``exclude`` (trial ids), ``case``, ``start`` ({name: value}), ``quiet``,
        ``convex_start``, ``ship`` (a Ship to use), ``forward`` (trial ids fitted by forward
        simulation), ``method`` ("shooting" or "forward"), ``starts`` and ``seed`` (several
        starts from the priors, the best kept), ``solver`` ("gauss_newton" or "ipopt"),
        ``gauss_newton`` / ``ipopt`` / ``least_squares`` / ``polish`` (the solvers' option
        dataclasses, shipident.identification.solvers), ``cluster`` (a
        shipident.parallel.Cluster on which the starts run, one task each; default this
        process). An unknown keyword is a UserError naming it.

    Returns
    -------
    FitResult
        ``.parameters[name].value`` / ``.std``, ``.success``, ``.chi2``, ``.dof_effective``,
        ``.to_pandas()``, ``.plot()``, ``.save(dir)``, ``.predict(spec, **conditions)``.
    """
    unknown = sorted(set(options) - set(FIT_OPTIONS))
    if unknown:
        raise UserError(f"fit: unknown option {unknown[0]!r}; known: free, kinds, "
                        f"prior_weight, {', '.join(FIT_OPTIONS)}")
    if isinstance(trialset, Path):
        trialset = str(trialset)
    return _fit(trialset, free=free, kinds=kinds, prior_weight=prior_weight, **options)


def load_fit(fit_dir: str | Path) -> FitResult:
    """The fit saved in a directory (DIR/fit.json) or a fit.json file.

    Parameters
    ----------
    fit_dir : str or Path
        A fit directory (``shipident fit ... --out DIR``) or the path of its fit.json.

    Returns
    -------
    FitResult

    Raises
    ------
    UserError
        If the file is absent, unreadable, not a fit, or records a fit that did not succeed.
    """
    return FitResult.from_json(_read_fit(str(fit_dir)))
