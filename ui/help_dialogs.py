"""The Help menu's windows: the user guide and the project format (the repository's README and
docs, rendered in the app), the keyboard shortcuts of the main window, and About (versions).

Documents are read from the source tree beside the packages (``README.md``, ``docs/*.md``); an
installation without them (a wheel carries the packages only) says where to read them instead.
"""
from __future__ import annotations

import platform
from importlib import metadata
from pathlib import Path

from PySide6.QtWidgets import QDialog, QDialogButtonBox, QTextBrowser, QVBoxLayout

#: The source tree's root: the folder holding the packages, README.md and docs/.
ROOT = Path(__file__).resolve().parents[1]
#: Help menu entries that show a document: (title, path below ROOT).
DOCUMENTS = (("User guide", "README.md"), ("Project file format", "docs/project-format.md"),
             ("Solver and its verification", "docs/solver.md"))
#: Distributions whose versions About lists.
DISTRIBUTIONS = ("vtsi", "numpy", "scipy", "PySide6", "pyqtgraph", "h5py")


def document_text(relative: str) -> str:
    """The Markdown of a document of the source tree, or a note saying where it is when this
    installation does not carry it."""
    path = ROOT / relative
    try:
        return path.read_text(encoding="utf-8")
    except OSError:
        return (f"# {relative}\n\nThis installation does not include `{relative}`: it is in the source "
                "distribution of vtsi (the repository's `README.md` and `docs/`).")


def shortcuts_text(actions) -> str:
    """A Markdown table of the actions that have keyboard shortcuts: action, keys."""
    rows = {}
    for action in actions:
        keys = [k.toString() for k in action.shortcuts() if not k.isEmpty()]
        name = action.text().replace("&", "").strip()
        if keys and name:
            rows.setdefault(name, ", ".join(keys))
    lines = ["# Keyboard shortcuts", "", "| action | keys |", "|---|---|"]
    lines += [f"| {name} | {keys} |" for name, keys in sorted(rows.items())]
    return "\n".join(lines)


def about_text() -> str:
    """Markdown: what vtsi is and the versions it runs with."""
    lines = ["# vtsi", "", "Dynamic train–bridge interaction: bridge and train coupled by kinematic constraints "
             "(Sivaselvan, Tauberer & Karakaplan 2014), with the EN 1991-2 §6.4.6 dynamic assessment.", "",
             "| component | version |", "|---|---|", f"| Python | {platform.python_version()} |"]
    for name in DISTRIBUTIONS:
        try:
            version = metadata.version(name)
        except metadata.PackageNotFoundError:
            version = "not installed"
        lines.append(f"| {name} | {version} |")
    return "\n".join(lines)


class MarkdownDialog(QDialog):
    """A non-modal window showing Markdown (links to web pages open in the browser)."""

    def __init__(self, title: str, markdown: str, parent=None):
        super().__init__(parent)
        self.setWindowTitle(title)
        self.resize(900, 700)
        self.browser = QTextBrowser()
        self.browser.setOpenExternalLinks(True)
        self.browser.setMarkdown(markdown)
        buttons = QDialogButtonBox(QDialogButtonBox.Close)
        buttons.rejected.connect(self.close)
        layout = QVBoxLayout(self)
        layout.addWidget(self.browser)
        layout.addWidget(buttons)
