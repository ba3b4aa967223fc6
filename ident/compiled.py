"""The compiled-code cache: CasADi Functions built into shared libraries, trusted only once checked.

`build(name, functions)` generates C for the Functions (CasADi's code generator), and returns
the path of a shared library that holds them, or None when the caller must run CasADi's
virtual machine instead (no compiler, SHIPIDENT_NO_COMPILE set, or a failure). Libraries live in
the cache folder `$SHIPIDENT_CACHE` (default ~/.cache/shipident) under the name
``NAME-DIGEST-OPT.so``, DIGEST a hash of the generated source, so a changed model builds anew.

How a library comes to be trusted:

* One build at a time per cache folder (an advisory lock on the folder: a process that waited
  finds the library built and loads it). It is compiled into a unique temporary file of the
  cache folder (tempfile), and tried in a child process: loaded (ctypes, then
  ``casadi.external`` of every function), every function evaluated at one point and the
  values compared with CasADi's virtual machine in this process. A library that does not
  load, lacks a symbol, crashes the child or computes other values is never renamed into
  place; one that passes is renamed to its cache name (os.replace: a concurrent reader never
  sees half a file), and its SHA-256 is written beside it in
  ``NAME.so.sha256`` (the format of ``sha256sum``, so ``sha256sum -c`` checks a cache by hand).
* On every load the library's bytes must match its ``.sha256`` file, and it must load in this
  process with all its symbols. On Linux it must first be a whole ELF file (`elf_complete`):
  dlopen raises OSError for a file that is no library, but a truncated library can kill the
  process in dlopen (SIGBUS) instead. A library without a ``.sha256`` file (built by an older
  shipident, at install time, or by a process that has not yet written it) is tried in a child
  process as a new one is, and adopted (its ``.sha256`` written) when it passes.
* A library that fails any of these (checksum mismatch, does not load, symbol missing) is moved
  aside (``NAME.so.bad``, the previous one replaced; its ``.sha256`` file deleted) and rebuilt
  once.
  A rebuild that fails, or a cache folder that cannot be created or written (``$SHIPIDENT_CACHE``
  a regular file, a path under one), makes `build` return None: the caller runs the same
  Functions in CasADi's virtual machine, which gives the compiled results to round-off (the
  simulator, whose error-controlled driver exists only compiled, then takes RK4 at half its
  step: the same results within its stated accuracy, `shipident.simulation`).

Each of these events issues one `ShipidentWarning` (one line on stderr; under Python's default
filter each text once a run); a healed cache gives none on the next run.
"""

import _ctypes  # dlclose: ctypes has no public way to unload a library
import contextlib
import ctypes
import hashlib
import json
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import time
import warnings

import casadi as ca
import numpy as np

try:
    import fcntl
except ImportError:  # not POSIX: no advisory lock, concurrent builds each build (and agree)
    fcntl = None

from . import progress
from .errors import ShipidentWarning

TRIAL_VALUE = 0.5  # every input entry of the trial evaluation
TRIAL_RTOL = 1e-6  # relative to an output's largest magnitude: round-off passes, garbage fails
TIMEOUT = 300  # s, for the compiler and for the child process's trial

# The trial of a library, run in a child process so that a library that crashes when loaded or
# called takes the child down, not the caller. argv: library path; stdin: JSON
# {"symbols": [...], "functions": [...], "value": x}; stdout: JSON {function: [output
# nonzeros, ...]}.
_TRIAL = r"""
import ctypes, json, sys
import casadi as ca
lib = sys.argv[1]
spec = json.loads(sys.stdin.read())
dll = ctypes.CDLL(lib)
for s in spec["symbols"]:
    getattr(dll, s)
out = {}
for name in spec["functions"]:
    f = ca.external(name, lib)
    try:
        res = f.call([ca.DM(f.sparsity_in(i), spec["value"]) for i in range(f.n_in())])
    except RuntimeError:  # the function itself fails there (an assertion): nothing to compare
        out[name] = None
        continue
    out[name] = [list(r.nonzeros()) for r in res]
sys.stdout.write(json.dumps(out))
"""


class LibraryError(Exception):
    """A library that cannot be trusted; the message says why (one clause)."""


def root_name() -> str:
    """The cache folder's path as configured (not created)."""
    return os.environ.get("SHIPIDENT_CACHE") or os.path.join(
        os.path.expanduser("~"), ".cache", "shipident")


def cache_dir() -> str:
    """The cache folder, created if missing.

    Returns
    -------
    str
        ``$SHIPIDENT_CACHE``, or ``~/.cache/shipident`` when it is unset or empty.

    Raises
    ------
    OSError
        When the folder cannot be created (a regular file in its place or above it).
    """
    root = root_name()
    if os.path.exists(root) and not os.path.isdir(root):
        raise NotADirectoryError(20, "a file, not a directory", root)
    os.makedirs(root, exist_ok=True)
    return root


def sha256_of(path: str) -> str:
    """The SHA-256 of a file's bytes (hex digits)."""
    digest = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def checksum_path(lib: str) -> str:
    """The ``.sha256`` file beside library `lib`."""
    return lib + ".sha256"


_REGISTRY = {}  # the warnings already shown (under the default filter: each text once a run)


def _warn(message):
    # warn_explicit with the pseudo-location "shipident", line 0: Python then prints the warning
    # as one line ("shipident:0: ShipidentWarning: ..."; it finds no source line to add), and a
    # user silences it with warnings.filterwarnings("ignore", category=ShipidentWarning).
    warnings.warn_explicit(message, ShipidentWarning, "shipident", 0, registry=_REGISTRY)


def _trial_values(functions):
    """Outputs (nonzeros) of each Function at the trial point, by CasADi's virtual machine
    (None for a Function that fails there)."""
    out = {}
    for f in functions:
        try:
            res = f.call([ca.DM(f.sparsity_in(i), TRIAL_VALUE) for i in range(f.n_in())])
        except RuntimeError:
            out[f.name()] = None
            continue
        out[f.name()] = [list(r.nonzeros()) for r in res]
    return out


def _try_in_child(lib, functions, symbols):
    """Load `lib` and evaluate its functions in a child process; compare with this process.
    Raises LibraryError when the library does not load, crashes, or computes other values."""
    spec = {"symbols": [f.name() for f in functions] + list(symbols),
            "functions": [f.name() for f in functions], "value": TRIAL_VALUE}
    try:
        proc = subprocess.run([sys.executable, "-c", _TRIAL, lib], input=json.dumps(spec),
                              capture_output=True, text=True, timeout=TIMEOUT)
    except (OSError, subprocess.SubprocessError) as exc:
        raise LibraryError(f"its load test could not run ({exc})") from None
    if proc.returncode != 0:
        lines = proc.stderr.strip().splitlines()
        why = lines[-1] if lines else f"exit status {proc.returncode}"
        if proc.returncode < 0:
            why = f"the loading process died of signal {-proc.returncode}"
        raise LibraryError(f"it fails to load ({why})")
    try:
        got = json.loads(proc.stdout)
    except ValueError:
        raise LibraryError("its load test gave no result") from None
    for name, ref in _trial_values(functions).items():
        if name not in got:
            raise LibraryError(f"its function {name!r} is missing")
        if ref is None:
            continue  # the virtual machine fails there too: only the load is tested
        if got[name] is None:
            raise LibraryError(f"its function {name!r} fails where CasADi's does not")
        if len(got[name]) != len(ref):
            raise LibraryError(f"its function {name!r} has other outputs")
        for a, b in zip(got[name], ref):
            a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
            scale = np.max(np.abs(b[np.isfinite(b)]), initial=1.0)
            if a.shape != b.shape or not np.allclose(a, b, rtol=0, atol=TRIAL_RTOL * scale,
                                                     equal_nan=True):
                raise LibraryError(f"its function {name!r} computes other values than CasADi")


def elf_complete(path: str) -> bool:
    """Whether a file is a whole ELF file: its header, program and section header tables and
    every segment lie within its bytes.

    A file cut short after its program headers passes dlopen's own checks, and the process
    then dies of SIGBUS when the loader touches the missing pages; this check catches it first.

    Parameters
    ----------
    path : str
        The file.

    Returns
    -------
    bool
        False for a file that is not ELF or is truncated.
    """
    with open(path, "rb") as fh:
        data = fh.read()
    if len(data) < 64 or data[:4] != b"\x7fELF" or data[4] not in (1, 2) or data[5] not in (1, 2):
        return False
    end = "<" if data[5] == 1 else ">"
    if data[4] == 2:  # ELF64: e_phoff, e_shoff; e_phentsize, e_phnum, e_shentsize, e_shnum
        phoff, shoff = struct.unpack_from(end + "QQ", data, 0x20)
        phent, phnum, shent, shnum = struct.unpack_from(end + "HHHH", data, 0x36)
        word, at_offset, at_size = end + "Q", 8, 32  # p_offset, p_filesz in a program header
    else:
        phoff, shoff = struct.unpack_from(end + "II", data, 0x1C)
        phent, phnum, shent, shnum = struct.unpack_from(end + "HHHH", data, 0x2A)
        word, at_offset, at_size = end + "I", 4, 16
    size = len(data)
    if phoff + phnum * phent > size or shoff + shnum * shent > size:
        return False
    for k in range(phnum):
        base = phoff + k * phent
        (offset,) = struct.unpack_from(word, data, base + at_offset)
        (filesz,) = struct.unpack_from(word, data, base + at_size)
        if offset + filesz > size:
            return False
    return True


def _load_here(lib, functions, symbols):
    """dlopen `lib` in this process and look up its symbols (LibraryError when it fails). On
    Linux the file must first be a whole ELF file (`elf_complete`): dlopen raises OSError for
    a file that is not a library at all, but a truncated one can kill the process."""
    if sys.platform.startswith("linux") and not elf_complete(lib):
        raise LibraryError("it is truncated or not a shared library")
    try:
        dll = ctypes.CDLL(lib)
    except OSError as exc:
        raise LibraryError(f"it fails to load ({exc})") from None
    for s in [f.name() for f in functions] + list(symbols):
        try:
            getattr(dll, s)
        except AttributeError:
            # Unload it: dlopen of a path already loaded returns the old mapping, so the
            # rebuilt library at this path would not be seen by this process otherwise.
            if hasattr(_ctypes, "dlclose"):
                _ctypes.dlclose(dll._handle)
            raise LibraryError(f"it lacks the symbol {s!r}") from None


def _write_checksum(lib):
    """Write `lib`'s ``.sha256`` file (atomically); False when the folder is not writable."""
    side = checksum_path(lib)
    try:
        fd, tmp = tempfile.mkstemp(dir=os.path.dirname(lib), prefix=".sha256-", suffix=".part")
        with os.fdopen(fd, "w") as fh:
            fh.write(f"{sha256_of(lib)}  {os.path.basename(lib)}\n")
        os.chmod(tmp, 0o644)
        os.replace(tmp, side)
        return True
    except OSError:
        return False


def verify(lib: str, functions: list, symbols=()) -> bool:
    """Check a cached library before it is trusted.

    Parameters
    ----------
    lib : str
        Path of the library.
    functions : list of casadi.Function
        The Functions it must hold (their names are its symbols).
    symbols : sequence of str
        Further symbols it must export.

    Returns
    -------
    bool
        True when the library matches its ``.sha256`` file (or, without one, passes the child
        process's trial and is adopted) and loads here with all its symbols.

    Raises
    ------
    LibraryError
        When it fails any check; the message says which.
    """
    side = checksum_path(lib)
    if os.path.exists(side):
        try:
            with open(side) as fh:
                expected = (fh.read().split() or [""])[0]
            actual = sha256_of(lib)
        except (OSError, UnicodeDecodeError) as exc:
            raise LibraryError(f"it or its checksum file cannot be read ({exc})") from None
        if actual != expected:
            raise LibraryError("its bytes do not match its checksum file")
    else:
        _try_in_child(lib, functions, symbols)
        _write_checksum(lib)  # adopted; in a read-only cache it is tried again next time
    _load_here(lib, functions, symbols)
    return True


def _move_aside(lib):
    """Move a bad library to NAME.so.bad and delete its checksum file (either may be gone: a
    concurrent process may have healed it first)."""
    for action in (lambda: os.replace(lib, lib + ".bad"),
                   lambda: os.unlink(checksum_path(lib))):
        try:
            action()
        except OSError:
            pass


def _remove_stale_parts(folder):
    """Delete temporary files of builds that died (killed mid-compile) in `folder`: ``.part``
    files older than twice the build's time limit."""
    try:
        entries = list(os.scandir(folder))
    except OSError:
        return
    limit = time.time() - 2 * TIMEOUT
    for entry in entries:
        try:
            if (entry.name.startswith(".") and entry.name.endswith(".part")
                    and entry.stat().st_mtime < limit):
                os.unlink(entry.path)
        except OSError:
            pass


def _compiler():
    return shutil.which(os.environ.get("CC", "gcc")) or shutil.which("cc")


def _generate(name, functions, extra, folder):
    """Write the C source of `functions` (and `extra`) to folder/NAME.c; its digest (20 hex)."""
    cg = ca.CodeGenerator(f"{name}.c", {"with_header": False})
    for f in functions:
        cg.add(f)
    cg.generate(folder + os.sep)
    src = os.path.join(folder, f"{name}.c")
    if extra:
        with open(src, "a") as fh:
            fh.write(extra)
    return src, sha256_of(src)[:20]


def _build_into(lib, compiler, src, opt, functions, symbols):
    """Compile `src` into a temporary file beside `lib`, try it, and rename it into place with
    its checksum file. Raises LibraryError (the compiler failed or the result is bad) or
    OSError (the folder is not writable)."""
    fd, part = tempfile.mkstemp(dir=os.path.dirname(lib), prefix=f".{os.path.basename(lib)}-",
                                suffix=".part")
    os.close(fd)
    try:
        # Relative source path from its folder: the library's bytes then do not depend on the
        # temporary folder's name, so concurrent builds of one source write the same file.
        try:
            proc = subprocess.run([compiler, *opt.split(), "-shared", "-fPIC", "-o", part,
                                   os.path.basename(src)], cwd=os.path.dirname(src),
                                  capture_output=True, text=True, timeout=TIMEOUT)
        except (OSError, subprocess.SubprocessError) as exc:
            raise LibraryError(f"the compiler {compiler} could not run ({exc})") from None
        if proc.returncode != 0:
            lines = proc.stderr.strip().splitlines()
            raise LibraryError(f"the compiler {compiler} failed (exit status {proc.returncode}"
                               + (f": {lines[-1]}" if lines else "") + ")")
        _try_in_child(part, functions, symbols)
        os.chmod(part, 0o755)
        os.replace(part, lib)
    finally:
        if os.path.exists(part):
            os.unlink(part)
    _write_checksum(lib)


def build(name: str, functions: list, opt: str = "-O2", extra: str = "",
          symbols=()) -> str | None:
    """Path of a verified shared library holding `functions`, or None to run them interpreted.

    Parameters
    ----------
    name : str
        Stem of the library's file name.
    functions : list of casadi.Function
        The Functions to compile; each is a symbol of the library.
    opt : str
        The compiler's optimisation flags, separated by spaces (part of the file name, without
        the spaces).
    extra : str
        C source appended to the generated code.
    symbols : sequence of str
        Further symbols `extra` defines that the library must export.

    Returns
    -------
    str or None
        The library's path; None without a compiler, with SHIPIDENT_NO_COMPILE set, or when no
        good library can be had (then one ShipidentWarning says why).
    """
    if os.environ.get("SHIPIDENT_NO_COMPILE"):
        return None
    compiler = _compiler()
    if compiler is None:
        return None
    fallback = ("using CasADi's virtual machine (slower; the same results within the "
                "simulator's accuracy)")
    try:
        root = cache_dir()
    except OSError as exc:
        _warn(f"compiled-code cache {root_name()!r} is unusable ({exc.strerror or exc}); "
              f"{fallback}")
        return None
    try:
        tmp = tempfile.mkdtemp(prefix="shipident-cg-")
    except OSError as exc:
        _warn(f"no temporary folder for generated code ({exc}); {fallback}")
        return None
    try:
        return _cached(root, tmp, name, functions, opt, extra, symbols, compiler, fallback)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def _what(name):
    """What a library holds, for the compile notice."""
    if name.endswith("_integrator"):
        return "the right-hand side and its integrator"
    if "_shooting" in name:
        return "the right-hand side's shooting functions"
    return name


def _cached(root, tmp, name, functions, opt, extra, symbols, compiler, fallback):
    """`build` once its folders exist: a verified library, healed or built, or None."""
    try:
        src, digest = _generate(name, functions, extra, tmp)
    except OSError as exc:
        _warn(f"could not write the generated code of {name} ({exc}); {fallback}")
        return None
    lib = os.path.join(root, f"{name}-{digest}{''.join(opt.split())}.so")
    bad = None
    if os.path.exists(lib):
        try:
            verify(lib, functions, symbols)
            return lib
        except LibraryError as exc:
            bad = f"compiled library {lib} was bad ({exc}): moved aside to {lib}.bad"
            _move_aside(lib)
    with _build_lock(root):
        if os.path.exists(lib):  # built by another process while this one waited
            try:
                verify(lib, functions, symbols)
                return lib
            except LibraryError as exc:
                bad = f"compiled library {lib} was bad ({exc}): moved aside to {lib}.bad"
                _move_aside(lib)
        _remove_stale_parts(root)
        progress.current().notice(f"compiling {_what(name)} into {os.path.basename(lib)}, "
                                  "once per machine, up to about 40 s")
        try:
            _build_into(lib, compiler, src, opt, functions, symbols)
            _load_here(lib, functions, symbols)
        except (LibraryError, OSError) as exc:
            what = f"{bad}, and its rebuild failed" if bad else f"could not build {lib}"
            why = (str(exc) if isinstance(exc, LibraryError) else
                   f"compiled-code cache {root!r} not writable: {exc.strerror or exc}")
            _warn(f"{what} ({why}); {fallback}")
            return None
    if bad:
        _warn(f"{bad} and rebuilt")
    return lib


@contextlib.contextmanager
def _build_lock(root):
    """One build at a time in the cache folder `root` on this machine: an advisory lock on
    the folder itself (no lock file), so that processes that need one library at once (the
    workers of a cluster, on a cold cache) build it once and the others wait and load it.
    Without the lock (not POSIX, a folder that cannot be opened) builds run side by side, each
    into its own temporary file, and agree."""
    fd = None
    if fcntl is not None:
        try:
            fd = os.open(root, os.O_RDONLY)
            fcntl.flock(fd, fcntl.LOCK_EX)
        except OSError:
            if fd is not None:
                os.close(fd)
            fd = None
    try:
        yield
    finally:
        if fd is not None:
            os.close(fd)  # releases the lock
