"""Project files that are broken on purpose (issue 14 item 1): each fails with a ProjectError naming
the file and the place — never another exception — and the CLI prints it on any terminal.

The mutants are seeded (reproducible): every bundled example, mutated at random places by the
kinds of damage a hand edit, a bad merge or a hostile file does — a value replaced by another
type, a huge or non-finite number, a lone surrogate, deep nesting, a key removed, a list item
duplicated.
"""
import io
import json
import os
import random
import sys

import pytest

from app.cli import main
from projects.errors import ProjectError
from projects.document import Project, empty_document
from projects.examples import example_path, list_examples
from projects.fileio import MAX_DEPTH, load_project, loads_project, save_project
from projects.validation import check

REPLACEMENTS = (None, True, -1, 0, 1e308, -1e308, float("nan"), float("inf"), "", "x" * 200, "\udc80", [], {},
                [[[[]]]], {"a": {"b": {"c": {}}}}, 2**70, [None] * 3, {"id": "\ud800"})


def _paths(data, path=()):
    """Every (path, value) inside the document."""
    yield path, data
    items = data.items() if isinstance(data, dict) else enumerate(data) if isinstance(data, list) else ()
    for k, v in items:
        yield from _paths(v, path + (k,))


def _mutate(data, rng: random.Random):
    data = json.loads(json.dumps(data))
    for _ in range(rng.randint(1, 3)):
        paths = [p for p, _ in _paths(data) if p]
        path = rng.choice(paths)
        parent = data
        for k in path[:-1]:
            parent = parent[k]
        op = rng.random()
        if op < 0.15 and isinstance(parent, dict):
            del parent[path[-1]]
        elif op < 0.25 and isinstance(parent, list):
            parent.insert(path[-1], json.loads(json.dumps(parent[path[-1]])))
        elif op < 0.30:
            nested = 1
            for _ in range(MAX_DEPTH + 5):
                nested = {"a": nested}
            parent[path[-1]] = nested
        else:
            parent[path[-1]] = json.loads(json.dumps(rng.choice(REPLACEMENTS)))
    return data


@pytest.mark.parametrize("name", list_examples())
def test_mutated_examples_fail_only_with_project_errors(name):
    """150 seeded mutants of each bundled example: loading and checking each gives a Project or a
    ProjectError whose every problem has a message — nothing else is raised."""
    base = json.loads(open(example_path(name), encoding="utf-8").read())
    rng = random.Random(name)
    failed = 0
    for _ in range(150):
        text = json.dumps(_mutate(base, rng), allow_nan=True)
        try:
            project = loads_project(text, "mutant.vtsi.json")
            check(project)
        except ProjectError as e:
            failed += 1
            assert e.problems and all(p.message for p in e.problems)
    assert failed > 75  # the mutations really break files


def test_the_three_crashes_found_by_mutation_are_file_problems():
    """A lone surrogate in a string, 700 levels of nesting, and a 5 000-digit integer: each is one
    problem on the file, naming where (issue 14: they raised UnicodeEncodeError, RecursionError
    and ValueError)."""
    cases = {
        '{"format": "vtsi-project", "schema_version": 2, "joints": [{"id": "\\ud800"}]}': "/joints/0/id",
        '{"a": ' * 700 + "1" + "}" * 700: f"nested more than {MAX_DEPTH} levels",
        '{"format": "vtsi-project",\n "x": ' + "9" * 5000 + "}": "line 2, column 7: a number of 5000 digits",
    }
    for text, expected in cases.items():
        with pytest.raises(ProjectError) as err:
            loads_project(text, "bad.vtsi.json")
        (problem,) = err.value.problems
        assert expected in problem.message


def test_validate_prints_a_lone_surrogate_on_a_strict_terminal(tmp_path, monkeypatch):
    """`vtsi validate` of a file with a lone surrogate, on a strict ASCII stdout (as a terminal
    whose encoding cannot show it): the problem is printed escaped (\\udc80), exit code 2."""
    path = tmp_path / "s.vtsi.json"
    path.write_text('{"format": "vtsi-project", "schema_version": 2, "joints": [{"id": "\\udc80J1"}]}',
                    encoding="utf-8")
    out = io.TextIOWrapper(io.BytesIO(), encoding="ascii", errors="strict")
    monkeypatch.setattr(sys, "stdout", out)
    monkeypatch.setattr(sys, "stderr", out)
    assert main(["validate", str(path)]) == 2
    out.flush()
    text = out.buffer.getvalue().decode("ascii")
    assert "\\udc80J1" in text and "lone surrogate" in text


def test_a_save_removes_stale_temporaries_of_killed_saves(tmp_path):
    """Debris of killed saves (issue 14 item 4): the next save or open of the same file removes its
    temporaries written by a process that is gone (the pid in the name) and any older than
    STALE_TEMPORARY_S; a fresh temporary of a live process (a save still going) and other files'
    temporaries are kept."""
    import subprocess
    import sys

    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    target = tmp_path / "b.vtsi.json"
    names = {"killed": f".b.vtsi.json.{dead.pid}-0123abcd.tmp", "live": f".b.vtsi.json.{os.getppid()}-89abcdef.tmp",
             "old": ".b.vtsi.json.fedcba98.tmp", "other": f".c.vtsi.json.{dead.pid}-0123abcd.tmp"}
    paths = {k: tmp_path / n for k, n in names.items()}
    for p in paths.values():
        p.write_text("partial")
    past = 0.0  # the epoch: older than STALE_TEMPORARY_S whatever the clock says
    os.utime(paths["old"], (past, past))
    save_project(Project(empty_document()), target)
    gone = {k for k, p in paths.items() if not p.exists()}
    expected = {"killed", "old"} if os.name == "posix" else {"old"}
    assert gone == expected
    assert json.loads(target.read_text())["format"]
    os.utime(paths["live"], (past, past))  # once stale by age, the next open removes it too
    load_project(target)
    assert not paths["live"].exists() and paths["other"].exists()
