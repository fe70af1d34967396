"""The project tree (ui.project_tree): small tables open, large ones (a mesh's joints and members)
collapsed when a document is shown; the user's choice kept through edits; nothing of the last
document's selection after New or Open."""
from __future__ import annotations

from projects.commands import SetCell
from projects.document import Project
from ui.project_tree import EXPAND_ROWS, ProjectTree


def _table(tree: ProjectTree, title: str):
    """The top-level item of the table whose label starts with ``title`` ("Joints")."""
    items = [tree.topLevelItem(k) for k in range(tree.topLevelItemCount())]
    return next(item for item in items if item.text(0).startswith(title + " ("))


def test_large_tables_collapsed_small_ones_expanded(qtbot, controller_for):
    """paper-two-span: 301 joints and 300 members collapsed; its one train, track and analysis open."""
    controller = controller_for("paper-two-span")
    tree = ProjectTree(controller)
    qtbot.addWidget(tree)
    joints, members = _table(tree, "Joints"), _table(tree, "Members")
    assert joints.childCount() > EXPAND_ROWS and not joints.isExpanded()
    assert members.childCount() > EXPAND_ROWS and not members.isExpanded()
    for title in ("Trains", "Tracks", "Analyses"):
        item = _table(tree, title)
        assert 0 < item.childCount() <= EXPAND_ROWS and item.isExpanded(), title


def test_the_users_expansion_survives_edits_and_a_new_document_starts_afresh(qtbot, controller_for):
    controller = controller_for("paper-two-span")
    tree = ProjectTree(controller)
    qtbot.addWidget(tree)
    joints = _table(tree, "Joints")
    joints.setExpanded(True)
    assert controller.push(SetCell("joints", "J0", "id", "J0a"))  # an edit that renames a child
    assert _table(tree, "Joints").isExpanded()
    tree.setCurrentItem(joints.child(3))
    controller.select("joints", ["J3"])
    assert tree.selectedItems()

    controller.replace(Project.new())
    assert not tree.selectedItems()
    assert all(tree.topLevelItem(k).isExpanded() for k in range(tree.topLevelItemCount() - 1))  # all empty
    controller.replace(controller_for("ss-beam-sprung-mass").project)
    assert not _table(tree, "Joints").isExpanded() and _table(tree, "Trains").isExpanded()
    assert _table(tree, "Trains").child(0).text(0) == "one sprung mass"
