"""Trial sets: load, validate and normalise the YAML files in `trialdata/` (schema in
`trialdata/README.md`).

Every problem ends in one `TrialDataError` naming the file, the entry and the field; nothing
else escapes `load_trialset` for any document, however malformed (a hypothesis test feeds it
random and mutated documents).
"""

import math
import re
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

import yaml
from yaml.constructor import ConstructorError

from .conditions import Conditions, conditions_to_json, parse_conditions
from .errors import TrialDataError, UserError, short_repr
from .manoeuvres import Manoeuvre, parse_spec
from .models.generic import GENERIC_KINDS, kind_spec
from .registry import METRICS
from .trialmodel import validate_model
from .units import convert, dimension
from .yamlload import YamlLimitError, load_yaml

KINDS = ("sea_trial", "simulation", "estimate")
#: A case study's acceptance targets (fit.targets), checked in its report: chi-square per
#: effective dof at most, no residual beyond this many sigma, every fitted value within this
#: many percent of its measurement.
FIT_TARGETS = ("chi2_per_dof", "max_abs_z", "within_pct")
#: the top-level keys of a trial file (docs/trial-files.md); any other is refused, so a
#: misspelt section is not silently ignored
TOP_LEVEL_KEYS = ("schema", "name", "ship", "title", "sources", "length_unit", "particulars",
                  "cases", "trials", "readings", "fit", "model")
REQUIRED_PARTICULARS = ("Lpp_m", "B_m", "T_m", "rho_kg_m3")
_ID_RE = re.compile(r"^[A-Za-z0-9_.-]+$")
# Suffixes whose values are physical sizes and so must be positive.
_POSITIVE_SUFFIXES = ("_m", "_m2", "_m3", "_t", "_kg", "_kg_m3", "_kW", "_kn", "_m_s")
#: lengths that are coordinates, not sizes: any sign (xG_m: aft of midship is negative)
COORDINATE_PARTICULARS = ("xG_m",)
# Registry unit -> the dimension a unit as written must have.
_REGISTRY_DIMENSION = {"m": "length", "s": "time", "deg": "angle", "%": "percent",
                       "m/s": "speed", "-": "ratio"}
#: a measurement sigma below this fraction of its value (or of 1 registry unit, for a value
#: below 1) is refused: no trial measures to a millionth, and such a weight makes the fit's
#: normal equations singular in floating point
SIGMA_REL_MIN = 1e-6
_RANGES = {"deg": (-360.0, 360.0), "%": (-100.0, 200.0), "m": (0.0, 1e6), "s": (0.0, 1e6),
           "m/s": (0.0, 100.0), "-": (-10.0, 10.0)}


@dataclass(frozen=True)
class Particular:
    value: float | str
    source: str | None
    assumed: str | None
    note: str | None = None


@dataclass(frozen=True)
class Case:
    number: int
    title: str
    changes: dict  # name -> Particular
    retrofit: tuple = ()


@dataclass(frozen=True)
class Quantity:
    quantity: str
    index: int | None
    value: float
    unit: str
    target: float  # value in the registry unit
    sigma: float | None  # registry unit
    kind: str
    source: str
    note: str | None = None


@dataclass(frozen=True)
class Trial:
    id: str
    manoeuvre: str
    spec: Manoeuvre
    conditions: Conditions
    case: int | None
    title: str | None
    note: str | None
    measured: tuple  # of Quantity


@dataclass
class TrialSet:
    name: str
    ship: str
    title: str
    file: str
    sources: dict
    particulars: dict  # name -> Particular
    cases: dict  # int -> Case
    trials: list
    length_unit: str = "Lpp_m"
    readings: tuple = ()
    fit: dict = field(default_factory=dict)
    #: a generic kind's model: section, normalised ({hull, propeller, values: {name: {value,
    #: source}}}); empty for a built-in ship
    model: dict = field(default_factory=dict)

    def particular(self, name, case=None):
        """Value of particular `name`, with the changes of `case` applied (unit in the name)."""
        if case is not None and case in self.cases and name in self.cases[case].changes:
            return self.cases[case].changes[name].value
        if name not in self.particulars:
            raise UserError(f"{self.file}: ship {self.ship!r} has no particular {short_repr(name)}")
        return self.particulars[name].value

    def fit_case(self, case=None):
        """The case a fit of the set fits: `case`, else the file's fit.case; UserError for a
        set with cases and neither (one case's ship fits one case's trials)."""
        case = (self.fit or {}).get("case") if case is None else case
        if case is None and self.cases:
            raise UserError(f"{self.file}: the set has cases {sorted(self.cases)}: give --case "
                            "N (or name the case in the file's fit.case)")
        return case

    def trial(self, trial_id):
        """The trial with id `trial_id`; UserError listing the ids if there is none."""
        for t in self.trials:
            if t.id == trial_id:
                return t
        ids = ", ".join(t.id for t in self.trials)
        raise UserError(f"{self.file}: no trial {short_repr(trial_id)}; trials: {ids}")

    def records(self):
        """One JSON-ready record per reported quantity, as `shipident trials show --json`."""
        out = []
        for t in self.trials:
            base = {"ship": self.ship, "case": t.case, "trial": t.id, "manoeuvre": t.manoeuvre,
                    "conditions": conditions_to_json(t.conditions)}
            if not t.measured:
                out.append({**base, "quantity": None, "index": None, "value": None, "unit": None,
                            "target": None, "sigma": None, "kind": None, "source": None})
            for q in t.measured:
                out.append({**base, "quantity": q.quantity, "index": q.index, "value": q.value,
                            "unit": q.unit, "target": q.target, "sigma": q.sigma, "kind": q.kind,
                            "source": q.source})
        return out


def _trialdata_dir():
    return resources.files("shipident.trialdata")


def list_trialsets():
    """Names of the trial sets shipped in the `trialdata` package, sorted."""
    return sorted(p.name[:-5] for p in _trialdata_dir().iterdir() if p.name.endswith(".yaml"))


def resolve(name_or_path):
    """Path of a shipped trial set by name, or of a YAML file by path; UserError otherwise."""
    text = str(name_or_path)
    if text.endswith((".yaml", ".yml")) or "/" in text or "\\" in text:
        path = Path(text)
        if not path.is_file():
            raise UserError(f"{text}: no such trial file")
        return path
    if text in list_trialsets():
        return Path(str(_trialdata_dir() / f"{text}.yaml"))
    raise UserError(f"unknown trial set {short_repr(text)}; known: {', '.join(list_trialsets())}")


def load_trialset(name_or_path):
    """Load and validate a trial set by shipped name (`catamaran`) or file path.

    Returns a TrialSet; raises TrialDataError (file, entry, field) for any invalid content and
    UserError for an unknown name.
    """
    path = resolve(name_or_path)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise TrialDataError(path, None, None,
                             f"cannot be read ({exc.__class__.__name__})") from None
    return parse_trialset(text, path)


def parse_trialset(text, path="<string>"):
    """Validate the YAML `text` of a trial set; `path` names it in error messages."""
    try:
        doc = load_yaml(text)
    except YamlLimitError as exc:
        raise TrialDataError(path, None, None, f"is refused: it {exc}") from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}" if mark is not None else ""
        problem = getattr(exc, "problem", None)
        if isinstance(exc, ConstructorError) and problem:
            raise TrialDataError(path, None, None, f"is refused{where}: {problem}") from None
        raise TrialDataError(path, None, None, f"is not valid YAML{where}") from None
    return _Validator(path).trialset(doc)


_PARAMETER_NAMES = {}  # ship name -> its parameter names over all its cases
_BUILDING = set()  # ships whose names are being collected (their own file is loaded then)


def _parameter_names(ts):
    """The parameter names of the built-in ship `ts.ship` (over all its cases), or None when
    it is not a built-in ship. The names are the built-in ship's, built from its shipped file:
    they do not depend on the particulars, and a user's file may hold particulars no ship can
    be built from (the fit says so)."""
    # shipident.ships imports this module (it builds ships from trial sets): imported here
    from .ships import known_ships, load_ship

    if ts.ship in GENERIC_KINDS:
        spec = kind_spec(ts.ship)
        if (ts.model or {}).get("plant") and "with_plant" in spec:  # a plant's own names
            return set(spec["with_plant"]["names"])
        return set(spec["names"])
    if ts.ship not in known_ships() or ts.ship in _BUILDING:
        return None
    if ts.ship not in _PARAMETER_NAMES:
        _BUILDING.add(ts.ship)
        try:
            shipped = load_trialset(ts.ship)
            names = set()
            for case in sorted(shipped.cases) or [None]:
                names |= set(load_ship(ts.ship, case).params.names)
        finally:
            _BUILDING.discard(ts.ship)
        _PARAMETER_NAMES[ts.ship] = names
    return _PARAMETER_NAMES[ts.ship]


class _Validator:
    def __init__(self, path):
        self.path = path
        self.stem = Path(str(path)).stem

    def fail(self, entry, fld, problem):
        raise TrialDataError(self.path, entry, fld, problem)

    # -- helpers ---------------------------------------------------------------------------
    def mapping(self, value, entry, fld):
        if not isinstance(value, dict):
            self.fail(entry, fld, f"must be a mapping, got {type(value).__name__}")
        for key in value:
            if not isinstance(key, (str, int)) or isinstance(key, bool):
                self.fail(entry, fld, f"has a key {short_repr(key)} that is not a name")
        return value

    def text(self, value, entry, fld, required=True):
        if value is None and not required:
            return None
        if not isinstance(value, str) or not value.strip():
            self.fail(entry, fld, "must be a non-empty string" if value is None or isinstance(
                value, str) else f"must be a string, got {type(value).__name__}")
        return value

    def number(self, value, entry, fld):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            self.fail(entry, fld, f"must be a number, got {short_repr(value)}")
        if not math.isfinite(value):
            self.fail(entry, fld, f"must be finite, got {short_repr(value)}")
        return float(value)

    def require(self, doc, key, entry):
        if key not in doc or doc[key] is None:
            self.fail(entry, key, "is required")
        return doc[key]

    # -- sections --------------------------------------------------------------------------
    def trialset(self, doc):
        if not isinstance(doc, dict):
            self.fail(None, None, f"must be a mapping at the top level, got {type(doc).__name__}")
        unknown = sorted(str(k) for k in doc if not str(k).startswith("x-")
                         and k not in TOP_LEVEL_KEYS)
        if unknown:
            self.fail("top level", None, f"unknown keys {short_repr(unknown)} (known: "
                      f"{', '.join(TOP_LEVEL_KEYS)}; a key starting with x- is ignored, for "
                      "YAML anchors)")
        schema = self.require(doc, "schema", "top level")
        if schema != 1:
            self.fail("top level", "schema",
                      f"unsupported schema version {short_repr(schema)} (expected 1)")
        name = self.text(self.require(doc, "name", "top level"), "top level", "name")
        if name != self.stem and self.stem != "<string>":
            self.fail("top level", "name",
                      f"{short_repr(name)} must equal the file name {self.stem!r}")
        ship = self.text(self.require(doc, "ship", "top level"), "top level", "ship")
        title = self.text(self.require(doc, "title", "top level"), "top level", "title")
        sources = self.mapping(self.require(doc, "sources", "top level"), "top level", "sources")
        for key, val in sources.items():
            self.text(val, "sources", str(key))
        if "particulars" not in doc or doc["particulars"] is None:
            self.fail("top level", "particulars", f"ship {short_repr(ship)} has no particulars")
        particulars = self.particulars(doc["particulars"], "particulars")
        for req in REQUIRED_PARTICULARS:
            if req not in particulars:
                self.fail("particulars", req, "is required")
        if "displacement_t" not in particulars and "volume_m3" not in particulars:
            self.fail("particulars", "displacement_t",
                      "one of displacement_t or volume_m3 is required")
        length_unit = doc.get("length_unit", "Lpp_m")
        if (not isinstance(length_unit, str) or length_unit not in particulars
                or not isinstance(particulars[length_unit].value, float)):
            self.fail("top level", "length_unit",
                      f"{short_repr(length_unit)} is not a numeric particular")
        cases = self.cases(doc.get("cases"), particulars)
        model = self.model_section(doc.get("model"), ship, particulars)
        readings = doc.get("readings") or []
        if not isinstance(readings, list) or not all(isinstance(r, str) for r in readings):
            self.fail("top level", "readings", "must be a list of strings")
        fit = self.fit_section(doc.get("fit") or {})
        ts = TrialSet(name=name, ship=ship, title=title, file=str(self.path), sources=dict(sources),
                      particulars=particulars, cases=cases, trials=[], length_unit=length_unit,
                      readings=tuple(readings), fit=fit, model=model)
        trials = doc.get("trials")
        if trials is None:
            self.fail("top level", "trials", "is required (an empty list is allowed)")
        if not isinstance(trials, list):
            self.fail("top level", "trials", f"must be a list, got {type(trials).__name__}")
        seen = set()
        for i, raw in enumerate(trials):
            trial = self.trial(raw, i, ts)
            if trial.id in seen:
                self.fail(f"trial {trial.id}", "id", "is duplicated (trial ids must be unique)")
            seen.add(trial.id)
            ts.trials.append(trial)
        self.fit_references(fit, ts)
        self.fit_names(fit, ts)
        return ts

    def model_section(self, raw, ship, particulars):
        """A generic kind's model: section (shipident.trialmodel)."""
        return validate_model(self, raw, ship, particulars)

    def fit_section(self, raw):
        """fit: {free: [names], priors: {name or u0:TRIAL: {mean, std | rel}},
        sigma: {quantity: value in its registry unit}, kinds: [kinds], forward, soft,
        targets: {FIT_TARGETS key: positive number}, case: the case a fit without --case
        fits}; names are checked against the ship by
        the fit itself (the loader does not build ships)."""
        raw = self.mapping(raw, "top level", "fit")
        unknown = set(map(str, raw)) - {"free", "priors", "sigma", "kinds", "forward", "soft",
                                         "targets", "case", "note"}
        if unknown:
            self.fail("fit", None, f"unknown keys {sorted(unknown)} (free, priors, sigma, kinds, "
                      "forward, soft, targets, case, note)")
        targets = self.mapping(raw.get("targets") or {}, "fit", "targets")
        bad = set(map(str, targets)) - set(FIT_TARGETS)
        if bad:
            self.fail("fit", "targets", f"unknown keys {sorted(bad)} ({', '.join(FIT_TARGETS)})")
        for key, val in targets.items():
            if not self.number(val, "fit", f"targets.{key}") > 0:
                self.fail("fit", f"targets.{key}", "must be positive")
        for key in ("free", "kinds", "forward", "soft"):
            val = raw.get(key)
            if val is not None and (not isinstance(val, list)
                                    or not all(isinstance(v, str) and v for v in val)):
                self.fail("fit", key, "must be a list of names")
        for item in raw.get("soft") or []:
            tid, _, qty = item.partition(":")
            if not tid or qty not in METRICS:
                self.fail("fit", "soft",
                          f"{short_repr(item)} is not TRIAL:QUANTITY with a registry quantity")
        for kind in raw.get("kinds") or []:
            if kind not in KINDS:
                self.fail("fit", "kinds", f"unknown kind {short_repr(kind)} ({', '.join(KINDS)})")
        for name, prior in self.mapping(raw.get("priors") or {}, "fit", "priors").items():
            prior = self.mapping(prior, "fit", f"priors.{name}")
            bad = set(map(str, prior)) - {"mean", "std", "rel"}
            if bad:
                self.fail("fit", f"priors.{name}", f"unknown keys {sorted(bad)} (mean, std, rel)")
            if str(name).startswith("u0:"):
                self.approach_prior(str(name), prior)
                continue
            if "mean" in prior:
                self.number(prior["mean"], "fit", f"priors.{name}.mean")
            for k in ("std", "rel"):
                if k in prior and not self.number(prior[k], "fit", f"priors.{name}.{k}") > 0:
                    self.fail("fit", f"priors.{name}.{k}", "must be positive")
        for qname, sig in self.mapping(raw.get("sigma") or {}, "fit", "sigma").items():
            if qname not in METRICS:
                self.fail("fit", f"sigma.{qname}", "is not a registry quantity")
            if not self.number(sig, "fit", f"sigma.{qname}") > 0:
                self.fail("fit", f"sigma.{qname}", "must be positive")
        return raw

    def approach_prior(self, name, prior):
        """A `u0:TRIAL: {mean, std}` prior: both given, speeds in m/s or with a unit."""
        fld = f"priors.{name}"
        for k in ("mean", "std"):
            if k not in prior or prior[k] is None:
                self.fail("fit", f"{fld}.{k}", "is required (an approach-speed prior needs "
                          "mean and std)")
            if isinstance(prior[k], bool) or not isinstance(prior[k], (int, float, str)):
                self.fail("fit", f"{fld}.{k}", f"must be a speed, got {short_repr(prior[k])}")
            try:
                speed = parse_conditions({"u0": prior[k]}).u0
            except UserError as exc:
                self.fail("fit", f"{fld}.{k}", str(exc).replace("condition 'u0': ", ""))
            if k == "std" and not speed > 0:
                self.fail("fit", f"{fld}.std", "must be positive")

    def fit_references(self, fit, ts):
        """The fit section's trial ids (u0:TRIAL, forward, soft) name trials of the set, and a
        soft record's quantity is measured in its trial."""
        ids = {t.id: t for t in ts.trials}
        known = ", ".join(ids) or "none"
        if "case" in fit:  # the case a fit without --case fits: one of the set's cases
            case = fit["case"]
            if not ts.cases:
                self.fail("fit", "case", "the set has no cases")
            if isinstance(case, bool) or not isinstance(case, int) or case not in ts.cases:
                self.fail("fit", "case", f"must be one of the set's cases {sorted(ts.cases)}, "
                          f"got {short_repr(case)}")
        for name in fit.get("priors") or {}:
            if str(name).startswith("u0:") and str(name)[3:] not in ids:
                self.fail("fit", f"priors.{name}",
                          f"names no trial of the set (trials: {short_repr(known)})")
        for tid in fit.get("forward") or []:
            if tid not in ids:
                self.fail("fit", "forward",
                          f"no trial {short_repr(tid)} (trials: {short_repr(known)})")
        for qname, sig in (fit.get("sigma") or {}).items():
            values = [abs(q.target) for t in ts.trials for q in t.measured
                      if q.quantity == qname and q.sigma is None]
            floor = SIGMA_REL_MIN * max(values + [1.0])
            if sig < floor:
                self.fail("fit", f"sigma.{qname}", f"{sig:.3g} is below {SIGMA_REL_MIN:g} of "
                          f"the values it weights (up to {max(values + [1.0]):g}): no "
                          "measurement is that exact")
        for item in fit.get("soft") or []:
            tid, _, qty = item.partition(":")
            if tid not in ids:
                self.fail("fit", "soft", f"{short_repr(item)}: no trial {short_repr(tid)} "
                          f"(trials: {short_repr(known)})")
            if qty not in {q.quantity for q in ids[tid].measured}:
                self.fail("fit", "soft", f"{short_repr(item)}: trial {tid} measures no {qty}")

    def fit_names(self, fit, ts):
        """Names in fit.free and fit.priors are parameters of the ship (any of its cases)."""
        names = set(fit.get("free") or []) | {
            str(n) for n in fit.get("priors") or {} if not str(n).startswith("u0:")}
        if not names:
            return
        known = _parameter_names(ts)
        if known is None:
            return
        for key in ("free", "priors"):
            for name in fit.get(key) or []:
                if str(name).startswith("u0:") or str(name) in known:
                    continue
                fld = "free" if key == "free" else f"priors.{name}"
                self.fail("fit", fld, f"ship {ts.ship!r} has no parameter "
                          f"{short_repr(str(name))} (`shipident params {ts.ship}` lists them)")

    def particular(self, raw, entry, fld):
        raw = self.mapping(raw, entry, fld)
        unknown = set(raw) - {"value", "source", "assumed", "note"}
        if unknown:
            self.fail(entry, fld,
                      f"unknown keys {sorted(map(str, unknown))} (value, source, assumed, note)")
        if "value" not in raw or raw["value"] is None:
            self.fail(entry, f"{fld}.value", "is required")
        value = raw["value"]
        if isinstance(value, str):
            pass
        else:
            value = self.number(value, entry, f"{fld}.value")
            if (fld.endswith(_POSITIVE_SUFFIXES)
                    and fld.split(".")[-1] not in COORDINATE_PARTICULARS
                    and not value > 0):
                self.fail(entry, f"{fld}.value", f"must be positive, got {value:g}")
        has_src, has_ass = raw.get("source") is not None, raw.get("assumed") is not None
        if has_src == has_ass:
            self.fail(entry, fld, "needs exactly one of 'source' or 'assumed' (with the reason)")
        source = self.text(raw.get("source"), entry, f"{fld}.source", required=False)
        assumed = self.text(raw.get("assumed"), entry, f"{fld}.assumed", required=False)
        note = self.text(raw.get("note"), entry, f"{fld}.note", required=False)
        return Particular(value, source, assumed, note)

    def particulars(self, raw, entry):
        raw = self.mapping(raw, "top level", "particulars")
        if not raw:
            self.fail("top level", "particulars", "is empty: a ship needs its particulars")
        return {str(k): self.particular(v, entry, str(k)) for k, v in raw.items()}

    def cases(self, raw, particulars):
        if raw is None:
            return {}
        raw = self.mapping(raw, "top level", "cases")
        cases = {}
        for key, val in raw.items():
            if isinstance(key, bool) or not isinstance(key, int) or key < 1:
                self.fail("cases", str(key), "case keys must be positive whole numbers")
            entry = f"case {key}"
            val = self.mapping(val, entry, None)
            title = self.text(val.get("title"), entry, "title")
            changes = self.mapping(val.get("changes") or {}, entry, "changes")
            parsed = {}
            for name, ch in changes.items():
                if str(name) not in particulars:
                    self.fail(entry, f"changes.{name}",
                              "changes a particular the ship does not have")
                parsed[str(name)] = self.particular(ch, entry, f"changes.{name}")
            retrofit = val.get("retrofit") or []
            if not isinstance(retrofit, list) or not all(isinstance(r, str) for r in retrofit):
                self.fail(entry, "retrofit", "must be a list of strings")
            cases[key] = Case(key, title, parsed, tuple(retrofit))
        return cases

    def trial(self, raw, i, ts):
        entry = f"trial #{i + 1}"
        raw = self.mapping(raw, entry, None)
        tid = raw.get("id")
        if not isinstance(tid, str) or not _ID_RE.match(tid):
            self.fail(entry, "id", f"must match [A-Za-z0-9_.-]+, got {short_repr(tid)}")
        entry = f"trial {tid}"
        unknown = set(raw) - {"id", "manoeuvre", "conditions", "case", "title", "note", "measured"}
        if unknown:
            self.fail(entry, None, f"unknown keys {sorted(map(str, unknown))}")
        man = self.require(raw, "manoeuvre", entry)
        try:
            spec = parse_spec(man)
        except UserError as exc:
            self.fail(entry, "manoeuvre", str(exc))
        try:
            cond = parse_conditions(raw.get("conditions"))
        except UserError as exc:
            self.fail(entry, "conditions", str(exc))
        case = raw.get("case")
        if ts.cases:
            if isinstance(case, bool) or not isinstance(case, int) or case not in ts.cases:
                self.fail(entry, "case",
                          f"must be one of the set's cases {sorted(ts.cases)}, "
                          f"got {short_repr(case)}")
        elif case is not None:
            self.fail(entry, "case", "the set has no cases")
        title = self.text(raw.get("title"), entry, "title", required=False)
        note = self.text(raw.get("note"), entry, "note", required=False)
        measured = raw.get("measured") or []
        if not isinstance(measured, list):
            self.fail(entry, "measured", "must be a list")
        length = ts.particular(ts.length_unit, case)
        quantities = []
        for j, q in enumerate(measured):
            quantities.extend(self.quantities(q, f"{entry}: measured #{j + 1}", spec, length))
        keys = [(q.quantity, q.index, q.kind, q.source) for q in quantities]
        if len(set(keys)) != len(keys):
            self.fail(entry, "measured", "reports the same quantity twice from the same source")
        return Trial(tid, spec.text, spec, cond, case, title, note, tuple(quantities))

    def quantities(self, raw, entry, spec, length):
        raw = self.mapping(raw, entry, None)
        unknown = set(raw) - {"quantity", "value", "index", "unit", "kind", "source", "sigma",
                              "sigma_pct", "note"}
        if unknown:
            self.fail(entry, None, f"unknown keys {sorted(map(str, unknown))}")
        name = self.require(raw, "quantity", entry)
        if not isinstance(name, str) or name not in METRICS:
            self.fail(entry, "quantity",
                      f"unknown quantity {short_repr(name)} (not a registry name)")
        if name not in spec.produces:
            self.fail(entry, "quantity", f"{name} is not produced by a {spec.kind} manoeuvre")
        metric = METRICS[name]
        entry = f"{entry} ({name})"
        unit = self.require(raw, "unit", entry)
        try:
            dim = dimension(unit)
        except UserError:
            self.fail(entry, "unit", f"unknown unit {short_repr(unit)}")
        if dim != _REGISTRY_DIMENSION[metric.unit]:
            self.fail(entry, "unit",
                      f"{short_repr(unit)} is not a unit of {name} (registry unit {metric.unit})")
        kind = self.require(raw, "kind", entry)
        if kind not in KINDS:
            self.fail(entry, "kind", f"must be one of {', '.join(KINDS)}, got {short_repr(kind)}")
        source = self.text(self.require(raw, "source", entry), entry, "source")
        note = self.text(raw.get("note"), entry, "note", required=False)
        value = self.require(raw, "value", entry)
        index = raw.get("index")
        if isinstance(value, list):
            if not metric.is_list:
                self.fail(entry, "value", f"{name} is a single value, not a list")
            if index is not None:
                self.fail(entry, "index", "give either a list value or an index, not both")
            if not value:
                self.fail(entry, "value", "is an empty list")
            pairs = [(k + 1, v) for k, v in enumerate(value)]
        else:
            if metric.is_list:
                if isinstance(index, bool) or not isinstance(index, int) or index < 1:
                    self.fail(entry, "index",
                              f"{name} is a list quantity: a 1-based index is required")
            elif index is not None:
                self.fail(entry, "index", f"{name} is not a list quantity")
            pairs = [(index, value)]
        if spec.kind == "zigzag" and name == "overshoot_deg" and pairs[-1][0] > spec.n:
            self.fail(entry, "index", f"overshoot {pairs[-1][0]} exceeds the zig-zag's n={spec.n}")
        if "sigma" in raw and "sigma_pct" in raw:
            self.fail(entry, "sigma", "give sigma or sigma_pct, not both")
        sigma_raw = raw.get("sigma")
        sigma_pct = raw.get("sigma_pct")
        if sigma_raw is not None:
            sigma_raw = self.number(sigma_raw, entry, "sigma")
            if not sigma_raw > 0:
                self.fail(entry, "sigma", "must be positive")
        if sigma_pct is not None:
            sigma_pct = self.number(sigma_pct, entry, "sigma_pct")
            if not 0 < sigma_pct <= 100:
                self.fail(entry, "sigma_pct", "must be in (0, 100]")
        out = []
        lo, hi = _RANGES[metric.unit]
        for idx, written in pairs:
            fld = "value" if len(pairs) == 1 else f"value[{idx}]"
            v = self.number(written, entry, fld)
            target = convert(v, unit, metric.unit, length)
            if not lo <= target <= hi:
                self.fail(entry, fld,
                          f"{v:g} {unit} is outside the range [{lo:g}, {hi:g}] {metric.unit}")
            if sigma_raw is not None:
                sigma = abs(convert(sigma_raw, unit, metric.unit, length))
            elif sigma_pct is not None:
                sigma = abs(target) * sigma_pct / 100.0
                if sigma == 0:
                    self.fail(entry, "sigma_pct", "is a percentage of a zero value")
            else:
                sigma = None
            if sigma is not None and not sigma >= SIGMA_REL_MIN * max(abs(target), 1.0):
                self.fail(entry, "sigma_pct" if sigma_pct is not None else "sigma",
                          f"{sigma:.3g} {metric.unit} is below {SIGMA_REL_MIN:g} of the value "
                          f"{target:g} {metric.unit}: no measurement is that exact (a fit "
                          "would weight it without limit)")
            # Keep the number as written (13 stays 13, 22.15 stays 22.15) for `trials show`.
            out.append(Quantity(name, idx, written, unit, target, sigma, kind, source, note))
        return out
