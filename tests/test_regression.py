"""Every built-in ship's every manoeuvre gives the metrics recorded in
tests/data/regression_metrics.json, bit for bit (the table was recorded before the architecture
move; `python tests/regression/record.py --check` prints every difference). A change that
alters the numerics on purpose re-records the table in the same commit and lists each change
against the tolerance it states."""

import json

import pytest
from regression.record import TABLE, differences, record

pytestmark = pytest.mark.integration


def test_metrics_are_bit_identical_to_the_recorded_table():
    new = json.loads(json.dumps(record()))
    diff = differences(new, json.loads(TABLE.read_text()))
    assert not diff, "\n".join(diff[:20])
