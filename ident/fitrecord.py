"""The shape of a fit.json record, checked before `report` or `predict` reads it.

A fit.json is an input too: a user may edit it, truncate it or give another JSON file. Every
field that the readers (`predict.FittedModel`, `FitResult.from_json`, the report) index is
checked for its type here, so a malformed record ends in one UserError naming the file and the
field, never a KeyError or TypeError.
"""

import math
from collections.abc import Mapping

from .errors import UserError, short_repr

#: optional fields and the JSON types each may have (None: null allowed)
_OPTIONAL = {"trialset": (str,), "trialset_file": (str,), "command": (str,),
             "case": (int, type(None)), "overrides": (dict,), "solver": (dict,),
             "identifiability": (dict,), "verification": (dict,), "residuals": (list,),
             "covariance": (dict,), "correlation": (dict,), "notes": (list,),
             "targets": (dict, type(None)), "sources": (dict, type(None)),
             "versions": (dict,), "start": (dict,), "chi2": (int, float, type(None)),
             "dof_effective": (int, float, type(None)), "prior_weight": (int, float),
             # read when present (older records lack them)
             "created": (str, type(None)), "wall_s": (int, float, type(None)),
             "acceptance": (dict,), "model_error": (dict, type(None)),
             "chi2_total": (int, float, type(None)), "covariance_total": (dict,),
             "trial_range": (dict, type(None)), "starts": (list,)}
_NUM = (int, float)
#: fields of the sections that the report formats, and their types
_SECTION_FIELDS = {
    "solver": {"status": (str,), "method": (str,), "solver": (str,),
               "algorithm": (str, type(None)),
               "iterations": (int,), "wall_s": _NUM, "objective": _NUM + (type(None),),
               "polish": (dict, type(None)), "success": (bool,), "ipopt_success": (bool,),
               "converged": (bool,)},
    "verification": {"ok": (bool,), "max_rel_diff": _NUM},
    "identifiability": {"unidentifiable": (list,), "threshold": _NUM, "units": (str,),
                        "singular_values": (list,)},
}
_RESIDUAL_NUMBERS = ("measured", "fitted", "sigma", "z")


def _is_number(x, allow_none=True):
    if x is None:
        return allow_none
    return isinstance(x, (int, float)) and not isinstance(x, bool)


def check_fit_record(rec: object, path: str, need_ship: bool = True) -> Mapping:
    """Check the fields of a fit.json record that its readers index.

    Parameters
    ----------
    rec : object
        The parsed JSON.
    path : str
        The file, named in messages.
    need_ship : bool
        Whether `ship` (a built-in ship's name) is required (predict: yes; the report of a
        failed fit: no).

    Returns
    -------
    Mapping
        `rec`, unchanged.

    Raises
    ------
    UserError
        Naming the file and the field.
    """
    def bad(field, problem):
        raise UserError(f"{path}: field '{field}' {problem}")

    if not isinstance(rec, dict):
        raise UserError(f"{path}: not a fit.json (a JSON object is expected)")
    for key, types in _OPTIONAL.items():
        if key in rec and (isinstance(rec[key], bool) or not isinstance(rec[key], types)):
            bad(key, f"has the wrong type ({type(rec[key]).__name__})")
    if not all(_is_number(v, allow_none=False) for v in rec.get("overrides", {}).values()):
        bad("overrides", "must map parameter names to numbers")
    succeeded = isinstance(rec.get("solver"), dict) and rec["solver"].get("success") is True
    if need_ship or succeeded or "ship" in rec:
        if not isinstance(rec.get("ship"), str):
            bad("ship", "must name the fitted ship")
    free = rec.get("free")
    if not isinstance(free, list) or not all(isinstance(n, str) for n in free):
        bad("free", "must be a list of parameter names")
    params = rec.get("parameters")
    if not isinstance(params, dict):
        bad("parameters", "must be an object {name: {value, std, prior, ...}}")
    for name, par in params.items():
        if not isinstance(par, dict):
            bad(f"parameters.{name}", "must be an object {value, std, prior, ...}")
        if not _is_number(par.get("value"), allow_none=False):
            bad(f"parameters.{name}.value",
                f"must be a number, got {short_repr(par.get('value'))}")
        if not _is_number(par.get("std")):
            bad(f"parameters.{name}.std", "must be a number or null")
        prior = par.get("prior", {} if name not in free else None)
        if not isinstance(prior, dict) or not all(
                _is_number(prior.get(k)) and (k in prior or name not in free)
                for k in ("mean", "std")):
            bad(f"parameters.{name}.prior", "must be {mean: number, std: number}")
        bounds = par.get("bounds", [None, None])
        if bounds is not None and (not isinstance(bounds, list) or len(bounds) != 2
                                   or not all(_is_number(b) for b in bounds)):
            bad(f"parameters.{name}.bounds", "must be [lo or null, hi or null]")
    missing = [n for n in free if n not in params]
    if missing:
        bad("parameters", f"has no entry for the free {short_repr(missing)}")
    if free and "covariance" not in rec:
        bad("covariance", "is required (the free parameters' covariance)")
    for key in ("covariance", "correlation", "covariance_total"):
        if key not in rec:
            continue
        m = rec[key].get("matrix", [])
        if not isinstance(m, list) or len(m) != len(free) or not all(
                isinstance(row, list) and len(row) == len(free)
                and all(_is_number(x) for x in row) for row in m):
            bad(f"{key}.matrix", f"must be {len(free)} x {len(free)} numbers (one row and "
                "column per free parameter)")
    for i, r in enumerate(rec.get("residuals", [])):
        if not isinstance(r, dict) or not isinstance(r.get("trial"), str) or not isinstance(
                r.get("quantity"), str):
            bad(f"residuals[{i}]", "must be an object with trial and quantity")
        if not all(_is_number(r.get(k)) for k in _RESIDUAL_NUMBERS) or not (
                r.get("index") is None or isinstance(r.get("index"), int)):
            bad(f"residuals[{i}]", "has a value that is not a number")
    for section, fields in _SECTION_FIELDS.items():
        for key, types in fields.items():
            value = rec.get(section, {}).get(key)
            if key in rec.get(section, {}) and (
                    not isinstance(value, types) or isinstance(value, bool) and bool not in types):
                bad(f"{section}.{key}", f"has the wrong type ({type(value).__name__})")
    und = rec.get("identifiability", {}).get("unidentifiable", [])
    if not all(isinstance(n, str) for n in und):
        bad("identifiability.unidentifiable", "must be a list of parameter names")
    speed = rec.get("verification", {}).get("speed_dependence", {})
    if not isinstance(speed, dict) or not all(isinstance(d, dict) for d in speed.values()):
        bad("verification.speed_dependence", "must be an object of objects")
    if not all(isinstance(n, str) for n in rec.get("notes", [])):
        bad("notes", "must be a list of strings")
    _check_model_error(rec, bad)
    for key in ("chi2", "dof_effective", "prior_weight", "chi2_total"):
        x = rec.get(key)
        if isinstance(x, float) and not math.isfinite(x):
            bad(key, "must be finite")
    return rec


def _check_model_error(rec, bad):
    """The shapes of acceptance, model_error and trial_range (optional: older records)."""
    acc = rec.get("acceptance")
    if acc is not None:
        if not isinstance(acc.get("met"), bool):
            bad("acceptance.met", "must be true or false")
        missed = acc.get("missed", [])
        if not isinstance(missed, list) or not all(
                isinstance(m, dict) and isinstance(m.get("text", ""), str) for m in missed):
            bad("acceptance.missed", "must be a list of {what, value, limit, text}")
    for fam, d in (rec.get("model_error") or {}).items():
        if not isinstance(d, dict) or not _is_number(d.get("std")) or (
                d.get("std") is not None and not d["std"] >= 0):
            bad(f"model_error.{fam}", "must be {std: a number of at least 0 or null, unit, ...}")
        pred = d.get("std_predictive") if isinstance(d, dict) else None
        if not _is_number(pred) or (pred is not None and not pred >= 0):
            bad(f"model_error.{fam}.std_predictive", "must be a number of at least 0 or null")
        if d.get("unit") not in ("rel", "deg"):
            bad(f"model_error.{fam}.unit", "must be \"rel\" or \"deg\"")
    for key, span in (rec.get("trial_range") or {}).items():
        if span is not None and not (isinstance(span, list) and len(span) == 2
                                     and all(_is_number(x, allow_none=False) for x in span)):
            bad(f"trial_range.{key}", "must be [lo, hi] or null")
