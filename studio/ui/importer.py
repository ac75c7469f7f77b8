"""Importing motion files from the GUI (file dialog or drops): a progress dialog for many or long
files, one undoable step for what fits, one error dialog naming every refused file and why."""
from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from PySide6.QtCore import Qt
from PySide6.QtWidgets import QApplication, QMessageBox, QProgressDialog, QWidget

from studio.project.importing import ImportResult, import_command, import_motions

from .context import ProjectContext

PROGRESS_FILES = 2
"""Show a progress dialog from this many files on ..."""
PROGRESS_BYTES = 2_000_000
"""... or when the files are this large together."""
BVH_FILTER = "BVH motion files (*.bvh *.BVH);;All files (*)"


def _total_bytes(paths: Sequence[Path]) -> int:
    return sum(p.stat().st_size for p in paths if p.is_file())


def import_files(context: ProjectContext, paths: Sequence[str | Path], parent: QWidget | None,
                 copy: bool = False) -> ImportResult:
    """Check and import ``paths`` into the open project; selects the first imported motion."""
    paths = [Path(p) for p in paths]
    dialog = None
    if len(paths) >= PROGRESS_FILES or _total_bytes(paths) >= PROGRESS_BYTES:
        dialog = QProgressDialog("Importing motions…", "Cancel", 0, len(paths), parent)
        dialog.setWindowTitle("Import motions")
        dialog.setWindowModality(Qt.WindowModality.WindowModal)
        dialog.setMinimumDuration(0)

    def progress(i: int, path: Path) -> bool:
        dialog.setValue(i)
        dialog.setLabelText(f"Reading {path.name} ({i + 1} of {len(paths)})")
        QApplication.processEvents()
        return not dialog.wasCanceled()

    result = import_motions(context.project, paths, copy, progress if dialog else None)
    if dialog is not None:
        dialog.setValue(len(paths))
        dialog.close()
    if result.clips and context.push(import_command(context.project, result.clips)):
        context.select_motion(result.clips[0].id)
    done = f"Imported {len(result.clips)} of {len(paths)} motion file(s)"
    notes = [f"{len(result.errors)} refused"] * bool(result.errors) + result.warnings
    context.message.emit(done + (": " + "; ".join(notes) if notes else ""))
    if result.errors:
        listing = "\n\n".join(f"{path}\n    {reason}" for path, reason in result.errors)
        QMessageBox.critical(parent, "Motions not imported",
                             f"{len(result.errors)} file(s) could not be imported:\n\n{listing}")
    return result
