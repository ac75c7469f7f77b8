"""What the take panel's buttons do: record into the project's takes/ (an undoable record), replay
a take's controls, export a take's BVH (on the character's skeleton or another rig's). The recording
itself is `studio.runtime.recorder`."""
from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from PySide6.QtWidgets import QWidget

from studio.model.character import character_of
from studio.model.rig_export import retarget_take, target_rig
from studio.motion import bvh
from studio.project import commands
from studio.runtime.controls import read_controls_jsonl
from studio.runtime.recorder import TAKES, next_take_stem, take_motion
from studio.runtime.session import PerformanceSession

from .context import ProjectContext
from .export_dialog import ExportDialog
from .take_panel import TakePanel


class TakeActions:
    """Takes of the session the tab performs (`bind` it to each new session and its models)."""

    def __init__(self, context: ProjectContext, panel: TakePanel, parent: QWidget, source: Callable[[], str]) -> None:
        """source() names what drives the performance now (a device, the sliders): a take's "source"."""
        self.context, self.panel, self.parent, self.source = context, panel, parent, source
        self.session: PerformanceSession | None = None
        self.built = None
        self.replaying = False
        panel.record_toggled.connect(self._on_record_toggled)
        panel.replay_requested.connect(self.replay)
        panel.export_requested.connect(self.open_export)

    def bind(self, session: PerformanceSession | None, built=None) -> None:
        """Perform takes with `session`, saved on the character of `built` (the models it performs)."""
        self.session, self.built, self.replaying = session, built, False

    @property
    def recording(self) -> bool:
        return self.session is not None and self.session.recorder is not None

    def start(self, source: str) -> None:
        """Record the session's steps; `source` names what drives it (a device, the sliders)."""
        if self.session is None or self.context.project is None or self.context.project.folder is None:
            self.panel.set_recording(False)
            self.panel.say("Open (or save) a project first: takes go into its folder.")
            return
        self.session.start_recording(source)
        self.panel.set_recording(True)
        self.panel.say("Recording…")

    def stop(self) -> dict | None:
        """Save the take into the project's takes/ and add its record (undoable); the record."""
        recorder = self.session.stop_recording() if self.session is not None else None
        self.panel.set_recording(False)
        if recorder is None:
            return None
        if not len(recorder.take):
            self.panel.say("Nothing was recorded.")
            return None
        project = self.context.project
        record = recorder.save(project.folder, next_take_stem(project.folder / TAKES), self.built.character,
                               self.built.capture_fps)
        self.context.push(commands.add_take(project, record))
        self.panel.say(f"Saved {record['file']} ({record['frames']} frames).")
        return record

    def discard(self, reason: str) -> None:
        """Drop a recording in progress, saying why."""
        if self.recording:
            self.session.stop_recording()
            self.panel.set_recording(False)
            self.panel.say(reason)

    def replay(self, index: int) -> None:
        """Replay a take's controls from the start at real speed."""
        record = self.context.project.performance.takes[index]
        if self.session is None:
            return
        if "controls" not in record:
            self.panel.say(f"{record['file']} has no controls file to replay.")
            return
        try:
            steps = read_controls_jsonl(self.context.project.path(record["controls"]), self.built.pose.k,
                                        self.session.controller.max_phi)
        except (ValueError, OSError) as error:
            self.panel.say(str(error))
            return
        self.session.replay(steps)
        self.replaying = True
        self.panel.say(f"Replaying {record['file']}…")

    def refresh(self) -> None:
        """Say when a replay has finished."""
        if self.replaying and self.session is not None and self.session.playback is None:
            self.replaying = False
            self.panel.say("Replay finished.")

    def export(self, index: int, path: Path, fps: float, target: Path | None = None) -> None:
        """Write a take to `path` as BVH at `fps` frames per second of its real time, on the
        character's skeleton or on the `target` rig's (a BVH file, rig_export.py)."""
        record = self.context.project.performance.takes[index]
        try:
            motion = take_motion(self.context.project.folder, record, fps)
            if target is not None:
                character = self.built.character if self.built is not None and \
                    self.built.character.skeleton.same_layout(motion.skeleton) else character_of(motion)
                motion = retarget_take(motion, character, target_rig(target))
            bvh.save(motion, path)
        except (ValueError, OSError) as error:
            self.panel.say(f"Could not export {record['file']}: {error}")
            return
        onto = "" if target is None else f" on the skeleton of {target.name}"
        self.panel.say(f"Exported {record['file']} to {path}{onto} ({motion.num_frames} frames at {fps:g} fps).")

    def open_export(self, index: int) -> ExportDialog:
        """The export dialog for a take (file, frame rate: the project's capture rate by default)."""
        record = self.context.project.performance.takes[index]
        fps = self.built.capture_fps if self.built is not None else record.get("fps", 30.0)
        dialog = ExportDialog(Path(record["file"]).name, fps, self.parent)
        dialog.accepted.connect(lambda: self.export(index, dialog.path, dialog.fps, dialog.target))
        dialog.finished.connect(dialog.deleteLater)
        dialog.open()
        return dialog

    def _on_record_toggled(self, checked: bool) -> None:
        if checked:
            self.start(self.source())
        else:
            self.stop()
