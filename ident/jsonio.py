"""Standard JSON out of numpy-laden records: non-finite floats become null (json.dumps would
write NaN, which is not JSON), numpy scalars and arrays become Python numbers and lists; files
are written through `shipident.outputs` (a unique temporary file, fsynced and renamed), so a
reader never sees half a file."""

import json
import math

import numpy as np

from .outputs import atomic_open


def json_safe(obj):
    """A copy of `obj` that json.dump(..., allow_nan=False) accepts."""
    if isinstance(obj, (np.floating, np.integer)):
        obj = obj.item()
    if isinstance(obj, np.bool_):
        return bool(obj)
    if isinstance(obj, np.ndarray):
        obj = obj.tolist()
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    if isinstance(obj, dict):
        return {k: json_safe(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [json_safe(v) for v in obj]
    return obj


def dump(obj, stream):
    """Write `obj` as indented standard JSON to a text stream."""
    json.dump(json_safe(obj), stream, indent=2, allow_nan=False)
    stream.write("\n")


def write_atomic(obj, path):
    """Write `obj` as JSON to `path` atomically (`shipident.outputs.atomic_open`); its path."""
    with atomic_open(path, "w") as fh:
        dump(obj, fh)
    return path
