"""Start the GUI: QApplication, settings, the main window, and the headless screenshot mode.

``VTSI_CONFIG_DIR`` (environment) puts the settings (an INI file) and the
autosave recovery files in that directory instead of the user's profile —
used by tests and by CI, so they never touch a real user's settings.
"""
from __future__ import annotations

import gc
import os
import sys
from pathlib import Path


def settings_and_recovery():
    """(QSettings, recovery directory) of the application: an INI file ``vtsi.ini`` and the
    directory ``recovery`` in ``VTSI_CONFIG_DIR`` when that environment variable is set (created
    if missing), else the platform's settings store and ``recovery`` in the user's application
    data directory (both named after the QApplication's organisation and application names)."""
    from PySide6.QtCore import QSettings, QStandardPaths

    config = os.environ.get("VTSI_CONFIG_DIR")
    if config:
        Path(config).mkdir(parents=True, exist_ok=True)
        return QSettings(str(Path(config) / "vtsi.ini"), QSettings.IniFormat), Path(config) / "recovery"
    data = QStandardPaths.writableLocation(QStandardPaths.AppDataLocation)
    return QSettings(), Path(data) / "recovery"


def run_gui(project: Path | None = None, screenshot: str | None = None, run: bool = False,
            size: tuple[int, int] = (1500, 950)) -> int:
    """Open the main window on the project file ``project`` (None: an empty project); with
    ``screenshot`` render it to a PNG and exit
    (after running the first analysis if ``run``). Returns the exit code."""
    from PySide6.QtWidgets import QApplication

    app = QApplication.instance() or QApplication(sys.argv[:1])
    app.setOrganizationName("vtsi")
    app.setApplicationName("VTSI")
    from ui.gui_gc import collect_on_gui_thread
    from ui.main_window import MainWindow

    collect_on_gui_thread()

    settings, recovery = settings_and_recovery()
    window = MainWindow(settings, recovery)
    gc.freeze()  # start-up objects live all session: keep them out of full collections (~0.1 s pauses)
    path = Path(project) if project else None
    if path is None and not screenshot:
        window.offer_untitled_recovery()
    if path is not None and not window.open_path(path, ask_first=False):
        print(window.status_text.toolTip() or f"error: cannot open {path}", file=sys.stderr)
        if screenshot:
            window.deleteLater()
            return 2
    if screenshot:
        window.resize(*size)
        window.show()
        app.processEvents()
        ok = True
        if run:
            ok = window.run.run_blocking(timeout_s=600)
            window.centre.setCurrentWidget(window.results_view)
        app.processEvents()
        window.screenshot(screenshot)
        window.close_discarding()  # a scripted session: nothing to ask on this exit
        window.deleteLater()
        app.processEvents()
        print(f"wrote {screenshot}")
        return 0 if ok else 1
    window.show()
    return app.exec()
