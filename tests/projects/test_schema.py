"""projects.schema: the generated JSON Schema, checked by an independent validator (jsonschema).

Reference: the ``jsonschema`` package's Draft 2020-12 validator (not our code) must accept the
schema as a schema, accept every bundled example and the complete sample document, and reject
documents our validator rejects for a per-value reason (a negative modulus, an unknown field, an
unknown template, a string where a number is due, a missing required field; and, for the traffic
scenarios of schema version 3, a direction word, an other train without a speed or with an unknown
field, more than 8 other trains, a negative entry time, a speed profile by neither time nor
position or without points, an unknown ``sweep.speed_of``). The bundled double-track example is
among the examples accepted.
"""
import copy

import jsonschema
import pytest

from projects.examples import example_path, list_examples
from projects.fileio import load_project
from projects.schema import json_schema
from tests.projects.sample_documents import complete_document

VALIDATOR = jsonschema.Draft202012Validator(json_schema())


def test_the_schema_is_a_draft_2020_12_schema():
    jsonschema.Draft202012Validator.check_schema(json_schema())


@pytest.mark.parametrize("name", list_examples())
def test_bundled_examples_pass(name):
    VALIDATOR.validate(load_project(example_path(name)).data)


def test_the_complete_sample_document_passes():
    VALIDATOR.validate(complete_document())


def _with(change):
    data = copy.deepcopy(complete_document())
    change(data)
    return data


BROKEN = {
    "negative E": lambda d: d["materials"][0].update(E=-1.0),
    "unknown field": lambda d: d["joints"][0].update(colour="red"),
    "unknown template": lambda d: next(v for v in d["vehicles"] if v["template"] != "custom").update(template="x"),
    "speed as text": lambda d: d["analyses"][0].update(speed="fast"),
    "missing dt": lambda d: d["analyses"][0].pop("dt"),
    "restraint letters": lambda d: d["joints"][0].update(restraint="abc"),
    "six components": lambda d: d["springs"][0].update(k=[1.0, 2.0]),
    # traffic scenarios (schema version 3)
    "direction word": lambda d: d["analyses"][0].update(direction="north"),
    "other train without a speed": lambda d: d["analyses"][0].update(other_trains=[{"train": "pair", "track": "T"}]),
    "nine other trains": lambda d: d["analyses"][0].update(
        other_trains=[{"train": "pair", "track": "T", "speed": 10.0}] * 9),
    "other train unknown field": lambda d: d["analyses"][0].update(
        other_trains=[{"train": "pair", "track": "T", "speed": 10.0, "colour": "red"}]),
    "negative entry time": lambda d: d["analyses"][0].update(entry_time=-1.0),
    "speed profile by distance": lambda d: d.update(speed_profiles=[{"id": "p", "by": "distance",
                                                                     "points": [[0.0, 1.0]]}]),
    "speed profile without points": lambda d: d.update(speed_profiles=[{"id": "p", "by": "time", "points": []}]),
    "sweep speed_of": lambda d: d["analyses"][0].update(sweep={"speeds": [10.0], "speed_of": "every"}),
}


@pytest.mark.parametrize("name", BROKEN)
def test_broken_documents_fail(name):
    from projects.document import Project
    from projects.validation import validate

    data = _with(BROKEN[name])
    assert validate(Project(data)), name  # our validator rejects it …
    with pytest.raises(jsonschema.ValidationError):  # … and so does the schema
        VALIDATOR.validate(data)
