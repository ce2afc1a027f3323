"""Compiled CasADi functions: C code generation, the machine's C compiler, a disk cache.

CasADi evaluates SX functions in a virtual machine; the same functions generated as C and
compiled run several times faster (the MHE's Jacobian and Hessian: 0.32 -> 0.05 ms per call
at L = 20). ``compiled_nlpsol`` takes a built solver (an SX NLP, its options), generates C
for every function the solver uses (the NLP itself and the derivatives it created, custom
Gauss-Newton Hessian included), compiles them into one shared library and rebuilds the
solver from that library (``nlpsol(name, plugin, "lib.so", options)``: CasADi looks the
functions up by name). The result is the same solver on the same functions: the same
iterates up to floating-point rounding. ``compiled_function`` does the same for a plain
function (the arrival-cost update's sigma-point map: 0.23 -> 0.03 ms per tick).

Compiling takes a few seconds (about 7 s wall at L = 20 on 2 cores with ``-O1``), so the
library is kept in a cache keyed by the SHA-256 of the generated source, the CasADi version,
the compiler and its flags: a solver with the same structure and constants (window, dt,
model, process-noise weights) loads in milliseconds the next time, in any process. Data and
weights that change per tick are NLP parameters and never enter the key.

Cache folder: ``$AIRDATA_CACHE_DIR``, else ``$XDG_CACHE_HOME/airdata``, else
``~/.cache/airdata``; compiler: ``$CC``, else ``cc``. Without a compiler, or when it fails,
``compiled_nlpsol`` returns None with the reason and the caller keeps the interpreted solver.
"""
from __future__ import annotations

import contextlib
import hashlib
import logging
import os
import pathlib
import shutil
import subprocess
import tempfile

import casadi as ca

LOG = logging.getLogger("airdata_estimator.codegen")
FLAGS = ("-O1", "-fPIC")  # -O2 compiles 2-3x longer for about 10 % less time per call
KEEP = 64  # libraries kept in the cache (the oldest used are removed beyond this)


def cache_dir() -> pathlib.Path:
    if os.environ.get("AIRDATA_CACHE_DIR"):
        base = pathlib.Path(os.environ["AIRDATA_CACHE_DIR"])
    elif os.environ.get("XDG_CACHE_HOME"):
        base = pathlib.Path(os.environ["XDG_CACHE_HOME"]) / "airdata"
    else:
        base = pathlib.Path.home() / ".cache" / "airdata"
    return base / f"casadi-{ca.__version__}"


def compiler() -> str | None:
    cc = os.environ.get("CC", "cc")
    return shutil.which(cc)


def _sources(functions: list[ca.Function], folder: pathlib.Path) -> list[pathlib.Path]:
    """One C file per function (compiled in parallel)."""
    files = []
    for i, f in enumerate(functions):
        name = f"f{i}_{f.name()}.c"
        cg = ca.CodeGenerator(name, {"with_header": False})
        cg.add(f)
        cg.generate(str(folder) + os.sep)
        files.append(folder / name)
    return files


def _key(files: list[pathlib.Path], cc: str) -> str:
    h = hashlib.sha256(f"{ca.__version__}|{cc}|{' '.join(FLAGS)}".encode())
    for f in files:
        h.update(f.name.encode())
        h.update(f.read_bytes())
    return h.hexdigest()[:24]


def _compile(files: list[pathlib.Path], cc: str, target: pathlib.Path) -> None:
    """cc each file to an object (all at once), link them into ``target`` (atomically)."""
    procs = [subprocess.Popen([cc, *FLAGS, "-c", str(f), "-o", str(f.with_suffix(".o"))],
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True) for f in files]
    errors = [p.communicate()[0] for p in procs if p.wait() != 0]
    if errors:
        raise RuntimeError(errors[0].strip().splitlines()[-1] if errors[0].strip() else "compiler failed")
    tmp = target.with_name(f".{target.name}.{os.getpid()}")
    out = subprocess.run([cc, "-shared", *[str(f.with_suffix(".o")) for f in files], "-o", str(tmp), "-lm"],
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if out.returncode != 0:
        with contextlib.suppress(OSError):
            tmp.unlink()
        raise RuntimeError(out.stdout.strip() or "linker failed")
    os.replace(tmp, target)


@contextlib.contextmanager
def _locked(folder: pathlib.Path):
    """One compiling process at a time per cache (others wait, then find the library)."""
    try:
        import fcntl
    except ImportError:  # not POSIX: no lock, the atomic rename still keeps the cache sound
        yield
        return
    with open(folder / ".lock", "w") as fh:
        fcntl.flock(fh, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(fh, fcntl.LOCK_UN)


def _prune(folder: pathlib.Path) -> None:
    libs = sorted(folder.glob("*.so"), key=lambda p: p.stat().st_mtime)
    for old in libs[:-KEEP]:
        with contextlib.suppress(OSError):
            old.unlink()


def _library(functions: list[ca.Function], what: str) -> str:
    """The cached shared library holding ``functions`` (compiled now if it is not cached)."""
    cc = compiler()
    if cc is None:
        raise RuntimeError(f"no C compiler ({os.environ.get('CC', 'cc')} not found)")
    folder = cache_dir()
    folder.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="airdata_cg_") as tmp:
        files = _sources(functions, pathlib.Path(tmp))
        target = folder / f"{functions[0].name()}_{_key(files, cc)}.so"
        if not target.exists():
            with _locked(folder):
                if not target.exists():
                    LOG.info("compiling %s once (cached in %s) ...", what, folder)
                    _compile(files, cc, target)
                    _prune(folder)
    os.utime(target)
    return str(target)


def compiled_nlpsol(solver: ca.Function, plugin: str, options: dict) -> tuple[ca.Function | None, str]:
    """``solver`` (an nlpsol on an SX NLP) rebuilt on compiled functions: the NLP itself and
    every derivative it created (a custom ``hess_lag`` included). -> (solver, the library's
    path), or (None, why not)."""
    try:
        functions = [solver.oracle()] + [solver.get_function(n) for n in solver.get_function()]
        path = _library(functions, f"the functions of {solver.name()}")
        return ca.nlpsol(solver.name(), plugin, path, options), path
    except (OSError, RuntimeError) as exc:
        return None, f"compiling {solver.name()} failed: {exc}"


def compiled_function(f: ca.Function) -> tuple[ca.Function | None, str]:
    """``f`` as compiled code (``casadi.external``). -> (function, path), or (None, why not)."""
    try:
        path = _library([f], f.name())
        return ca.external(f.name(), path), path
    except (OSError, RuntimeError) as exc:
        return None, f"compiling {f.name()} failed: {exc}"
