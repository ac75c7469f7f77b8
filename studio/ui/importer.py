"""Importing motion files from the GUI (file dialog or drops): a progress dialog for many or long
files; files of another skeleton go through the import dialog (their joint mapping, what is left
out, roles the artist can fix); one undoable step for what fits, one error dialog naming every
unreadable file and why."""
from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from PySide6.QtCore import Qt
from PySide6.QtWidgets import QApplication, QMessageBox, QProgressDialog, QWidget

from studio.project.importing import (
    FileCheck,
    ImportResult,
    copy_into,
    import_command,
    import_motions,
    relative_path,
    unique_id,
)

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
    """Check ``paths`` against the open project; import what fits at once, or, when a file is of
    another skeleton, once the import dialog (left open, a child of ``parent``) is accepted. Selects
    the first imported motion; ``copy`` copies the imported files into the project's motions/."""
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

    result = import_motions(context.project, paths, False, progress if dialog else None)
    if dialog is not None:
        dialog.setValue(len(paths))
        dialog.close()
    unreadable = [(c.path, c.reason) for c in result.checks if c.clip is None and not c.joints]
    if unreadable:
        listing = "\n\n".join(f"{path}\n    {reason}" for path, reason in unreadable)
        QMessageBox.critical(parent, "Motions not imported",
                             f"{len(unreadable)} file(s) could not be imported:\n\n{listing}")
    readable = [c for c in result.checks if c.joints or c.clip is not None]
    if any(c.clip is None or (c.fit is not None and c.fit.mapping is not None) for c in readable):
        from .import_dialog import ImportDialog

        choice = ImportDialog(context, readable, parent)
        choice.accepted.connect(lambda: _commit(context, choice.accepted_checks(), copy, len(paths), result.warnings,
                                                parent))
        choice.finished.connect(choice.deleteLater)
        choice.open()
        return result
    _commit(context, readable, copy, len(paths), result.warnings, parent)
    return result


def _commit(context: ProjectContext, checks: Sequence[FileCheck], copy: bool, asked: int, warnings: list[str],
            parent: QWidget | None) -> None:
    """Add the clips of the accepted checks as one undoable step (copied into motions/ if ``copy``)."""
    project, clips = context.project, []
    taken = [clip.id for clip in project.motions]
    errors = []
    for check in checks:
        if check.clip is None:
            continue
        clip = check.clip
        try:
            if copy:
                clip.path = relative_path(project.folder, copy_into(project.folder, Path(check.path)))
        except OSError as error:
            errors.append((check.path, f"cannot copy: {error.strerror or error}"))
            continue
        clip.id = unique_id(Path(check.path).stem, taken)
        taken.append(clip.id)
        clips.append(clip)
    if clips and context.push(import_command(project, clips)):
        context.select_motion(clips[0].id)
    refused = asked - len(clips)
    notes = [f"{refused} refused"] * bool(refused) + warnings
    context.message.emit(f"Imported {len(clips)} of {asked} motion file(s)" + (": " + "; ".join(notes) if notes else ""))
    if errors:
        listing = "\n\n".join(f"{path}\n    {reason}" for path, reason in errors)
        QMessageBox.critical(parent, "Motions not imported", f"{len(errors)} file(s) could not be copied:\n\n{listing}")
