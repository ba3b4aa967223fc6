"""Shared fixtures and the split of the suite into fast unit tests and slower integration tests.

`pytest -m "not integration"` runs the unit tests alone (seconds): the physics of components on
hand-made states, the loader, the registry, units, parsing, the layering. Integration tests
build ships (compiling their right-hand sides once per machine), simulate manoeuvres, fit,
write reports and run the notebooks; a module is marked by its `pytestmark`, and every notebook
is an integration test.
"""

import os
from pathlib import Path

import pytest
from hypothesis import settings

from shipident.cli import main
from shipident.ships import load_ship
from shipident.synth import synth_trialset, write_synth

# Hypothesis profiles: "default" keeps the suite's property tests quick (the fuzz module,
# tests/test_fuzz_cli.py, scales its max_examples and runs in under half a minute here);
# "slow" is the full run. Select with HYPOTHESIS_PROFILE=slow or --hypothesis-profile=slow.
settings.register_profile("default", max_examples=100, deadline=None)
settings.register_profile("slow", max_examples=1000, deadline=None)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "default"))


def pytest_collection_modifyitems(config, items):
    for item in items:
        if Path(str(item.fspath)).suffix == ".ipynb":
            item.add_marker(pytest.mark.integration)


@pytest.fixture(scope="session")
def kvlcc2_l7():
    """The 7 m KVLCC2 model of the MMG standard method (built once per session)."""
    return load_ship("kvlcc2_l7")


@pytest.fixture(scope="session")
def twin_fit():
    """A factory: a synthetic KVLCC2 L7 table from a chosen truth, written and fitted by the CLI.

    ``twin_fit(tmp_dir, name, manoeuvres, truth, quantities, noise=None, seed=None,
    free="N_r,Y_v")`` returns (trial-file path, fit directory); the fit must exit 0.
    """

    def make(tmp, name, manoeuvres, truth, quantities, noise=None, seed=None, free="N_r,Y_v"):
        doc = synth_trialset("kvlcc2_l7", manoeuvres, overrides=truth, quantities=quantities,
                             noise=noise, seed=seed)
        path = write_synth(doc, str(Path(tmp) / f"{name}.yaml"))
        out = Path(tmp) / "fit"
        assert main(["fit", path, "--free", free, "--kinds", "simulation", "--out", str(out),
                     "--json"]) == 0
        return path, out

    return make
