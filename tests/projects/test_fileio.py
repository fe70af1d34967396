"""projects.fileio: JSON round trip, clear load errors, schema migrations, atomic save with a backup."""
import copy
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

import projects
from projects import document, fileio
from projects.document import Project
from projects.errors import ProjectError
from projects.fileio import dumps_project, load_project, loads_project, migrate, save_project
from tests.projects.sample_documents import complete_document

EXAMPLES = sorted((Path(projects.__file__).parent / "examples").glob("*.vtsi.json"))


def load_error(text: str) -> ProjectError:
    with pytest.raises(ProjectError) as e:
        loads_project(text, source="bridge.vtsi.json")
    return e.value


def test_round_trip_is_identical(tmp_path):
    project = Project(complete_document())
    text = dumps_project(project)
    again = loads_project(text)
    assert again.data == project.data and dumps_project(again) == text
    save_project(project, tmp_path / "p.vtsi.json")
    assert (tmp_path / "p.vtsi.json").read_text("utf-8") == text
    assert load_project(tmp_path / "p.vtsi.json").data == project.data


def test_saved_text_is_indented_in_contract_order():
    data = complete_document()
    shuffled = Project(dict(reversed(list(data.items()))))
    text = dumps_project(shuffled)
    assert text == dumps_project(Project(data))
    keys = list(json.loads(text))
    assert keys == ["format", "schema_version", *document.SETTINGS, *document.TABLES]
    assert '\n  "joints": [\n    {"id": "J0", "x": 0.0, "y": 0.0, "z": 0.0, "restraint": "xyzX"},\n' in text


@pytest.mark.parametrize("path", EXAMPLES or [None], ids=[p.name for p in EXAMPLES] or ["no examples yet"])
def test_examples_round_trip(path, tmp_path):
    if path is None:
        pytest.skip("projects/examples/ has no *.vtsi.json yet")
    project = load_project(path)
    save_project(project, tmp_path / path.name)
    assert load_project(tmp_path / path.name).data == project.data


def test_a_missing_table_is_an_empty_one():
    project = loads_project('{"format": "vtsi-project", "schema_version": 1}')
    assert project.data == Project.new().data


def test_json_syntax_errors_give_line_and_column():
    error = load_error('{"format": "vtsi-project",\n  "schema_version": 1,,\n}')
    [p] = error.problems
    assert (p.entity, p.id) == ("file", "bridge.vtsi.json")
    assert "not valid JSON" in p.message and "line 2, column 23" in p.message
    assert str(error).startswith("bridge.vtsi.json cannot be opened (1 problem):")


@pytest.mark.parametrize("text, found", [("[1, 2]", "a list"), ('"vtsi"', "a string"), ("null", "null"),
                                         ("3", "a number")])
def test_a_file_that_is_not_an_object(text, found):
    [p] = load_error(text).problems
    assert p.message.startswith(f"the file holds {found}; accepted: a JSON object")


def test_code_is_never_executed():
    assert "not valid JSON" in load_error("__import__('os').system('echo hi')").problems[0].message
    assert "not valid JSON" in load_error("{'format': 'vtsi-project'}").problems[0].message


def test_an_invalid_project_lists_every_problem():
    data = complete_document()
    data["materials"][0]["E"] = float("nan")
    data["members"][1]["section"] = "box2"
    error = load_error(json.dumps(data))  # json writes NaN; validation, not the parser, reports it
    assert [str(p) for p in error.problems] == [
        "material 'C50': E: NaN is not accepted; accepted: a finite number > 0 N/m²",
        "member 'M2': section: 'box2' does not exist (sections: 'box')"]


def test_unreadable_files(tmp_path):
    with pytest.raises(ProjectError, match="cannot be read"):
        load_project(tmp_path / "missing.vtsi.json")
    (tmp_path / "latin1.vtsi.json").write_bytes(b'{"name": "Br\xfccke"}')
    with pytest.raises(ProjectError, match="is not UTF-8 text"):
        load_project(tmp_path / "latin1.vtsi.json")
    (tmp_path / "bom.vtsi.json").write_bytes(b"\xef\xbb\xbf" + dumps_project(Project.new("b")).encode())
    assert load_project(tmp_path / "bom.vtsi.json").data["name"] == "b"


# ---- migrations -------------------------------------------------------------------------------

def rename_rho(data: dict) -> dict:
    """A synthetic v1 → v2 migration: materials' "rho" became "density"."""
    for row in data.get("materials", []):
        if isinstance(row, dict) and "rho" in row:
            row["density"] = row.pop("rho")
    return data


@pytest.fixture
def version_2(monkeypatch):
    """Pretend this program writes schema version 2 and v1 files need ``rename_rho``."""
    monkeypatch.setattr(document, "SCHEMA_VERSION", 2)
    monkeypatch.setattr(fileio, "MIGRATIONS", {1: rename_rho})


def v1_text() -> str:
    return json.dumps({"format": "vtsi-project", "schema_version": 1,
                       "materials": [{"id": "steel", "E": 2.1e11, "rho": 7850.0}]})


def test_an_older_file_is_migrated(version_2):
    project = loads_project(v1_text())
    assert project.data["schema_version"] == 2
    assert project.data["materials"] == [{"id": "steel", "E": 2.1e11, "density": 7850.0}]
    assert json.loads(dumps_project(project))["schema_version"] == 2


def test_migrate_copies_and_chains_in_order(monkeypatch):
    monkeypatch.setattr(document, "SCHEMA_VERSION", 3)
    monkeypatch.setattr(fileio, "MIGRATIONS", {2: lambda d: d | {"name": d["name"] + " v3"},
                                               1: lambda d: d | {"name": d["name"] + " v2"}})
    original = {"format": "vtsi-project", "schema_version": 1, "name": "v1", "joints": []}
    upgraded = migrate(original)
    assert upgraded == {"format": "vtsi-project", "schema_version": 3, "name": "v1 v2 v3", "joints": []}
    assert original == {"format": "vtsi-project", "schema_version": 1, "name": "v1", "joints": []}
    assert migrate({"schema_version": "1"}) == {"schema_version": "1"}  # not a version: left to validation


def test_a_newer_file_is_refused():
    version = document.SCHEMA_VERSION
    text = dumps_project(Project.new()).replace(f'"schema_version": {version}', f'"schema_version": {version + 1}')
    [p] = load_error(text).problems
    assert (p.entity, p.field) == ("project", "schema_version")
    assert "written by a newer version of the program" in p.message and "update the program" in p.message


def test_an_older_file_without_a_migration_is_refused(monkeypatch):
    monkeypatch.setattr(document, "SCHEMA_VERSION", 2)
    monkeypatch.setattr(fileio, "MIGRATIONS", {})
    [p] = load_error(v1_text()).problems
    assert "no migration from schema version 1 to 2" in p.message


# ---- saving -----------------------------------------------------------------------------------

def old_file(tmp_path) -> Path:
    path = tmp_path / "bridge.vtsi.json"
    save_project(Project.new("old"), path)
    return path


def test_save_keeps_the_previous_file_as_bak(tmp_path):
    path = old_file(tmp_path)
    old = path.read_text("utf-8")
    save_project(Project.new("new"), path)
    assert Path(f"{path}.bak").read_text("utf-8") == old
    assert load_project(path).data["name"] == "new"
    save_project(Project.new("newer"), path)
    assert load_project(f"{path}.bak").data["name"] == "new"
    assert sorted(os.listdir(tmp_path)) == ["bridge.vtsi.json", "bridge.vtsi.json.bak"]


def test_an_invalid_project_can_be_saved(tmp_path):
    project = Project.new()
    project.data["members"].append({"id": "M1", "i": "nowhere", "section": 3})
    save_project(project, tmp_path / "wip.vtsi.json")
    assert json.loads((tmp_path / "wip.vtsi.json").read_text("utf-8"))["members"] == project.data["members"]


@pytest.mark.parametrize("fail", ["replace", "fsync"])
def test_a_failed_save_leaves_the_old_file_and_no_temporary(tmp_path, monkeypatch, fail):
    path = old_file(tmp_path)
    old = path.read_bytes()
    real_replace = os.replace

    def replace(src, dst):
        if os.fspath(dst) == os.fspath(path):
            raise OSError(28, "No space left on device")
        real_replace(src, dst)

    def fsync(fd):
        raise RuntimeError("power cut")

    monkeypatch.setattr(os, fail, replace if fail == "replace" else fsync)
    with pytest.raises(ProjectError if fail == "replace" else RuntimeError) as e:
        save_project(Project.new("new"), path)
    if fail == "replace":
        assert str(e.value.problems[0]) == f"file '{path}': cannot be saved: No space left on device"
    assert path.read_bytes() == old
    assert not [n for n in os.listdir(tmp_path) if n.endswith(".tmp")]


def test_what_json_cannot_hold_is_not_saved(tmp_path):
    path = old_file(tmp_path)
    old = path.read_bytes()
    project = Project.new()
    project.data["materials"].append({"id": "s", "E": float("inf")})
    with pytest.raises(ProjectError, match="cannot be written as JSON"):
        save_project(project, path)
    assert path.read_bytes() == old


def test_importing_projects_does_not_import_qt():
    code = ("import sys, projects, projects.document, projects.errors, projects.validation, projects.fileio; "
            "assert 'PySide6' not in sys.modules, 'PySide6 imported'")
    subprocess.run([sys.executable, "-c", code], check=True, cwd=Path(projects.__file__).parents[1])


def test_a_version_1_file_loads_and_saves_as_the_current_version_with_the_same_content(tmp_path):
    """Versions 2 and 3 only add optional content (the ``assessment`` object; traffic scenarios,
    tests/projects/test_scenario_format.py): a v1 file (the complete sample written as v1) loads
    unchanged but for its version, and saves as the current version — the same document plus the
    version."""
    v1 = complete_document() | {"schema_version": 1}
    (tmp_path / "old.vtsi.json").write_text(json.dumps(v1), encoding="utf-8")
    project = load_project(tmp_path / "old.vtsi.json")
    assert document.SCHEMA_VERSION == 3 and project.data["schema_version"] == 3
    assert "assessment" not in project.data
    assert {k: v for k, v in project.data.items() if k != "schema_version"} == \
        {k: v for k, v in Project(complete_document()).data.items() if k != "schema_version"}
    save_project(project, tmp_path / "new.vtsi.json")
    saved = json.loads((tmp_path / "new.vtsi.json").read_text("utf-8"))
    assert saved == Project(copy.deepcopy(v1)).data | {"schema_version": 3}
