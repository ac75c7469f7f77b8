"""The actions that take proposed marks, one undoable step each (`studio.project.proposing`): Accept
(the current motion's unset marks), Accept All (every motion's), Split into Examples (one motion per
proposed repetition) and the action model's proposed time of no return. The proposal bar's buttons,
the Edit menu and the motion list's context menu all trigger these, so they agree on what is enabled."""
from __future__ import annotations

from PySide6.QtCore import QObject, Signal
from PySide6.QtGui import QAction

from studio.project.proposing import (LOW_CONFIDENCE, accept_all_command, accept_command, describe_accept,
                                      examples_within, matching_example, no_return_command, proposed_no_return,
                                      split_command)

from .actions import make_action
from .context import ProjectContext
from .proposer import ProposalService

ACCEPT_TIP = "Set the current motion's unset marks to the proposed ones (one undo step)"
NO_RETURN_TIP = ("Set the current motion's action model's time of no return to the proposed one, while it is the "
                 "default 0.5 (one undo step)")

class ProposalActions(QObject):
    """`accept`, `accept_all`, `split` and `no_return`, refreshed whenever the proposals, the project or
    the current motion change; `refreshed` follows each refresh."""

    refreshed = Signal()

    def __init__(self, context: ProjectContext, service: ProposalService, parent: QObject | None = None):
        super().__init__(parent)
        self.context, self.service = context, service
        self.accept = make_action(self, "Accept Proposed Marks", self._on_accept, "Ctrl+Return", ACCEPT_TIP)
        self.accept_all = make_action(self, "Accept All Proposed Marks", self._on_accept_all, "Ctrl+Shift+Return",
                                      "Set the unset marks of every motion to the proposed ones (one undo step)")
        self.split = make_action(self, "Split into Proposed Examples", self._on_split, "Ctrl+E",
                                 "One motion per proposed repetition of the current motion: the same file, its "
                                 "own trim and marks (one undo step)")
        self.no_return = make_action(self, "Take Proposed No Return", self._on_no_return, None, NO_RETURN_TIP)
        self.proposed_no_return = None
        """The proposed no return (`Proposed`) of the current motion's model, or None."""
        service.proposed.connect(self.refresh)
        for signal in (context.motion_selected, context.project_changed, context.project_opened):
            signal.connect(self.refresh)
        self.refresh()

    def all(self) -> list[QAction]:
        return [self.accept, self.accept_all, self.split, self.no_return]

    def model(self) -> str | None:
        """The first action model using the current motion."""
        motion_id = self.context.current_motion
        project = self.context.project
        if motion_id is None or project is None:
            return None
        return next((m.name for m in project.action_models if motion_id in m.examples), None)

    def refresh(self, *_) -> None:
        project, motion_id = self.context.project, self.context.current_motion
        proposal = None if motion_id is None or project is None else self.service.of_motion(motion_id)
        example = None if proposal is None else matching_example(proposal, project.motion(motion_id))
        named = f" of {motion_id}" if motion_id else ""
        self.accept.setText(f"Accept Proposed Marks{named}")
        self.accept.setEnabled(example is not None and accept_command(project, motion_id, proposal) is not None)
        if example is None:
            self.accept.setToolTip(ACCEPT_TIP)
        else:
            several = len(examples_within(proposal, project.motion(motion_id))) > 1
            self.accept.setToolTip(f"Set {motion_id}'s unset marks to the proposed {self.accepted(motion_id)}"
                                   + ("; Split into Proposed Examples makes one motion of each" if several else "")
                                   + " (one undo step)")
        self.accept.setStatusTip(self.accept.toolTip())
        self.split.setText(f"Split {motion_id} into Proposed Examples" if motion_id else "Split into Proposed Examples")
        self.split.setEnabled(proposal is not None and split_command(project, motion_id, proposal) is not None)
        self.accept_all.setEnabled(project is not None and bool(self.service.by_motion()))
        model = self.model()
        self.proposed_no_return = None if model is None else proposed_no_return(project, model,
                                                                                self.service.by_motion())
        proposed = self.proposed_no_return
        if proposed is None:
            self.no_return.setText("Take Proposed No Return")
            self.no_return.setToolTip(NO_RETURN_TIP)
            self.no_return.setEnabled(False)
        else:
            self.no_return.setText(f"Set No Return of {model} to {proposed.value:.2f}")
            self.no_return.setToolTip(f"({proposed.confidence:.2f}) {proposed.reason}; taken only while the "
                                      "model's time of no return is the default 0.5 (one undo step)")
            self.no_return.setEnabled(no_return_command(project, model, self.service.by_motion()) is not None)
        self.no_return.setStatusTip(self.no_return.toolTip())
        self.refreshed.emit()

    def _push(self, command) -> bool:
        return command is not None and self.context.push(command)

    def accepted(self, motion_id: str) -> str:
        """What Accept takes for the motion: its matching example, which of how many, how sure."""
        return describe_accept(self.service.of_motion(motion_id), self.context.project.motion(motion_id))

    def _on_accept(self) -> None:
        motion_id = self.context.current_motion
        what = self.accepted(motion_id)
        if self._push(accept_command(self.context.project, motion_id, self.service.of_motion(motion_id))):
            self.context.message.emit(f"Accepted the proposed {what} of {motion_id}")

    def _on_accept_all(self) -> None:
        project, proposals = self.context.project, self.service.by_motion()
        command = accept_all_command(project, proposals)
        if command is None:
            return
        changed = [i for i, p in proposals.items() if accept_command(project, i, p) is not None]
        several = [i for i in changed if len(examples_within(proposals[i], project.motion(i))) > 1]
        low = [i for i in changed
               if matching_example(proposals[i], project.motion(i)).weakest[1].confidence < LOW_CONFIDENCE]
        if self._push(command):
            notes = ([f"{len(several)} take(s) hold several examples, each took its most confident one "
                      "(Split makes one motion of each)"] * bool(several)
                     + [f"low confidence, check: {', '.join(low)}"] * bool(low))
            self.context.message.emit(f"{command.text}" + (f"; {'; '.join(notes)}" if notes else ""))

    def _on_split(self) -> None:
        motion_id = self.context.current_motion
        command = split_command(self.context.project, motion_id, self.service.of_motion(motion_id))
        if self._push(command):
            self.context.select_motion(command.new_ids[0])

    def _on_no_return(self) -> None:
        self._push(no_return_command(self.context.project, self.model(), self.service.by_motion()))
