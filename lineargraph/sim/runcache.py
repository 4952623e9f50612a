"""The cache of a command-line simulation, keyed by the files it read.

``lineargraph simulate MODEL.py`` runs the model file (code) to get its
system, then derives and generates code; a second run of the same command
on the same files needs none of it.  An entry (in the cache of
:mod:`lineargraph.numeric.cache`) holds the generated code of the run
(:func:`lineargraph.sim.driver.code_entry`) and the SHA-256 of every file
the model's execution read: the model file, every module it imported that
is neither the standard library, nor an installed package, nor this
package (whose source is in every key), and every other file it opened
for reading.  A hit re-hashes them all; any difference is a miss.  The key
holds the model file's path, the command's arguments that change the run,
the package's source hash and the Python, numpy, scipy and sympy versions.

What no file records is assumed not to change the model: a model file
whose system depends on anything else (environment variables, the time,
the network) must be run with ``LINEARGRAPH_CACHE=0``.

Nothing here imports sympy (:mod:`lineargraph.sim.stepping` runs a hit).

Examples
--------
>>> import os, tempfile
>>> saved = dict(os.environ)
>>> os.environ.update(LINEARGRAPH_CACHE_DIR=tempfile.mkdtemp(), LINEARGRAPH_CACHE="1")
>>> path = os.path.join(tempfile.mkdtemp(), "m.py")
>>> with open(path, "w") as fh:
...     _ = fh.write("X = 1\\n")
>>> k = file_key(path, {"t_end": 5.0})
>>> store(k, [path], {"answer": 42})
True
>>> load(k)
{'answer': 42}
>>> with open(path, "a") as fh:
...     _ = fh.write("X = 2\\n")
>>> load(k) is None
True
>>> os.environ.clear(); os.environ.update(saved)
"""

import contextlib
import hashlib
import os
import sys
import sysconfig
import threading

from .._api import checked_arguments
from ..numeric import cache

__all__ = ["file_key", "load", "store", "watch"]

_PACKAGE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
_LOCK = threading.Lock()
_WATCHES = []  # the sets of paths being recorded (by watch())
_HOOKED = []


def _excluded_roots():
    roots = {_PACKAGE}
    for name in ("stdlib", "platstdlib", "purelib", "platlib"):
        p = sysconfig.get_paths().get(name)
        if p:
            roots.add(os.path.realpath(p))
    return tuple(sorted(roots))


def _kept(path):
    """True for a file a model's execution read that the entry must hash."""
    path = os.path.realpath(path)
    if "__pycache__" in path.split(os.sep) or path.endswith((".pyc", ".pyo")):
        return False
    if path.startswith(_excluded_roots()) or path.startswith(os.path.realpath(cache.cache_dir())):
        return False
    return os.path.isfile(path)


def _audit(event, args):
    if event != "open" or not _WATCHES:
        return
    path, mode, flags = (tuple(args) + (None, None, None))[:3]
    if isinstance(path, int):
        return
    if mode is not None:
        if any(c in str(mode) for c in "wax+"):
            return
    elif isinstance(flags, int) and flags & (os.O_WRONLY | os.O_RDWR):
        return
    try:
        path = os.path.abspath(os.fsdecode(os.fspath(path)))
    except TypeError:
        return
    for w in list(_WATCHES):
        w.add(path)


@contextlib.contextmanager
def watch():
    """Record the files read inside the context: a set of paths, filled by
    an audit hook (file opens) and, at the end, the source files of the
    modules imported meanwhile (a module imported from its bytecode opens
    no source).

    Examples
    --------
    >>> with watch() as seen:
    ...     with open(__file__) as fh:
    ...         _ = fh.read(1)
    >>> any(p.endswith("runcache.py") for p in seen)
    True
    """
    with _LOCK:
        if not _HOOKED:
            sys.addaudithook(_audit)  # one hook per process; idle outside watch()
            _HOOKED.append(True)
    seen = set()
    before = set(sys.modules)
    _WATCHES.append(seen)
    try:
        yield seen
    finally:
        _WATCHES.remove(seen)
        for name in set(sys.modules) - before:
            f = getattr(sys.modules.get(name), "__file__", None)
            if isinstance(f, str):
                seen.add(os.path.abspath(f))


def _digest(path):
    with open(path, "rb") as fh:
        return hashlib.sha256(fh.read()).hexdigest()


@checked_arguments
def file_key(model_path, request):
    """The cache key of a run of the model file ``model_path`` with
    ``request`` (JSON data: the arguments that change the run).

    Parameters
    ----------
    model_path : str
        The model file.
    request : JSON data
        What else the run depends on.

    Examples
    --------
    >>> file_key("m.py", {"t_end": 5.0}) == file_key("m.py", {"t_end": 6.0})
    False
    """
    return cache.key_of({"what": "simulation of a model file",
                         "model": os.path.abspath(model_path), "request": request})


@checked_arguments
def store(k, files, data):
    """Store ``data`` under key ``k`` with the SHA-256 of every file of
    ``files`` that the entry depends on (see the module docstring); True
    when written.

    Parameters
    ----------
    k : str
        A key from :func:`file_key`.
    files : iterable of str
        The files the run read (:func:`watch`), the model file among them.
    data : JSON data
        What to store.
    """
    try:
        hashed = sorted([p, _digest(p)] for p in {os.path.abspath(f) for f in files} if _kept(p))
    except OSError:
        return False
    return cache.store(k, {"files": hashed, "data": data})


@checked_arguments
def load(k):
    """The data stored under key ``k``, or None: no entry, the cache off,
    or a file of the entry changed or gone.

    Parameters
    ----------
    k : str
        A key from :func:`file_key`.
    """
    entry = cache.load(k)
    if not isinstance(entry, dict) or "files" not in entry:
        return None
    for path, digest in entry["files"]:
        try:
            if _digest(path) != digest:
                return None
        except OSError:
            return None
    return entry["data"]
