"""The public Python API end to end on the KVLCC2 L7 model: load_ship, simulate (to_pandas,
plot), synth, fit (a small noise-free twin), save, load_fit, predict; the names
`dir(shipident)` lists, and unknown keywords as UserErrors."""

import matplotlib

matplotlib.use("Agg")  # before anything imports pyplot: no display in the tests

import pytest  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

import shipident  # noqa: E402
from shipident import FitResult, UserError  # noqa: E402

pytestmark = pytest.mark.integration

FREE = ["N_r", "Y_v"]
TRUTH_FACTOR = {"N_r": 0.9, "Y_v": 1.1}


@pytest.fixture(scope="module")
def ship():
    return shipident.load_ship("kvlcc2_l7")


@pytest.fixture(scope="module")
def twin(ship, tmp_path_factory):
    truth = {n: ship.params[n].value * f for n, f in TRUTH_FACTOR.items()}
    path = tmp_path_factory.mktemp("api") / "apitwin.yaml"
    doc = shipident.synth("kvlcc2_l7", ["turn:35", "zigzag:20/20"], overrides=truth, out=path)
    return path, truth, doc


@pytest.fixture(scope="module")
def fitted(twin):
    path, _, _ = twin
    return shipident.fit(path, free=FREE, kinds=["simulation"], prior_weight=0.0)


def test_dir_lists_the_public_api():
    names = set(dir(shipident))
    assert {"load_ship", "simulate", "synth", "fit", "load_fit", "FitResult", "Prediction",
            "SimulationResult", "UserError"} <= names
    assert set(shipident.__all__) <= names


def test_simulate_to_pandas_and_plot(ship):
    res = shipident.simulate(ship, "turn:35", u0=1.0)
    assert res.metrics["tactical_diameter_m"] > 0
    frame = res.to_pandas()
    assert {"t", "u", "v", "r"} <= set(frame.columns)
    assert frame.attrs["units"]["u"] == "m/s"
    assert isinstance(res.plot(), Figure)


def test_synth_writes_a_trial_file(twin):
    path, truth, doc = twin
    assert path.exists() and len(doc["trials"]) == 2
    assert shipident.load_ship(path).name == "kvlcc2_l7"


def test_fit_save_load_and_predict(fitted, twin, tmp_path):
    _, truth, _ = twin
    assert isinstance(fitted, FitResult) and fitted.success
    for n in FREE:
        p = fitted.parameters[n]
        # noise-free data: the floor is the simulator's own step error
        assert p.value == pytest.approx(truth[n], rel=2e-3), n
        assert p.std > 0 and p.unit == "-" and not p.at_bound
    assert fitted.chi2 < 1e-3
    assert fitted.dof_effective == pytest.approx(len(fitted.residuals) - len(FREE), abs=1e-6)
    frame = fitted.to_pandas()
    assert list(frame["name"]) == FREE and set(frame.attrs["units"]) == set(FREE)
    assert len(fitted.to_pandas("residuals")) == len(fitted.residuals)
    assert isinstance(fitted.plot(str(tmp_path / "z.png")), Figure)
    assert (tmp_path / "z.png").exists()

    fitted.save(tmp_path / "fit")
    loaded = shipident.load_fit(tmp_path / "fit")
    assert loaded.parameters == fitted.parameters
    assert loaded.chi2 == fitted.chi2 and loaded.success
    saved = loaded.to_json()
    for key in ("parameters", "covariance", "residuals", "solver", "verification", "chi2"):
        assert saved[key] == fitted.to_json()[key], key

    pred = loaded.predict("turn:25", u0=1.0)
    td = pred.metrics["tactical_diameter_m"]
    assert td.value > 0 and td.std > 0
    zz = loaded.predict("zigzag:10/10").metrics["overshoot_deg"]
    assert isinstance(zz.value, list) and len(zz.std) == len(zz.value)
    assert isinstance(pred.notes, list)


def test_unknown_keywords_are_user_errors(ship, twin, fitted):
    path, _, _ = twin
    with pytest.raises(UserError, match="speed"):
        shipident.simulate(ship, "turn:35", speed=1.0)
    with pytest.raises(UserError, match="onlyy"):
        shipident.fit(path, free=FREE, onlyy=["turn_35_1"])
    with pytest.raises(UserError, match="knots"):
        fitted.predict("turn:25", knots=12)


def test_the_public_api_is_typed_and_documented():
    """Every public function of `shipident` and every public method of its result objects has
    a return annotation and a docstring naming its Parameters or Returns (NumPy style)."""
    import inspect

    missing = []
    targets = [getattr(shipident, n) for n in ("load_ship", "simulate", "synth", "fit",
                                                 "load_fit")]
    for cls in (shipident.SimulationResult, FitResult):
        targets += [m for n, m in vars(cls).items() if callable(m) and not n.startswith("_")
                    and n in ("to_pandas", "plot", "save", "predict", "to_json")]
    for f in targets:
        sig = inspect.signature(f)
        doc = inspect.getdoc(f) or ""
        if sig.return_annotation is inspect.Signature.empty:
            missing.append(f"{f.__qualname__}: no return annotation")
        if "Returns" not in doc and "Parameters" not in doc:
            missing.append(f"{f.__qualname__}: no Parameters/Returns in its docstring")
    assert not missing, "\n".join(missing)
