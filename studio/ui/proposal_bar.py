"""The proposed marks of the selected motion in one line, and the buttons that take them: Accept (its
unset marks), Accept all (every motion's), Split into examples (one motion per proposed repetition),
No return (an action model's time of no return while it is the default). Each is one undoable step;
the artist's own marks stay (`studio.project.proposing`). A progress bar shows the proposer at work."""
from __future__ import annotations

import math

from PySide6.QtWidgets import QHBoxLayout, QLabel, QProgressBar, QPushButton, QSizePolicy, QWidget

from studio.project.proposing import (accept_all_command, accept_command, matching_example, no_return_command,
                                      proposed_no_return, split_command)

from .context import ProjectContext
from .proposer import ProposalService


class ProposalBar(QWidget):
    """Summary and actions for the context's current motion."""

    def __init__(self, context: ProjectContext, service: ProposalService, parent: QWidget | None = None):
        super().__init__(parent)
        self.context, self.service = context, service
        self.summary = QLabel()
        self.summary.setWordWrap(False)
        # a long summary or the progress bar coming and going never resizes the timeline above
        self.summary.setSizePolicy(QSizePolicy.Policy.Ignored, QSizePolicy.Policy.Preferred)
        self.progress = QProgressBar()
        self.progress.setFormat("proposing marks %v of %m")
        self.progress.setFixedWidth(200)
        policy = self.progress.sizePolicy()
        policy.setRetainSizeWhenHidden(True)
        self.progress.setSizePolicy(policy)
        self.accept_button = QPushButton("Accept")
        self.accept_button.setToolTip("Set this motion's unset marks to the proposed ones (one undo step)")
        self.accept_all_button = QPushButton("Accept all")
        self.accept_all_button.setToolTip("Set the unset marks of every motion to the proposed ones (one undo step)")
        self.split_button = QPushButton("Split into examples")
        self.split_button.setToolTip("One motion per proposed repetition: the same file, its own trim and marks")
        self.no_return_button = QPushButton()
        row = QHBoxLayout(self)
        row.setContentsMargins(0, 0, 0, 0)
        row.addWidget(self.summary, 1)
        for widget in (self.progress, self.accept_button, self.accept_all_button, self.split_button,
                       self.no_return_button):
            row.addWidget(widget)
        kept = self.no_return_button.sizePolicy()
        kept.setRetainSizeWhenHidden(True)
        self.no_return_button.setSizePolicy(kept)
        self.accept_button.clicked.connect(self._on_accept)
        self.accept_all_button.clicked.connect(self._on_accept_all)
        self.split_button.clicked.connect(self._on_split)
        self.no_return_button.clicked.connect(self._on_no_return)
        service.progress.connect(self._on_progress)
        service.proposed.connect(self.refresh)
        for signal in (context.motion_selected, context.project_changed, context.project_opened):
            signal.connect(self.refresh)
        self._on_progress(0, 0)
        self.refresh()

    def _model(self) -> str | None:
        """The first action model using the current motion."""
        motion_id = self.context.current_motion
        return next((m.name for m in self.context.project.action_models if motion_id in m.examples), None)

    def refresh(self, *_) -> None:
        motion_id = self.context.current_motion
        proposal = None if motion_id is None else self.service.of_motion(motion_id)
        example = None if proposal is None else matching_example(proposal, self.context.project.motion(motion_id))
        project = self.context.project
        self.accept_button.setEnabled(example is not None and accept_command(project, motion_id, proposal) is not None)
        self.split_button.setEnabled(proposal is not None and split_command(project, motion_id, proposal) is not None)
        self.accept_all_button.setEnabled(project is not None and bool(self.service.by_motion()))
        self._refresh_no_return()
        if motion_id is None:
            self.summary.setText("")
            return
        error = self.service.error_of(motion_id)
        if proposal is None:
            self.summary.setText(f"no proposal: {error}" if error else "proposing…")
            self.summary.setToolTip("")
            return
        if example is None:
            self.summary.setText(f"proposed: nothing ({proposal.kind.reason})")
            self.summary.setToolTip(proposal.kind.reason)
            return
        start, stop = example.trim.value
        yaw = math.floor(example.orientation.value + 0.5)
        self.summary.setText(f"proposed {proposal.kind.value}, {len(proposal.examples)} example(s): "
                             f"[{start}, {stop}) · key {example.key_frame.value} · {example.base_foot.value} foot "
                             f"· {yaw}°")
        lines = [f"kind ({proposal.kind.confidence:.2f}): {proposal.kind.reason}"]
        for name in ("trim", "key_frame", "base_foot", "orientation"):
            mark = getattr(example, name)
            lines.append(f"{name.replace('_', ' ')} ({mark.confidence:.2f}): {mark.reason}")
        self.summary.setToolTip("\n".join(lines))

    def _refresh_no_return(self) -> None:
        model = None if self.context.current_motion is None else self._model()
        proposed = None if model is None else proposed_no_return(self.context.project, model,
                                                                 self.service.by_motion())
        self.no_return_button.setVisible(proposed is not None)
        if proposed is None:
            return
        self.no_return_button.setText(f"No return of {model}: {proposed.value:.2f}")
        self.no_return_button.setToolTip(f"({proposed.confidence:.2f}) {proposed.reason}; taken only while the "
                                         "model's time of no return is the default 0.5")
        command = no_return_command(self.context.project, model, self.service.by_motion())
        self.no_return_button.setEnabled(command is not None)

    def _on_progress(self, done: int, total: int) -> None:
        self.progress.setVisible(total > 0 and done < total)
        self.progress.setRange(0, max(total, 1))
        self.progress.setValue(done)

    def _push(self, command) -> None:
        if command is not None:
            self.context.push(command)

    def _on_accept(self) -> None:
        motion_id = self.context.current_motion
        self._push(accept_command(self.context.project, motion_id, self.service.of_motion(motion_id)))

    def _on_accept_all(self) -> None:
        self._push(accept_all_command(self.context.project, self.service.by_motion()))

    def _on_split(self) -> None:
        motion_id = self.context.current_motion
        command = split_command(self.context.project, motion_id, self.service.of_motion(motion_id))
        if command is not None and self.context.push(command):
            self.context.select_motion(command.new_ids[0])

    def _on_no_return(self) -> None:
        model = self._model()
        self._push(no_return_command(self.context.project, model, self.service.by_motion()))
