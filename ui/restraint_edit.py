"""Restraints edited with one check box per component instead of typing letters.

A joint's ``restraint`` is a string of the fixed components' letters (docs/project-format.md:
x, y, z translations; X, Y, Z rotations about the global axes, e.g. "xyzX" a pin holding torsion).
:class:`RestraintDelegate` edits such a cell of a spreadsheet with six check boxes, each with its
meaning as a tooltip; the text it stores is the letters in the order xyzXYZ (typing and pasting
letters still work: the cell's own text is what the project keeps).
"""
from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtWidgets import QCheckBox, QHBoxLayout, QStyledItemDelegate, QWidget

#: The components, in the order the stored text lists them, with what each letter fixes.
COMPONENTS = (("x", "translation along global x"), ("y", "translation along global y"),
              ("z", "translation along global z (vertical)"), ("X", "rotation about global x"),
              ("Y", "rotation about global y"), ("Z", "rotation about global z"))
#: Spreadsheet column keys that hold a restraint.
RESTRAINT_KEYS = ("restraint",)


class RestraintBoxes(QWidget):
    """Six check boxes x y z X Y Z; ``letters()`` / ``set_letters(text)``."""

    def __init__(self, parent=None):
        super().__init__(parent)
        self.setAutoFillBackground(True)
        layout = QHBoxLayout(self)
        layout.setContentsMargins(2, 0, 2, 0)
        layout.setSpacing(4)
        self.boxes = {}
        for letter, meaning in COMPONENTS:
            box = QCheckBox(letter)
            box.setToolTip(f"{letter}: {meaning} fixed")
            layout.addWidget(box)
            self.boxes[letter] = box

    def set_letters(self, text: str) -> None:
        for letter, box in self.boxes.items():
            box.setChecked(letter in (text or ""))

    def letters(self) -> str:
        return "".join(letter for letter, box in self.boxes.items() if box.isChecked())


class RestraintDelegate(QStyledItemDelegate):
    """Edits a restraint cell with :class:`RestraintBoxes` (wider than the cell when it needs to be)."""

    def createEditor(self, parent, option, index):  # noqa: N802 - Qt
        return RestraintBoxes(parent)

    def setEditorData(self, editor, index):  # noqa: N802 - Qt
        editor.set_letters(index.data(Qt.EditRole) or "")

    def setModelData(self, editor, model, index):  # noqa: N802 - Qt
        model.setData(index, editor.letters(), Qt.EditRole)

    def updateEditorGeometry(self, editor, option, index):  # noqa: N802 - Qt
        rect = option.rect
        rect.setWidth(max(rect.width(), editor.sizeHint().width()))
        editor.setGeometry(rect)
