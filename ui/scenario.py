"""The trains of an analysis as the project format gives them (Qt-free).

An analysis row describes its first train with its own fields (``train``, ``track``, ``start``,
``speed``, ``direction`` …) and any further ones as objects of its ``other_trains`` with the same
fields (docs/project-format.md, schema v3); the solver numbers them in that order
(:meth:`solver.analysis.Analysis.runs`, results' ``train_names`` and ``wheel_train``).
"""
from __future__ import annotations

__all__ = ["DIRECTION_SIGNS", "analysis_trains"]

#: The project's directions of travel (the default first) → the solver's signs
#: (:data:`solver.scenario.DIRECTIONS`: +1 along the track's s, −1 against it).
DIRECTION_SIGNS = {"forward": 1, "backward": -1}


def analysis_trains(row: dict) -> list[dict]:
    """The trains of analysis ``row``, in the solver's order: the row itself, then each object of its
    ``other_trains`` (anything else in that list is left out: the validator reports it)."""
    others = row.get("other_trains")
    return [row, *(t for t in others if isinstance(t, dict))] if isinstance(others, list) else [row]
