"""Reading and writing project files (``*.vtsi.json``, docs/project-format.md).

Loading parses JSON only (nothing in a file is ever executed), upgrades an
older schema version through :data:`MIGRATIONS`, then validates: a file that
does not load raises one :class:`~projects.errors.ProjectError` listing every
problem. Saving writes the document as it is, valid or not (work in progress
can be saved), to a temporary file next to the target, keeps the previous
file as ``<path>.bak`` and renames the temporary file over the target: at
every moment the path holds the old content or the new, never part of one.
"""
from __future__ import annotations

import copy
import json
import os
import re
import time
import uuid
from contextlib import contextmanager
from typing import Callable, Iterator

from . import document
from .document import Project
from .errors import Problem, ProjectError
from .validation import validate

def _v1_to_v2(data: dict) -> dict:
    """Version 2 adds the optional top-level ``assessment`` object (the EN assessment settings of
    the bridge; absent: every field's default). A version-1 document has none, and means the same
    as version 2: it is returned as it is."""
    return data


def _v2_to_v3(data: dict) -> dict:
    """Version 3 adds traffic scenarios: the top-level ``speed_profiles`` table and, on an analysis,
    its train's ``acceleration``, ``v_min``, ``v_max``, ``speed_profile``, ``direction`` and
    ``entry_time``, its ``other_trains`` and its sweep's ``speed_of`` — all optional, absent meaning
    one train at a constant speed entering forward, as before. A version-2 document has none of
    them and means the same as version 3: it is returned as it is (loading adds the empty table)."""
    return data


#: Version N → a function turning a version-N document into a version-N+1 one. It gets a copy it
#: may change and must accept any content (validation runs after the migrations); :func:`migrate`
#: sets ``schema_version`` itself.
MIGRATIONS: dict[int, Callable[[dict], dict]] = {1: _v1_to_v2, 2: _v2_to_v3}

#: Top-level keys in the order they are written; any others (an invalid document) follow.
KEY_ORDER = ("format", "schema_version", *document.SETTINGS, *document.TABLES)
#: Objects and lists shorter than this, indentation included, are written on one line.
LINE_WIDTH = 100

_JSON_TYPES = {dict: "an object", list: "a list", str: "a string", bool: "true or false", int: "a number",
               float: "a number", type(None): "null"}


def migrate(data: dict) -> dict:
    """A copy of ``data`` upgraded, one version at a time, to ``document.SCHEMA_VERSION``.

    A ``schema_version`` that is not a whole number, is newer than this
    program or has no migration is left as it is, for validation to report.
    """
    data = copy.deepcopy(data)
    version = data.get("schema_version")
    while (isinstance(version, int) and not isinstance(version, bool) and version < document.SCHEMA_VERSION
           and version in MIGRATIONS):
        data = MIGRATIONS[version](data)
        version += 1
        data["schema_version"] = version
    return data


#: Deepest nesting of lists and objects a project file may have (a project nests 5 levels; the
#: limit keeps every later pass — migration, validation, copies — far from Python's recursion limit).
MAX_DEPTH = 32
#: Longest whole number (digits) a project file may hold (Python refuses to convert more than
#: 4 300 digits, and no project quantity needs more than a few).
MAX_INT_DIGITS = 30


class _LongNumber(ValueError):
    def __init__(self, digits: int):
        super().__init__(digits)
        self.digits = digits

    def where(self, text: str) -> str:
        """"line L, column C" of the first run of that many digits in ``text``."""
        m = re.search(r"\d{%d,}" % self.digits, text)
        if m is None:
            return "a number"
        line = text.count("\n", 0, m.start()) + 1
        return f"line {line}, column {m.start() - text.rfind(chr(10), 0, m.start())}"


def _parse_int(literal: str) -> int:
    digits = len(literal.lstrip("-"))
    if digits > MAX_INT_DIGITS:
        raise _LongNumber(digits)
    return int(literal)


def _structure_problem(data) -> str | None:
    """The first problem of a parsed file's shape that no later pass could report as a field's
    problem: nesting deeper than MAX_DEPTH, or a string (key or value) holding a lone surrogate
    (text no UTF-8 file or terminal can hold). Walked iteratively (no recursion)."""
    stack = [(data, 1, "")]
    while stack:
        value, depth, path = stack.pop()
        if depth > MAX_DEPTH:
            return f"{path or 'the file'}: nested more than {MAX_DEPTH} levels deep; accepted: at most {MAX_DEPTH}"
        items = value.items() if isinstance(value, dict) else enumerate(value) if isinstance(value, list) else ()
        for key, item in items:
            where = f"{path}/{key}"
            for text in (key, item):
                if isinstance(text, str) and any("\ud800" <= ch <= "\udfff" for ch in text):
                    return (f"{where}: {ascii(text)} holds a lone surrogate (not a character: no UTF-8 text can "
                            "hold it); accepted: Unicode text")
            if isinstance(item, (dict, list)):
                stack.append((item, depth + 1, where))
    return None


def _file_error(source: str, message: str, title: str) -> ProjectError:
    return ProjectError([Problem("file", source, None, message)], title=title)


def loads_project(text: str, source: str = "<string>") -> Project:
    """The project in the JSON ``text``, migrated and validated (``source`` names it in messages).

    Raises ProjectError: not JSON (with line and column), not a JSON object,
    or every problem validation finds.
    """
    title = f"{source} cannot be opened"
    try:
        data = json.loads(text, parse_int=_parse_int)
    except json.JSONDecodeError as e:
        raise _file_error(source, f"not valid JSON: {e.msg} at line {e.lineno}, column {e.colno}", title) from None
    except _LongNumber as e:
        raise _file_error(source, f"{e.where(text)}: a number of {e.digits} digits; accepted: whole numbers of at most "
                                  f"{MAX_INT_DIGITS} digits", title) from None
    except RecursionError:
        raise _file_error(source, f"not readable: the JSON is nested too deeply; accepted: at most {MAX_DEPTH} "
                                  "levels", title) from None
    if not isinstance(data, dict):
        raise _file_error(source, f"the file holds {_JSON_TYPES[type(data)]}; accepted: a JSON object "
                                  f'{{"format": "{document.FORMAT}", …}}', title)
    problem = _structure_problem(data)
    if problem:
        raise _file_error(source, problem, title)
    project = Project(migrate(data))
    problems = validate(project)
    if problems:
        raise ProjectError(problems, title=title)
    return project


def load_project(path) -> Project:
    """The project in the file ``path`` (UTF-8, with or without a byte-order mark); see loads_project.
    Temporaries of killed saves of that file older than STALE_TEMPORARY_S are removed first."""
    source = os.fspath(path)
    _remove_stale_temporaries(*os.path.split(os.path.abspath(source)))
    try:
        with open(source, encoding="utf-8-sig") as f:
            text = f.read()
    except OSError as e:
        raise _file_error(source, f"cannot be read: {e.strerror or e}", f"{source} cannot be opened") from e
    except UnicodeDecodeError as e:
        raise _file_error(source, f"is not UTF-8 text (byte {e.start + 1}); accepted: a UTF-8 JSON file",
                          f"{source} cannot be opened") from None
    return loads_project(text, source)


def _format(value, level: int) -> str:
    """JSON of ``value`` at nesting ``level``: on one line if it fits in LINE_WIDTH, else one item a line."""
    flat = json.dumps(value, ensure_ascii=False, allow_nan=False)
    if not isinstance(value, (dict, list)) or not value or (level > 0 and len(flat) + 2 * level <= LINE_WIDTH):
        return flat
    pad = "  " * (level + 1)
    if isinstance(value, dict):
        items = [f"{pad}{json.dumps(str(k), ensure_ascii=False)}: {_format(v, level + 1)}" for k, v in value.items()]
        return "{\n" + ",\n".join(items) + "\n" + "  " * level + "}"
    return "[\n" + ",\n".join(pad + _format(v, level + 1) for v in value) + "\n" + "  " * level + "]"


def dumps_project(project: Project) -> str:
    """The document as indented JSON text, top-level keys in KEY_ORDER, rows and their fields in the
    document's order (the same document always gives the same text).

    Raises ProjectError if it holds what JSON cannot (NaN, infinities, non-JSON objects).
    """
    data = project.data
    ordered = {k: data[k] for k in KEY_ORDER if k in data}
    ordered.update((k, v) for k, v in data.items() if k not in ordered)
    try:
        return _format(ordered, 0) + "\n"
    except (TypeError, ValueError) as e:
        raise ProjectError([Problem("project", None, None, f"cannot be written as JSON: {e}; accepted: "
                                                           f"finite numbers, strings, true/false, null, lists, "
                                                           f"objects")], title="the project cannot be saved") from e


@contextmanager
def atomic_path(path) -> Iterator[str]:
    """The path of a new, empty temporary file next to ``path`` (".<name>.<pid>-<8 hex>.tmp", created
    with mode 0o666 less the umask, as ``open`` creates a file) for the block to write; when the
    block ends normally the file is flushed to disk, renamed over ``path`` and the directory entry
    flushed too where the platform allows, so ``path`` is either the old file or the whole new one
    (a power cut included). On any failure the temporary file is removed and ``path`` is
    untouched; the exception propagates."""
    directory, name = os.path.split(os.path.abspath(os.fspath(path)))
    _remove_stale_temporaries(directory, name)
    temporary = os.path.join(directory, f".{name}.{os.getpid()}-{uuid.uuid4().hex[:8]}.tmp")
    os.close(os.open(temporary, os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_BINARY", 0), 0o666))
    try:
        yield temporary
        with open(temporary, "rb+") as f:
            os.fsync(f.fileno())
        os.replace(temporary, path)
    except BaseException:
        try:
            os.remove(temporary)
        except OSError:
            pass
        raise
    _sync_directory(directory)


#: A temporary file of :func:`atomic_path` older than this (s) is debris of a save that was killed
#: (no save of ours takes an hour), whatever process wrote it.
STALE_TEMPORARY_S = 3600.0


def _process_gone(pid: int) -> bool:
    """True when no process ``pid`` runs (POSIX: signal 0 probes without sending anything). On
    Windows there is no harmless probe (``os.kill`` terminates), so a process is never known gone
    there and only the age rule applies."""
    if os.name != "posix" or pid == os.getpid():
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return True
    except OSError:  # alive but not ours (PermissionError), or cannot tell
        return False
    return False


def _remove_stale_temporaries(directory: str, name: str) -> None:
    """Remove the temporaries of ``name`` in ``directory`` that no save is writing: those of a
    process that is gone (".<name>.<pid>-<8 hex>.tmp", the pid no longer running) and any older
    than STALE_TEMPORARY_S (also the ".<name>.<8 hex>.tmp" of earlier versions). A temporary of
    a live process (a save still going elsewhere) is kept."""
    pattern = re.compile(r"\." + re.escape(name) + r"\.(?:(\d+)-)?[0-9a-f]{8}\.tmp")
    try:
        entries = list(os.scandir(directory))
    except OSError:
        return
    now = time.time()
    for entry in entries:
        m = pattern.fullmatch(entry.name)
        try:
            if m and entry.is_file() and ((m[1] is not None and _process_gone(int(m[1])))
                                          or now - entry.stat().st_mtime > STALE_TEMPORARY_S):
                os.remove(entry.path)
        except OSError:  # gone already, or not ours to remove: leave it
            pass


def _sync_directory(directory: str) -> None:
    """Flush a directory's entries to disk (POSIX; Windows has no directory handle to sync)."""
    try:
        fd = os.open(directory, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


def write_atomically(path: str, data: bytes) -> None:
    """Write ``data`` to ``path`` through :func:`atomic_path`: ``path`` is the old file or the new one."""
    with atomic_path(path) as temporary, open(temporary, "wb") as f:
        f.write(data)


def save_project(project: Project, path) -> None:
    """Write the project to ``path`` atomically, keeping the file it replaces as ``path + ".bak"``.

    The document is not validated (an unfinished project can be saved).
    Raises ProjectError if the document cannot be written as JSON or the
    file cannot be written; the previous file is then left as it was.
    """
    text = dumps_project(project)
    target = os.fspath(path)
    try:
        if os.path.exists(target):
            with open(target, "rb") as f:
                write_atomically(target + ".bak", f.read())
        write_atomically(target, text.encode("utf-8"))
    except OSError as e:
        raise _file_error(target, f"cannot be saved: {e.strerror or e}", f"{target} cannot be saved") from e
