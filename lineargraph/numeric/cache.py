"""A persistent cache of derived models, in the user's cache directory.

A second process that simulates the same system reads what the first one
derived (the friction modes of :mod:`lineargraph.sim.friction`) and
generated (the source of every function a simulation calls, with its
values folded in: :func:`lineargraph.sim.driver.code_entry`, run without
sympy by :class:`lineargraph.sim.stepping.CodeEngine`; and a command-line
run keyed by the files its model read, :mod:`lineargraph.sim.runcache`)
instead of doing it again.  An entry is keyed by a SHA-256 hash of
everything it depends on: the system as saved (:meth:`System.to_json`), its
tree requests, the request itself (what is derived: outputs, friction mode,
parameter and input values, backend), the package version, the Python,
numpy, scipy and sympy versions (:func:`versions`) and a hash of the
package's own source files (each one's path, size and modification time,
as Python's bytecode cache judges a source: an edited derivation never
reads an old entry).  A
changed value, element or tree request is another key, so it misses.
:func:`key_of` makes a key of anything else (a model file's run).

Where: ``$LINEARGRAPH_CACHE_DIR``, else ``$XDG_CACHE_HOME/lineargraph``,
else ``~/.cache/lineargraph``.  Off: ``LINEARGRAPH_CACHE=0`` in the
environment, or inside ``with lineargraph.numeric.cache.disabled():``.
:func:`clear` removes every entry.

Safety: an entry is plain JSON (expressions as sympy ``srepr`` text, read
back with sympy's own constructors only) behind a SHA-256 checksum of its
text; it is written to a temporary file in the same directory and moved
into place with :func:`os.replace`, so a concurrent reader sees the old
entry, the new one or none, never half of one.  A damaged, unreadable or
mismatching entry of any kind is a miss: it is removed and rebuilt, never
trusted.  A cache that cannot be written (a read-only directory) is
skipped silently: the result is derived as without a cache.

The cache executes the generated code it stored (only code whose checksum
matches what this package wrote), as Python executes its own bytecode
cache: the cache directory must be the user's own, not writable by
anyone else.  :func:`info` says where it is and what it holds
(``lineargraph cache info``; ``lineargraph cache clear`` empties it).

Examples
--------
>>> import os, tempfile
>>> from lineargraph.numeric import cache
>>> saved = dict(os.environ)
>>> os.environ.update(LINEARGRAPH_CACHE_DIR=tempfile.mkdtemp(), LINEARGRAPH_CACHE="1")
>>> cache.store("0" * 64, {"answer": 42})
True
>>> cache.load("0" * 64)
{'answer': 42}
>>> cache.clear(), cache.load("0" * 64)
(1, None)
>>> os.environ.clear(); os.environ.update(saved)
"""

from __future__ import annotations

import contextlib
import hashlib
import importlib
import importlib.util
import json
import os
import re
import reprlib
import sys
import tempfile
import threading
from pathlib import Path
from typing import Any, Iterator

from .. import __version__
from .._api import checked_arguments
from ..exceptions import ArgumentError

__all__ = ["cache_dir", "enabled", "disabled", "key", "key_of", "load", "store", "stamp", "clear",
           "info", "dump_expr", "load_expr", "versions"]

#: Format of an entry; part of every key, so a new format never reads an old entry.
FORMAT = 1
_SUFFIX = ".lgcache"
_state = threading.local()


@checked_arguments
def cache_dir() -> Path:
    """The cache directory (not created here).

    Examples
    --------
    >>> import os
    >>> os.environ["LINEARGRAPH_CACHE_DIR"] = "/tmp/lg-doc"
    >>> str(cache_dir())
    '/tmp/lg-doc'
    >>> del os.environ["LINEARGRAPH_CACHE_DIR"]
    """
    d = os.environ.get("LINEARGRAPH_CACHE_DIR")
    if d:
        return Path(d)
    xdg = os.environ.get("XDG_CACHE_HOME")
    if xdg:
        return Path(xdg) / "lineargraph"
    return Path.home() / ".cache" / "lineargraph"


@checked_arguments
def enabled() -> bool:
    """False when ``LINEARGRAPH_CACHE=0`` (or ``false``, ``no``, ``off``) or
    inside :func:`disabled`.

    Examples
    --------
    >>> with disabled():
    ...     enabled()
    False
    """
    if getattr(_state, "off", 0):
        return False
    return os.environ.get("LINEARGRAPH_CACHE", "1").strip().lower() not in ("0", "false", "no",
                                                                            "off")


@contextlib.contextmanager
def disabled() -> Iterator[None]:
    """A context in which the persistent cache is neither read nor written
    (in this thread).

    Examples
    --------
    >>> with disabled():
    ...     enabled()
    False
    """
    _state.off = getattr(_state, "off", 0) + 1
    try:
        yield
    finally:
        _state.off -= 1


@checked_arguments
def key(system: Any, request: Any) -> str:
    """The key of ``request`` (JSON data: what is derived) for ``system``:
    a SHA-256 hex digest of the system as saved, its tree requests, the
    package, Python and sympy versions and the request.

    Parameters
    ----------
    system : System
        The system the entry derives from.
    request : JSON data
        What is derived (e.g. outputs and a friction mode).

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.force_source("F", "v", value=1.0); s.mass("m", "v", value=2.0)
    >>> k = key(s, {"what": "test"})
    >>> len(k), k == key(s, {"what": "test"}), k == key(s, {"what": "other"})
    (64, True, False)
    >>> s.set_values(m=3.0); k == key(s, {"what": "test"})
    False
    """
    return key_of({
        "system": system.to_json(indent=None),
        "keep_in_tree": [str(b) for b in system.keep_in_tree],
        "keep_in_links": [str(b) for b in system.keep_in_links],
        "request": request,
    })


@checked_arguments
def key_of(request: Any) -> str:
    """The key of ``request`` (JSON data: everything the entry depends on
    beyond the package): a SHA-256 hex digest of it with the entry format,
    the package version, a hash of the package's source files (their
    paths, sizes and modification times) and the
    versions of Python, numpy, scipy and sympy (:func:`versions`, read
    without importing them).  :func:`key` is this for a system.

    Parameters
    ----------
    request : JSON data
        What the entry depends on.

    Examples
    --------
    >>> k = key_of({"what": "test", "file": "m.py"})
    >>> len(k), k == key_of({"what": "test", "file": "m.py"}), k == key_of({"what": "other"})
    (64, True, False)
    """
    text = json.dumps({
        "format": FORMAT,
        "lineargraph": __version__,
        "code": _code_fingerprint(),
        "versions": versions(),
        "request": request,
    }, sort_keys=True, default=str)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


_VERSIONS: dict[str, str] = {}


@checked_arguments
def versions() -> dict[str, str]:
    """The versions an entry depends on: Python's and the installed numpy,
    scipy and sympy (read without importing them).

    Examples
    --------
    >>> sorted(versions())
    ['numpy', 'python', 'scipy', 'sympy']
    """
    if not _VERSIONS:
        _VERSIONS["python"] = sys.version
        for name in ("numpy", "scipy", "sympy"):
            _VERSIONS[name] = _version(name)
    return dict(_VERSIONS)


def _version(name):
    """The version of package ``name``: its ``__version__`` when imported,
    else read from the file that defines it (``numpy/version.py``,
    ``scipy/version.py``, ``sympy/release.py``) without importing it, else
    from the package metadata (slower)."""
    mod = sys.modules.get(name)
    if mod is not None and isinstance(getattr(mod, "__version__", None), str):
        return mod.__version__
    try:
        spec = importlib.util.find_spec(name)
        if spec is not None and spec.origin:
            text = (Path(spec.origin).parent / _VERSION_FILES[name]).read_text()
            m = re.search(r"""^(?:__version__|version)\s*(?::\s*str\s*)?=\s*["']([^"']+)["']""",
                          text, re.M)
            if m:
                return m.group(1)
    except (OSError, ImportError, ValueError):
        pass
    metadata = importlib.import_module("importlib.metadata")  # slow to import: the last resort
    try:
        return metadata.version(name)
    except metadata.PackageNotFoundError:  # pragma: no cover
        return "?"


_VERSION_FILES = {"numpy": "version.py", "scipy": "version.py", "sympy": "release.py"}


_FINGERPRINT: list[str] = []


def _code_fingerprint() -> str:
    """A SHA-256 of the identity of the package's source files (read once
    per process): each file's path in the package, size and modification
    time in nanoseconds, so that an edited derivation (a changed size or
    modification time, as Python's own bytecode cache judges a source
    file) never reads an entry of the old code even when the version number
    is the same.  Their bytes are not read (hashing them cost some 20 ms of
    a cache hit's process)."""
    if not _FINGERPRINT:
        _FINGERPRINT.append(_fingerprint_of(
            os.path.dirname(os.path.dirname(os.path.realpath(__file__)))))
    return _FINGERPRINT[0]


def _fingerprint_of(top):
    """The SHA-256 of :func:`_code_fingerprint` for the folder ``top``."""
    h = hashlib.sha256()
    for rel, st in _source_files(top, ""):
        h.update(f"{rel}\0{st.st_size}\0{st.st_mtime_ns}\n".encode("utf-8", "surrogateescape"))
    return h.hexdigest()


def _source_files(top, rel):
    """``(relative path, stat)`` of every ``.py`` file under ``top``, sorted
    (``__pycache__`` folders skipped; a file that cannot be read is listed
    with the stat of nothing: size and time -1)."""
    try:
        entries = sorted(os.scandir(os.path.join(top, rel) if rel else top), key=lambda e: e.name)
    except OSError:
        return
    for e in entries:
        path = f"{rel}/{e.name}" if rel else e.name
        try:
            is_dir = e.is_dir()
        except OSError:
            is_dir = False
        if is_dir:
            if e.name != "__pycache__":
                yield from _source_files(top, path)
        elif e.name.endswith(".py"):
            try:
                yield path, e.stat()
            except OSError:
                yield path, os.stat_result((-1,) * 10)


def _path(k: str, where: str) -> Path:
    if not (isinstance(k, str) and len(k) == 64 and all(c in "0123456789abcdef" for c in k)):
        raise ArgumentError(f"{where}(): k must be a key from cache.key() (64 hex digits), "
                            f"got {reprlib.repr(k)}")
    return cache_dir() / (k + _SUFFIX)


@checked_arguments
def load(k: str) -> Any:
    """The data stored under key ``k``, or None (no entry, the cache off,
    or an entry that is damaged in any way: it is removed).

    Parameters
    ----------
    k : str
        A key from :func:`key`.
    """
    path = _path(k, "load")
    if not enabled():
        return None
    try:
        raw = path.read_bytes()
    except OSError:
        return None
    try:
        head, _, body = raw.partition(b"\n")
        if hashlib.sha256(body).hexdigest().encode("ascii") != head.strip():
            raise ValueError("checksum mismatch")
        entry = json.loads(body.decode("utf-8"))
        if entry.get("format") != FORMAT or entry.get("key") != k:
            raise ValueError("not this entry")
        return entry["data"]
    except Exception:  # any damage: a miss, and the entry goes
        with contextlib.suppress(OSError):
            path.unlink()
        return None


@checked_arguments
def stamp(k: str) -> tuple | None:
    """The file identity of the entry under key ``k`` (path, inode, size,
    modification time), or None (no entry, the cache off): a caller that
    keeps what it read of an entry in memory reads it again when the stamp
    changes (the entry rewritten, damaged or removed).

    Parameters
    ----------
    k : str
        A key from :func:`key`.

    Examples
    --------
    >>> import os, tempfile
    >>> saved = dict(os.environ)
    >>> os.environ.update(LINEARGRAPH_CACHE_DIR=tempfile.mkdtemp(), LINEARGRAPH_CACHE="1")
    >>> stamp("2" * 64) is None, store("2" * 64, 1), stamp("2" * 64) is None
    (True, True, False)
    >>> os.environ.clear(); os.environ.update(saved)
    """
    path = _path(k, "stamp")
    if not enabled():
        return None
    try:
        st = path.stat()
    except OSError:
        return None
    return (str(path), st.st_ino, st.st_size, st.st_mtime_ns)


@checked_arguments
def store(k: str, data: Any) -> bool:
    """Store the JSON data ``data`` under key ``k`` (atomically); True when
    written, False when the cache is off or cannot be written.

    Parameters
    ----------
    k : str
        A key from :func:`key`.
    data : JSON data
        What to store.
    """
    path = _path(k, "store")
    if not enabled():
        return False
    body = json.dumps({"format": FORMAT, "key": k, "data": data}, sort_keys=True).encode("utf-8")
    blob = hashlib.sha256(body).hexdigest().encode("ascii") + b"\n" + body
    tmp = None
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=".tmp-", suffix=_SUFFIX)
        with os.fdopen(fd, "wb") as fh:
            fh.write(blob)
        os.replace(tmp, path)
        return True
    except OSError:
        if tmp is not None:
            with contextlib.suppress(OSError):
                os.unlink(tmp)
        return False


@checked_arguments
def clear() -> int:
    """Remove every entry of the cache directory; the number removed.

    Examples
    --------
    >>> import os, tempfile
    >>> os.environ["LINEARGRAPH_CACHE_DIR"] = tempfile.mkdtemp()
    >>> clear()
    0
    >>> del os.environ["LINEARGRAPH_CACHE_DIR"]
    """
    n = 0
    d = cache_dir()
    if not d.is_dir():
        return 0
    for p in d.iterdir():
        if p.name.endswith(_SUFFIX):
            with contextlib.suppress(OSError):
                p.unlink()
                n += 0 if p.name.startswith(".tmp-") else 1
    return n


@checked_arguments
def info() -> dict[str, Any]:
    """What the cache holds: ``directory`` (str), ``enabled``, ``entries``
    (their number) and ``bytes`` (their size on disk).

    Examples
    --------
    >>> import os, tempfile
    >>> saved = dict(os.environ)
    >>> os.environ.update(LINEARGRAPH_CACHE_DIR=tempfile.mkdtemp(), LINEARGRAPH_CACHE="1")
    >>> store("1" * 64, [1, 2, 3]) and info()["entries"]
    1
    >>> os.environ.clear(); os.environ.update(saved)
    """
    d = cache_dir()
    n = size = 0
    if d.is_dir():
        for p in d.iterdir():
            if p.name.endswith(_SUFFIX) and not p.name.startswith(".tmp-"):
                with contextlib.suppress(OSError):
                    size += p.stat().st_size
                    n += 1
    return {"directory": str(d), "enabled": enabled(), "entries": n, "bytes": size}


@checked_arguments
def dump_expr(e: Any) -> str:
    """A sympy expression as text for an entry (:func:`sympy.srepr`).

    Parameters
    ----------
    e : sympy expression

    Examples
    --------
    >>> import sympy as sp
    >>> x = sp.Symbol("dx/dt")
    >>> load_expr(dump_expr(2 * x + 1)) == 2 * x + 1
    True
    """
    return importlib.import_module("sympy").srepr(e)


_NAMESPACE: dict[str, Any] = {}


@checked_arguments
def load_expr(text: str) -> Any:
    """The expression of :func:`dump_expr` text: evaluated with sympy's
    constructors only (no builtins).  Raises on anything else (read as a
    damaged entry).

    Parameters
    ----------
    text : str
        Text written by :func:`dump_expr`.
    """
    if not _NAMESPACE:
        sympy = importlib.import_module("sympy")
        _NAMESPACE.update({k: v for k, v in vars(sympy).items() if not k.startswith("_")})
        _NAMESPACE["__builtins__"] = {}
    if not isinstance(text, str) or "__" in text:
        raise ValueError("not an expression entry")
    return eval(text, _NAMESPACE)  # sympy constructors only; the entry is checksummed
