"""IPOPT in a fit: the fallback from the condensed Gauss-Newton solver where it cannot solve
the constraints at the start (docs/method.md), and CasADi's warnings of evaluations that are
not finite, counted and summarised, never streamed."""

import io
import json

import casadi as ca
import pytest

from shipident.cli import main
from shipident.identification.condensed import Condensed, Failures
from shipident.identification.fitting import fit
from shipident.identification.solvers.ipopt import EvalWarnings, IpoptOptions, solve_ipopt
from shipident.synth import synth_trialset, write_synth

FALLBACK = "the condensed Gauss-Newton solver could not solve the constraints at the start"


@pytest.fixture(scope="module")
def twin(tmp_path_factory):
    """A small synthetic KVLCC2 L7 table: a turn and a zig-zag, N_r to fit."""
    doc = synth_trialset("kvlcc2_l7", ["turn:35", "zigzag:20/20"], overrides={"N_r": -0.04},
                         quantities=["advance_m", "tactical_diameter_m", "overshoot_deg"],
                         noise={"advance_m": 0.3, "tactical_diameter_m": 0.3,
                                "overshoot_deg": 1.0}, seed=7)
    return write_synth(doc, str(tmp_path_factory.mktemp("twin") / "twin.yaml"))


def test_the_fallback_to_ipopt_converges_records_itself_and_says_so_once(twin, capsys,
                                                                         monkeypatch):
    opts = {"free": ["N_r"], "kinds": ["simulation"]}
    usual = fit(twin, **opts)
    assert usual.solver.method == "gauss_newton" and usual.solver.fallback is None

    def stalled(self, z0):  # what the RoRo 2 turn's plant does to the Newton iteration
        self.failures.add("the constraints' Newton iteration stalled")
        return None

    monkeypatch.setattr(Condensed, "start", stalled)
    code = main(["fit", twin, "--free", "N_r", "--kinds", "simulation", "--json"])
    out = capsys.readouterr()
    assert code == 0, out.err
    rec = json.loads(out.out)
    s = rec["solver"]
    # the transcription is still multiple shooting; the solver that solved it is IPOPT
    assert s["method"] == "multiple_shooting" and s["solver"] == "ipopt"
    assert s["converged"] and s["success"] and rec["verification"]["ok"]
    assert s["fallback"].startswith(FALLBACK)
    assert "1 x the constraints' Newton iteration stalled" in s["fallback"]
    assert sum(n.startswith(FALLBACK) for n in rec["notes"]) == 1
    notes = [line for line in out.err.splitlines() if FALLBACK in line]
    assert notes == [f"shipident: note: {s['fallback']}"]
    # the same minimum as the condensed solver's
    assert rec["parameters"]["N_r"]["value"] == pytest.approx(
        usual.parameters["N_r"].value, rel=1e-4)


class _SqrtNLP:
    """The smallest NLP `solve_ipopt` takes: min (w + 1)^2 subject to 0.5 <= sqrt(w) <= 10.
    From w = 4, IPOPT's first steps go below w = 0, where sqrt is not a number: it cuts
    them back and converges to w = 0.25."""

    def __init__(self):
        self.w = ca.MX.sym("w", 1)
        self.r = self.w + 1.0
        self.g = ca.sqrt(self.w)
        self.lbw, self.ubw, self.lbg, self.ubg = [-10.0], [10.0], [0.5], [10.0]

    def g_function(self):
        return ca.Function("nlp_jac_g", [self.w, ca.MX.sym("p", 0)],
                           [self.g, ca.jacobian(self.g, self.w)], ["x", "p"],
                           ["g", "jac_g_x"])


def test_nan_evaluations_under_ipopt_are_counted_not_streamed(capfd):
    w, report = solve_ipopt(_SqrtNLP(), [4.0], IpoptOptions(gauss_newton=False), quiet=True)
    err = capfd.readouterr().err
    assert "NaN detected" not in err and "CasADi" not in err
    assert report.converged and w[0] == pytest.approx(0.25, abs=1e-6)
    counts = report.ipopt["failed_evaluations"]
    assert set(counts) == {"non-finite values (NaN) of g"} and counts[
        "non-finite values (NaN) of g"] >= 1
    nan_notes = [n for n in report.notes if "NaN" in n]
    assert len(nan_notes) == 1
    assert f"{counts['non-finite values (NaN) of g']} x non-finite values (NaN) of g" in \
        nan_notes[0] and "IPOPT cut its step back" in nan_notes[0]
    assert report.to_dict()["ipopt"] == {"failed_evaluations": counts}


def test_other_lines_pass_the_warning_counter_unchanged():
    stream, failures = io.StringIO(), Failures()
    counter = EvalWarnings(stream, failures)
    # CasADi writes a warning in pieces
    for piece in ["CasADi - ", "2026", "-12-18 ", ' WARNING("', "s:nlp_g failed: NaN detected "
                  "for output g, at (row 0, col 0).", '") [', ".../oracle_function.cpp:411",
                  "]\n"]:
        counter.write(piece)
    counter.write("shipident: fit: solve\n")
    counter.write("CasADi - 2026-12-18 WARNING(\"something else\")\n")
    counter.write("\rshipident: fit: a bar")
    assert failures.counts == {"non-finite values (NaN) of g": 1}
    assert stream.getvalue() == ("shipident: fit: solve\n"
                                 "CasADi - 2026-12-18 WARNING(\"something else\")\n"
                                 "\rshipident: fit: a bar")
