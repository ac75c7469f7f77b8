"""The proposed marks of the selected motion in one line, and buttons for the actions that take them
(`ProposalActions`: Accept, Accept all, Split into examples, the model's No return; also in the Edit
menu and the motion list's context menu). A progress bar shows the proposer at work."""
from __future__ import annotations

import math

from PySide6.QtGui import QAction
from PySide6.QtWidgets import QHBoxLayout, QLabel, QProgressBar, QPushButton, QSizePolicy, QWidget

from studio.project.proposing import LOW_CONFIDENCE, matching_example

from .context import ProjectContext
from .proposal_actions import ProposalActions
from .proposer import ProposalService


def _button(text: str, action: QAction) -> QPushButton:
    """A button that triggers ``action`` and follows its enabled state and tooltip."""
    button = QPushButton(text)
    button.clicked.connect(action.trigger)

    def follow():
        button.setEnabled(action.isEnabled())
        shortcut = action.shortcut().toString()
        button.setToolTip(action.toolTip() + (f" ({shortcut})" if shortcut else ""))
    action.changed.connect(follow)
    follow()
    return button


class ProposalBar(QWidget):
    """Summary and actions for the context's current motion."""

    def __init__(self, context: ProjectContext, service: ProposalService, actions: ProposalActions,
                 parent: QWidget | None = None):
        super().__init__(parent)
        self.context, self.service, self.actions = context, service, actions
        self.summary = QLabel()
        self.summary.setWordWrap(True)  # a long reason wraps onto a second line; the tooltip has it all
        # two lines always: a long summary or the progress bar coming and going never resizes the timeline
        self.summary.setSizePolicy(QSizePolicy.Policy.Ignored, QSizePolicy.Policy.Fixed)
        self.summary.setFixedHeight(2 * self.summary.fontMetrics().lineSpacing() + 2)
        self.progress = QProgressBar()
        self.progress.setFormat("proposing marks %v of %m")
        self.progress.setFixedWidth(200)
        policy = self.progress.sizePolicy()
        policy.setRetainSizeWhenHidden(True)
        self.progress.setSizePolicy(policy)
        self.accept_button = _button("Accept", actions.accept)
        self.accept_all_button = _button("Accept all", actions.accept_all)
        self.split_button = _button("Split into examples", actions.split)
        self.no_return_button = _button("", actions.no_return)
        row = QHBoxLayout(self)
        row.setContentsMargins(0, 0, 0, 0)
        row.addWidget(self.summary, 1)
        for widget in (self.progress, self.accept_button, self.accept_all_button, self.split_button,
                       self.no_return_button):
            row.addWidget(widget)
        kept = self.no_return_button.sizePolicy()
        kept.setRetainSizeWhenHidden(True)
        self.no_return_button.setSizePolicy(kept)
        service.progress.connect(self._on_progress)
        actions.refreshed.connect(self.refresh)
        self._on_progress(0, 0)
        self.refresh()

    def refresh(self, *_) -> None:
        motion_id = self.context.current_motion
        proposal = None if motion_id is None else self.service.of_motion(motion_id)
        example = None if proposal is None else matching_example(proposal, self.context.project.motion(motion_id))
        self._refresh_no_return()
        self.summary.setStyleSheet("")
        if motion_id is None:
            self.summary.setText("")
            self.summary.setToolTip("")
            return
        error = self.service.error_of(motion_id)
        if proposal is None:
            self.summary.setText(f"no proposal: {error}" if error else "proposing…")
            self.summary.setToolTip(self.summary.text())
            return
        if example is None:
            text = f"proposed: nothing ({proposal.kind.reason})"
            self.summary.setText(text)
            self.summary.setToolTip(text)
            return
        start, stop = example.trim.value
        yaw = math.floor(example.orientation.value + 0.5)
        what = self.actions.accepted(motion_id)
        low = example.weakest[1].confidence < LOW_CONFIDENCE
        text = (f"proposed {proposal.kind.value}, {what}: [{start}, {stop}) · key {example.key_frame.value} · "
                f"{example.base_foot.value} foot · {yaw}°")
        self.summary.setText(f"⚠ {text}: check it before accepting" if low else text)
        self.summary.setStyleSheet("color: #e8a33a" if low else "")
        lines = [text, f"kind ({proposal.kind.confidence:.2f}): {proposal.kind.reason}"]
        for name in example.MARKS:
            mark = getattr(example, name)
            lines.append(f"{name.replace('_', ' ')} ({mark.confidence:.2f}): {mark.reason}")
        if len(proposal.examples) > 1:
            lines.append(f"Accept takes this one of the {len(proposal.examples)} examples; Split into examples "
                         "makes one motion of each")
        self.summary.setToolTip("\n".join(lines))

    def _refresh_no_return(self) -> None:
        proposed = self.actions.proposed_no_return
        self.no_return_button.setVisible(proposed is not None)
        if proposed is not None:
            self.no_return_button.setText(f"No return of {self.actions.model()}: {proposed.value:.2f}")

    def _on_progress(self, done: int, total: int) -> None:
        self.progress.setVisible(total > 0 and done < total)
        self.progress.setRange(0, max(total, 1))
        self.progress.setValue(done)
