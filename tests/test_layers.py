"""The package's layers, checked on the source with `ast` (nothing is imported):

* the physics layer, models/ (`shipident.models`), imports of this project only itself,
  `shipident.errors` and `shipident.units`;
* no module imports the old top-level packages `ident`, `models` or `trialdata` (one package,
  `shipident`, is installed);
* every module of `shipident` imports only its own layer and those below (LAYERS, bottom
  first; a module no layer names fails, so a new module is placed on purpose);
* no Python file outside tests/ is over 700 lines.

Folders map to packages as pyproject.toml's package-dir says: ident/ is `shipident`, models/
is `shipident.models`; a relative import is resolved against the folder's package, so
``from .mmg import smooth_abs`` in models/ship.py is `shipident.models.mmg`. The symbolic links
ident/models and ident/trialdata (a source checkout's stand-ins for the installed layout) are
not followed, so each module is read once.
"""

import ast
import json
import os
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
#: folder -> the package it is installed as (None: not a package, plain scripts and tests)
FOLDERS = {"ident": "shipident", "models": "shipident.models", "tests": None,
           "benchmarks": None}
PROJECT = "shipident"
OLD_PACKAGES = ("ident", "models", "trialdata")
#: what models/ may import of this project, besides shipident.models itself
MODELS_MAY_IMPORT = ("shipident.errors", "shipident.units")
MAX_LINES = 700
#: the layers of shipident, bottom first (ARCHITECTURE.md): module names or package prefixes.
#: The manoeuvres sit below the data layer because the trial loader parses specs; plots.py
#: draws a SimulationResult (its `plot`) and so belongs to the simulation layer.
LAYERS = [
    # __version__: the constant the package's __init__ defines before it imports anything
    ("vocabulary", ["__version__", "errors", "units", "registry", "conditions", "outputs",
                    "jsonio", "fitdir", "progress", "acceptance"]),
    ("models", ["models"]),
    ("manoeuvres", ["manoeuvres"]),
    ("data", ["yamlload", "trials", "trialmodel", "ships", "trialdata"]),
    ("simulation", ["compiled", "limits", "simulation", "simresult", "phasedriver", "batch",
                    "sensitivity", "plots", "synth", "parallel"]),
    ("identification", ["identification", "fitrecord", "shooting", "predict", "compare",
                        "studies", "sweep", "bootstrap"]),
    ("reporting", ["report", "report_data", "report_figures", "report_html",
                   "report_sections", "report_verdict", "imo"]),
    ("front", ["api", "cli_common", "cli_ships", "cli_fit", "cli_own", "cli_scale", "cli",
               "__main__"]),
]


def _python_files(folder):
    """The .py files under ROOT/folder, symbolic links to directories not followed."""
    for dirpath, dirnames, filenames in os.walk(ROOT / folder):
        dirnames[:] = sorted(d for d in dirnames if d != "__pycache__"
                             and not (Path(dirpath) / d).is_symlink())
        for name in sorted(filenames):
            if name.endswith(".py"):
                yield Path(dirpath) / name


def _package_of(path):
    """The package a module at `path` belongs to (dotted), or None outside a package."""
    rel = path.relative_to(ROOT)
    base = FOLDERS[rel.parts[0]]
    if base is None:
        return None
    return ".".join([base, *rel.parts[1:-1]])


def _imported(tree, package):
    """(line, absolute module name) of every import in `tree`, relative ones resolved against
    `package`; ``from X import name`` gives X.name when X is a package and name may be a
    module (``from . import empirical``), else X."""
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out += [(node.lineno, alias.name) for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                if package is None:
                    out.append((node.lineno, "." * node.level + (node.module or "")))
                    continue
                parts = package.split(".")
                base = ".".join(parts[:len(parts) - node.level + 1])
                module = f"{base}.{node.module}" if node.module else base
            else:
                module = node.module
            if node.module is None:
                out += [(node.lineno, f"{module}.{alias.name}") for alias in node.names]
            else:
                out.append((node.lineno, module))
    return out


def _notebook_sources():
    """(path, cell number, source) of every code cell of notebooks/*.ipynb, IPython magics
    and shell lines blanked so that the cell parses."""
    for path in sorted((ROOT / "notebooks").glob("*.ipynb")):
        cells = json.loads(path.read_text())["cells"]
        for k, cell in enumerate(cells):
            if cell["cell_type"] != "code":
                continue
            lines = "".join(cell["source"]).splitlines()
            yield path, k, "\n".join("" if line.lstrip().startswith(("%", "!")) else line
                                     for line in lines)


def _modules():
    """(path, package, tree) of every Python module of the repository's code folders."""
    for folder in FOLDERS:
        for path in _python_files(folder):
            yield path, _package_of(path), ast.parse(path.read_text(), filename=str(path))


def _top(module):
    return module.split(".")[0]


def test_models_import_only_the_physics_layer_errors_and_units():
    bad = []
    for path, package, tree in _modules():
        if package is None or not (package == "shipident.models"
                                   or package.startswith("shipident.models.")):
            continue
        for line, module in _imported(tree, package):
            if _top(module) not in (PROJECT, *OLD_PACKAGES):
                continue  # the standard library and third-party packages
            inside = module == "shipident.models" or module.startswith("shipident.models.")
            allowed = any(module == m or module.startswith(m + ".") for m in MODELS_MAY_IMPORT)
            if not (inside or allowed):
                bad.append(f"{path.relative_to(ROOT)}:{line} imports {module}")
    assert not bad, ("modules under models/ may import, of this project, only shipident.models, "
                     + ", ".join(MODELS_MAY_IMPORT) + ":\n  " + "\n  ".join(bad))


def _layer(module):
    """The index in LAYERS of a shipident module (dotted), or None if no layer names it."""
    if module == PROJECT:
        return len(LAYERS) - 1  # the package's __init__: the public front
    rest = module[len(PROJECT) + 1:]
    for k, (_, names) in enumerate(LAYERS):
        if any(rest == n or rest.startswith(n + ".") for n in names):
            return k
    return None


def test_every_module_imports_only_its_layer_and_those_below():
    bad, unplaced = [], []
    for path, package, tree in _modules():
        if package is None:
            continue
        name = package if path.name == "__init__.py" else f"{package}.{path.stem}"
        own = _layer(name)
        if own is None:
            unplaced.append(str(path.relative_to(ROOT)))
            continue
        for line, module in _imported(tree, package):
            if _top(module) != PROJECT:
                continue
            target = _layer(module)
            if target is None or target > own:
                bad.append(f"{path.relative_to(ROOT)}:{line} ({LAYERS[own][0]}) imports {module}"
                           f" ({'no layer' if target is None else LAYERS[target][0]})")
    assert not unplaced, "modules no layer names (add them to LAYERS):\n  " + "\n  ".join(unplaced)
    assert not bad, "imports from a higher layer:\n  " + "\n  ".join(bad)


def test_no_module_imports_the_old_package_names():
    bad = []
    for path, package, tree in _modules():
        for line, module in _imported(tree, package):
            if _top(module) in OLD_PACKAGES:
                bad.append(f"{path.relative_to(ROOT)}:{line} imports {module}")
    for path, k, source in _notebook_sources():
        for line, module in _imported(ast.parse(source), None):
            if _top(module) in OLD_PACKAGES:
                bad.append(f"{path.relative_to(ROOT)} cell {k} line {line} imports {module}")
    assert not bad, ("the installed package is shipident (shipident.models, "
                     "shipident.trialdata); no top-level ident, models or trialdata:\n  "
                     + "\n  ".join(bad))


def test_no_module_outside_tests_is_over_700_lines():
    long = []
    for folder in FOLDERS:
        if folder == "tests":
            continue
        for path in _python_files(folder):
            n = len(path.read_text().splitlines())
            if n > MAX_LINES:
                long.append(f"{path.relative_to(ROOT)}: {n} lines")
    assert not long, f"modules over {MAX_LINES} lines (split them):\n  " + "\n  ".join(long)


def test_the_checks_see_what_they_check():
    """The walk finds the modules (and not twice through ident/models), and relative imports
    resolve to the package they name."""
    paths = [p.relative_to(ROOT).as_posix() for folder in FOLDERS for p in _python_files(folder)]
    assert "models/ship.py" in paths and "ident/identification/fitting.py" in paths
    assert "tests/test_layers.py" in paths
    assert not any(p.startswith(("ident/models/", "ident/trialdata/")) for p in paths)
    tree = ast.parse("from .mmg import smooth_abs\nfrom . import empirical\n"
                     "from ..errors import UserError\nfrom .models.ships import build\n")
    assert [m for _, m in _imported(tree, "shipident.models")] == [
        "shipident.models.mmg", "shipident.models.empirical", "shipident.errors",
        "shipident.models.models.ships"]
    assert [m for _, m in _imported(tree, "shipident")][3] == "shipident.models.ships"
    assert [m for _, m in _imported(ast.parse("import models.ship"), None)] == ["models.ship"]
