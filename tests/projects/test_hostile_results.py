"""Results files that are broken on purpose (issue 14 item 2): each is refused by
:func:`projects.results_io.load_results` with problems naming the dataset — before any data is
read, so a small file cannot make the reader allocate what it declares — and ``vtsi info`` /
``vtsi export`` print them and exit 2, without a traceback. Each case is one that used to crash
(MemoryError, TypeError, IndexError, KeyError, ValueError from argmin).
"""
import shutil

import h5py
import numpy as np
import pytest

from app.cli import main
from projects.compile import run_to_end
from projects.errors import ProjectError
from projects.examples import example_path
from projects.fileio import load_project
from projects.results_io import load_results, save_results
from projects.results_layout import LAYOUT


@pytest.fixture(scope="module")
def good(tmp_path_factory):
    """A real results file of the sprung-mass example."""
    path = tmp_path_factory.mktemp("good") / "good.vtsi.h5"
    project = load_project(example_path("ss-beam-sprung-mass"))
    save_results(path, *run_to_end(project), project=project)
    return path


def _replace(f, name, data=None, **dataset):
    del f[name]
    if data is None:
        f.create_dataset(name, **dataset)
    else:
        f[name] = data


def _group_instead(f, name):
    del f[name]
    f.create_group(name)


HOSTILE = {
    # /time/t declaring 10¹² values (8 TB) and storing none (a 360 KB file asked for 4.5 GB before)
    "huge declared, nothing stored": (lambda f: _replace(f, "time/t", shape=(10**12,), dtype=float, chunks=(4096,)),
                                      "/time/t: declares 8e+06 MB of values"),
    "0-d time": (lambda f: _replace(f, "time/t", np.float64(1.0)), "/time/t: has 0 dimensions"),
    "1-d joint histories": (lambda f: _replace(f, "joints/u", np.zeros(5)), "/joints/u: has 1 dimensions"),
    "4-d joint histories": (lambda f: _replace(f, "joints/u", np.zeros((2, 2, 2, 2))), "/joints/u: has 4 dimensions"),
    "numbers as joint ids": (lambda f: _replace(f, "ids/joints", np.arange(3.0)), "/ids/joints: holds numbers"),
    "no half steps of λ": (lambda f: _replace(f, "wheels/lam", np.zeros((0, f["wheels/lam"].shape[1]))),
                           "/wheels/lam: dimension 1 is 0"),
    "a wheel on a car that does not exist": (lambda f: _replace(f, "wheels/car", np.array([7])),
                                             "/wheels/car: values 7 … 7"),
    "a group where a dataset belongs": (lambda f: _group_instead(f, "modes_hz"), "/modes_hz: is a group"),
}


@pytest.mark.parametrize("case", list(HOSTILE))
def test_hostile_results_files_are_refused_naming_the_dataset(good, tmp_path, case, capsys):
    damage, expected = HOSTILE[case]
    path = tmp_path / "bad.vtsi.h5"
    shutil.copy(good, path)
    with h5py.File(path, "a") as f:
        damage(f)
    with pytest.raises(ProjectError) as err:
        load_results(path)
    messages = [p.message for p in err.value.problems]
    assert any(expected in m for m in messages), messages
    for command in (["info", str(path)], ["export", str(path), "--csv", str(tmp_path / "csv")]):
        assert main(command) == 2
        out = capsys.readouterr()
        assert expected.split(":")[0] in out.err and "Traceback" not in out.err + out.out


def test_a_hostile_stored_project_is_ignored(good, tmp_path):
    """The project text stored in a results file is read only through the project loader: text
    that is not a valid project gives no project (the results still open)."""
    path = tmp_path / "p.vtsi.h5"
    shutil.copy(good, path)
    with h5py.File(path, "a") as f:
        del f["project"]
        f.create_dataset("project", data='{"a": ' * 700 + "1" + "}" * 700, dtype=h5py.string_dtype("utf-8"))
    rf = load_results(path)
    assert rf.stored_project() is None
    assert load_results(good).stored_project() is not None


@pytest.mark.parametrize("name", [n for n in LAYOUT if LAYOUT[n][1]])
def test_every_dataset_the_loader_reads_is_checked(good, tmp_path, name):
    """Each dataset of the layout (projects.results_layout.LAYOUT), replaced by one with an extra
    dimension (or added so, when the good file has none of it), is refused naming that dataset."""
    path = tmp_path / "bad.vtsi.h5"
    shutil.copy(good, path)
    kind, dims, _ = LAYOUT[name]
    with h5py.File(path, "a") as f:
        if name in f:
            del f[name]
        shape = (2,) * (len(dims) + 1)
        dtype = {"text": h5py.string_dtype("utf-8"), "int": np.int64, "float": float}[kind]
        f.create_dataset(name, data=np.full(shape, "x").astype(object) if kind == "text" else np.zeros(shape),
                         dtype=dtype)
    with pytest.raises(ProjectError) as err:
        load_results(path)
    assert any(p.message.startswith(f"/{name}: has {len(dims) + 1} dimensions") for p in err.value.problems)
