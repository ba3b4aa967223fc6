"""Fuzzing the command line (issue 17): whatever the arguments or the trial file, `main` ends
with one of the contract's exit codes (0, 1, 2, 3), never a traceback, and no exception but
SystemExit (argparse's --help and --version) escapes it.

Argument lists mix valid ship names, specs and option names with numbers of every kind (NaN,
inf, huge, negative, unicode, slash and @ lists) and paths in a temporary folder; trial files
are the shipped ones and a synthetic one, mutated at a random place; fit.json records are made
up. Fits are kept out of the expensive paths: `fit` and `study` get arguments that fail
validation early. Select the profile with HYPOTHESIS_PROFILE=slow or
`--hypothesis-profile=slow` (tests/conftest.py): the default one runs in under half a minute
here, the slow one in about five.
"""

import contextlib
import io
import json
import os
import tempfile
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from shipident.cli import main
from shipident.trials import list_trialsets, load_trialset

pytestmark = pytest.mark.integration

#: the loaded profile's example count (tests/conftest.py); each test below runs its share of
#: FUZZ times it (default profile: about 1100 cases in under half a minute here; slow: ten
#: times as many)
BASE = settings.default.max_examples
FUZZ = 3
EXIT_CODES = {0, 1, 2, 3}
SHIPS = ["kvlcc2_l7", "kvlcc2", "catamaran", "herso1", "roro1", "roro2"]
#: ships cheap enough to simulate many times (the others appear with arguments that fail first)
CHEAP_SHIP = "kvlcc2_l7"
SPECS = ["turn:35", "turn:-35", "turn:90", "turn:0", "zigzag:10/10", "zigzag:20/20,n=5",
         "zigzag:20/20,first=port", "crashstop", "stop:idle", "straightrun:100", "accel",
         "williamson", "spiral", "turn:", "zigzag:", "zigzag:1e308/1e308", "turn:nan",
         "turn:1e400", "stop:", "stop:idle,reverse@1600", "ζ:1", ""]
CONDITION_OPTIONS = ["--u0", "--rps", "--rpm", "--pitch", "--lever", "--csp",
                     "--rudder-rate", "--case", "--depth", "--current", "--wind", "--waves"]
FAST = dict(deadline=None, suppress_health_check=[HealthCheck.too_slow,
                                                  HealthCheck.function_scoped_fixture])

_numbers = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.integers(min_value=-10**6, max_value=10**6).map(str),
    st.sampled_from(["nan", "-nan", "inf", "-inf", "1e308", "-1e308", "1e-300", "0", "-0",
                     "1" * 5000, "9" * 400, "-1", "1.179", "0.2", "35", "١٢", "½", "1_000",
                     "0x10", "", " ", "--", "-"]),
)
_values = st.one_of(
    _numbers,
    st.tuples(_numbers, _numbers).map("/".join),
    st.tuples(_numbers, _numbers).map("@".join),
    st.tuples(_numbers, _numbers, _numbers).map(lambda t: f"{t[0]}/{t[1]}@{t[2]}"),
    st.sampled_from(["on", "off", "1.5 kn", "22 kn", "3 m/s", "0.2@90", "100@90", "1/15@90",
                     "1940/600", "1/2/3/4/5/6/7/8/9"]),
    st.text(max_size=12),
)


#: plausible values per option: half the fuzzed options take one, so many runs simulate
PLAUSIBLE = {
    "--u0": ["1.179", "0.5", "2.2", "3 kn", "0"], "--rps": ["10", "17.95", "-5", "0", "30"],
    "--rpm": ["600", "1940/600", "1940"], "--pitch": ["80"], "--lever": ["50"],
    "--csp": ["on", "off"], "--rudder-rate": ["15.68", "2.3", "90", "0.001"],
    "--case": ["1", "2"], "--depth": ["0.3", "0.46", "1", "30"],
    "--current": ["0.2@90", "0.5@0", "1.1@180", "1.3@45"], "--wind": ["5@45", "15@90"],
    "--waves": ["0.1/2@0", "1/5@90"],
    "--set": ["N_r=-0.05", "Y_v=1e9", "N_r=-1e308", "x=1", "t_P=0.99", "f_alpha=0"],
}
#: exit codes seen, per test (printed at the end of the module with -s)
COUNTS = {}


def run_main(argv, cwd):
    """main(argv) in `cwd` with captured streams: (exit code, stdout, stderr)."""
    out, err = io.StringIO(), io.StringIO()
    old = os.getcwd()
    os.chdir(cwd)
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                code = main(list(argv))
            except SystemExit as exc:  # --help, --version
                code = 0 if exc.code in (None, 0) else exc.code
    finally:
        os.chdir(old)
    return code, out.getvalue(), err.getvalue()


def check(argv, cwd, want_out=False):
    """The contract: an exit code of the table, no traceback, one error line on failure."""
    code, out, err = run_main(argv, cwd)
    test = os.environ.get("PYTEST_CURRENT_TEST", "?").split("::")[-1].split(" ")[0]
    COUNTS.setdefault(test, {}).setdefault(code, 0)
    COUNTS[test][code] += 1
    assert "Traceback" not in err, (argv, err)
    assert code in EXIT_CODES, (argv, code, err)
    if code:
        lines = [ln for ln in err.splitlines() if ln.startswith("shipident: error:")]
        assert lines, (argv, err)
    return (code, out) if want_out else code


@pytest.fixture(scope="module")
def workdir():
    with tempfile.TemporaryDirectory(prefix="shipident-fuzz-") as tmp:
        yield Path(tmp)
    print("\nfuzz cases by exit code:", json.dumps(COUNTS, sort_keys=True))


def _option(names, values):
    def value(name):
        pool = [st.sampled_from(PLAUSIBLE[name])] if name in PLAUSIBLE else []
        return st.one_of(*pool, values) if pool else values
    return st.sampled_from(names).flatmap(lambda n: value(n).map(lambda v: [n, v]))


def _options(names, values):
    return st.lists(_option(names, values), max_size=4).map(
        lambda pairs: [x for pair in pairs for x in pair])


@settings(max_examples=max(10, FUZZ * BASE // 2), **FAST)
@given(ship=st.sampled_from(SHIPS + ["nope", "", "ΚΒ"]), spec=st.sampled_from(SPECS),
       opts=_options(CONDITION_OPTIONS + ["--set", "--json"], _values),
       cheap=st.booleans())
def test_simulate_never_tracebacks(workdir, ship, spec, opts, cheap):
    argv = ["simulate", CHEAP_SHIP if cheap else ship, spec, *opts, "--json"]
    code, out = check(argv, workdir, want_out=True)
    if code == 0:  # no silent wrong result: the metrics are physical, the rudder within limits
        rec = json.loads(out)
        assert spec not in ("turn:90", "zigzag:1e308/1e308"), (argv, rec)
        for name, value in rec["metrics"].items():
            for v in value if isinstance(value, list) else [value]:
                assert isinstance(v, (int, float)) and abs(v) < 1e9, (argv, name, v)
        assert -5.0 <= rec["metrics"].get("speed_loss_pct", 0.0) <= 100.0, (argv, rec)


@settings(max_examples=max(10, FUZZ * BASE // 4), **FAST)
@given(opts=_options(CONDITION_OPTIONS + ["--set"], _values),
       specs=st.lists(st.sampled_from(SPECS[:6] + ["", ",", "turn:90", "x=1"]), max_size=3),
       out=st.sampled_from(["twin.yaml", "twin.txt", ""]))
def test_synth_never_tracebacks(workdir, opts, specs, out):
    argv = ["synth", CHEAP_SHIP, "--manoeuvres", ",".join(specs), "--out", out, *opts]
    check(argv, workdir)


def test_synth_into_a_missing_folder_is_a_user_error(workdir):
    assert check(["synth", CHEAP_SHIP, "--manoeuvres", "turn:35", "--out",
                  "no/such/dir/twin.yaml"], workdir) == 1


@settings(max_examples=max(10, FUZZ * BASE // 2), **FAST)
@given(cmd=st.sampled_from(["fit", "study loo", "study particulars"]),
       trialset=st.sampled_from(["nope", "no/such.yaml", "", "ζ.yaml"]),
       opts=_options(["--free", "--prior-weight", "--only", "--exclude", "--case", "--kinds",
                      "--vary", "--step", "--out", "--json", "--bogus"], _values))
def test_fit_and_study_fail_early_without_traceback(workdir, cmd, trialset, opts):
    """Only arguments that fail before any fit (an unknown trial set), so no solver runs."""
    argv = [*cmd.split(), trialset, *opts]
    assert check(argv, workdir) == 1


@settings(max_examples=max(10, FUZZ * BASE // 2), **FAST)
@given(argv=st.lists(st.one_of(
    st.sampled_from(["trials", "list", "show", "ships", "params", "report", "predict",
                     "compare", "--json", "--help", "--version", "--case", "--samples",
                     "--fit", "-h", "kvlcc2_l7", "herso1", "turn:35", "--", "-"]),
    _values), max_size=5))
def test_any_argument_list_exits_with_a_contract_code(workdir, argv):
    # keep the expensive commands on their argument-checking paths: compare without --fit
    # simulates every trial of a set, predict and report need a fit directory
    if argv and argv[0] == "compare" and "--samples" not in argv:
        argv = [*argv, "--samples", "0"]
    check(argv, workdir)


# -- mutated trial files ------------------------------------------------------------------------
_leaves = st.one_of(
    st.none(), st.booleans(), st.integers(min_value=-10**30, max_value=10**30),
    st.floats(allow_nan=True, allow_infinity=True), st.text(max_size=10),
    st.sampled_from(["1e-300", "22 kn", "turn:90", "zigzag:20/20", "u0:T1", "N_r",
                     "T1:advance_m", 10**400, 1e-300, -1e308]),
    st.lists(st.integers(), max_size=3), st.dictionaries(st.text(max_size=4), st.integers(),
                                                         max_size=2))


def _synthetic():
    with open(load_trialset("kvlcc2_l7").file, encoding="utf-8") as fh:
        doc = yaml.safe_load(fh)
    doc["trials"][0]["measured"] = [
        {"quantity": "overshoot_deg", "index": 1, "value": 10.0, "unit": "deg",
         "kind": "simulation", "source": "S1", "sigma": 1.0}]
    doc["fit"] = {"free": ["N_r"], "priors": {"N_r": {"rel": 0.5}}, "sigma": {"advance_m": 1.0},
                  "soft": [f"{doc['trials'][0]['id']}:overshoot_deg"]}
    return doc


def _docs():
    docs = {}
    for name in list_trialsets():
        with open(load_trialset(name).file, encoding="utf-8") as fh:
            docs[name] = yaml.safe_load(fh)
    docs["kvlcc2_l7_synthetic"] = _synthetic()
    return docs


DOCS = _docs()


def _paths(doc, prefix=()):
    yield prefix
    if isinstance(doc, dict):
        for k, v in doc.items():
            yield from _paths(v, prefix + (k,))
    elif isinstance(doc, list):
        for i, v in enumerate(doc):
            yield from _paths(v, prefix + (i,))


PATHS = {name: [p for p in _paths(doc) if p] for name, doc in DOCS.items()}


def _mutate(doc, path, value, mode):
    import copy  # noqa: PLC0415 (only the mutation needs it)

    doc = copy.deepcopy(doc)
    parent = doc
    for k in path[:-1]:
        parent = parent[k]
    key = path[-1]
    if mode == "delete":
        del parent[key]
    elif mode == "duplicate" and isinstance(parent, list):
        parent.append(copy.deepcopy(parent[key]))
    else:
        parent[key] = value
    return doc


@settings(max_examples=max(20, FUZZ * BASE), **FAST)
@given(data=st.data(), name=st.sampled_from(sorted(DOCS)), value=_leaves,
       mode=st.sampled_from(["replace", "delete", "duplicate"]))
def test_mutated_trial_files_never_traceback(workdir, data, name, value, mode):
    path = data.draw(st.sampled_from(PATHS[name]))
    doc = _mutate(DOCS[name], path, value, mode)
    stem = name if name in list_trialsets() else "kvlcc2_l7"
    folder = Path(tempfile.mkdtemp(dir=workdir))
    file = folder / f"{stem}.yaml"
    try:
        file.write_text(yaml.safe_dump(doc, sort_keys=False, allow_unicode=True))
    except (ValueError, OverflowError):  # a value yaml cannot write; the loader never sees it
        return
    check(["trials", "show", str(file), "--json"], workdir)


@settings(max_examples=max(5, FUZZ * BASE // 10), **FAST)
@given(data=st.data(), value=_leaves, mode=st.sampled_from(["replace", "delete", "duplicate"]))
def test_compare_of_a_mutated_file_never_tracebacks(workdir, data, value, mode):
    """compare simulates every trial of the (four-trial) synthetic KVLCC2 L7 file."""
    name = "kvlcc2_l7_synthetic"
    doc = _mutate(DOCS[name], data.draw(st.sampled_from(PATHS[name])), value, mode)
    folder = Path(tempfile.mkdtemp(dir=workdir))
    file = folder / "kvlcc2_l7.yaml"
    try:
        file.write_text(yaml.safe_dump(doc, sort_keys=False, allow_unicode=True))
    except (ValueError, OverflowError):
        return
    check(["compare", str(file), "--json"], workdir)


@settings(max_examples=max(10, FUZZ * BASE // 4), **FAST)
@given(text=st.one_of(
    st.text(max_size=200),
    st.sampled_from(["a: &a [*a]", "[" * 5000, "{" * 100 + "}" * 100, "a: 1\na: 2",
                     "schema: " + "1" * 5000, "!!python/object:os.system x", "\t\x00",
                     "a: !!binary xyz", "? [1]\n: 2", "- &x 1\n- *y"])))
def test_raw_yaml_text_never_tracebacks(workdir, text):
    folder = Path(tempfile.mkdtemp(dir=workdir))
    file = folder / "raw.yaml"
    file.write_text(text, encoding="utf-8", errors="surrogatepass")
    assert check(["trials", "show", str(file)], workdir) == 1


# -- made-up fit records ----------------------------------------------------------------------
_json = st.recursive(
    st.one_of(st.none(), st.booleans(), st.integers(), st.floats(allow_nan=False),
              st.text(max_size=6), st.sampled_from(["kvlcc2_l7", "N_r", "nope"])),
    lambda inner: st.one_of(st.lists(inner, max_size=3),
                            st.dictionaries(st.sampled_from(
                                ["ship", "free", "parameters", "value", "std", "prior",
                                 "mean", "solver", "success", "covariance", "matrix",
                                 "residuals", "trial", "quantity", "z", "case", "N_r"]),
                                inner, max_size=4)),
    max_leaves=12)


#: a small fit record of the right shape (one free parameter of the KVLCC2 L7)
FIT = {"trialset": "kvlcc2_l7", "ship": "kvlcc2_l7", "case": None, "free": ["N_r"],
       "overrides": {}, "parameters": {"N_r": {
           "value": -0.05, "std": 0.005, "unit": "-", "prior": {"mean": -0.049, "std": 0.015},
           "bounds": [None, None], "at_bound": False}},
       "covariance": {"names": ["N_r"], "matrix": [[2.5e-5]]},
       "correlation": {"names": ["N_r"], "matrix": [[1.0]]}, "residuals": [],
       "solver": {"success": True, "status": "ok", "iterations": 3, "wall_s": 0.1},
       "identifiability": {"unidentifiable": [], "threshold": 0.01, "units": "std"},
       "verification": {"ok": True, "max_rel_diff": 0.0}, "chi2": 0.0, "dof_effective": 1.0,
       "prior_weight": 1.0, "notes": []}


@settings(max_examples=max(10, FUZZ * BASE // 4), **FAST)
@given(rec=st.one_of(_json, st.builds(lambda *a: a, st.data(), _leaves,
                                      st.sampled_from(["replace", "delete"]))),
       cmd=st.sampled_from(["predict", "report"]))
def test_made_up_fit_json_never_tracebacks(workdir, rec, cmd):
    """Random JSON, and the small fit record mutated at one place."""
    if isinstance(rec, tuple):
        data, value, mode = rec
        rec = _mutate(FIT, data.draw(st.sampled_from([p for p in _paths(FIT) if p])), value,
                      mode)
    folder = Path(tempfile.mkdtemp(dir=workdir))
    try:
        (folder / "fit.json").write_text(json.dumps(rec))
    except (ValueError, TypeError):  # a value JSON cannot hold
        return
    argv = ["predict", str(folder), "turn:35"] if cmd == "predict" else ["report", str(folder)]
    check(argv, workdir)


# -- a tiny twin (one free parameter, two trials), fitted with fuzzed options ------------------
@pytest.fixture(scope="module")
def twin(workdir):
    path = workdir / "twin.yaml"
    assert check(["synth", CHEAP_SHIP, "--manoeuvres", "turn:35,zigzag:10/10", "--set",
                  "N_r=-0.04", "--out", str(path)], workdir) == 0
    return path


_FIT_OPTIONS = {
    "--free": ["N_r", "N_r,Y_v", "nope", "", "N_r,N_r", "u0"],
    "--prior-weight": ["0", "1", "1e9", "-1", "nan", "x"],
    "--only": ["turn_35_1", "nope", ""], "--exclude": ["zigzag_10_10_2", "turn_35_1", "nope"],
    "--kinds": ["simulation", "sea_trial", "estimate,simulation", "nope"],
    "--case": ["1", "0", "x"],
}


@settings(max_examples=max(5, FUZZ * BASE // 5), **FAST)
@given(opts=st.lists(st.sampled_from(sorted(_FIT_OPTIONS)).flatmap(
    lambda n: st.sampled_from(_FIT_OPTIONS[n]).map(lambda v: [n, v])), max_size=3))
def test_fit_of_a_tiny_twin_never_tracebacks(workdir, twin, opts):
    argv = ["fit", str(twin), "--free", "N_r", "--kinds", "simulation",
            *[x for pair in opts for x in pair], "--json"]
    check(argv, workdir)
