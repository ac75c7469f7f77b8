"""Proposed marks drawn on the timeline, dashed: the proposed cuts of the shown motion's file (where
each proposed example starts and stops) and each example's proposed key pose; the example that stands
for the shown motion is drawn bolder. Hovering a mark shows its reason and confidence."""
from __future__ import annotations

import pyqtgraph as pg
from PySide6.QtCore import Qt

from studio.model.proposals import ExampleProposal
from studio.project.proposing import matching_example

from .proposer import ProposalService
from .timeline import TimelineView

CUT_COLOUR = (120, 175, 255)
KEY_COLOUR = (255, 120, 120)


def _pen(colour, width: float):
    return pg.mkPen(colour, width=width, style=Qt.PenStyle.DashLine)


def _tip(example: ExampleProposal, what: str) -> str:
    mark = example.key_frame if what == "key" else example.trim
    return f"proposed {'key pose' if what == 'key' else 'cut'} ({mark.confidence:.2f}): {mark.reason}"


class ProposalMarks:
    """Keeps the dashed marks of `timeline` up to date with the service's proposals."""

    def __init__(self, timeline: TimelineView, service: ProposalService):
        self.timeline, self.service = timeline, service
        self.cuts: list[pg.InfiniteLine] = []
        self.keys: list[pg.InfiniteLine] = []
        context = timeline.context
        context.motion_selected.connect(self.refresh)
        context.project_changed.connect(self.refresh)
        context.project_opened.connect(self.refresh)
        service.proposed.connect(self.refresh)
        self.refresh()

    def refresh(self, *_) -> None:
        for item in self.cuts + self.keys:
            self.timeline.plot.removeItem(item)
        self.cuts, self.keys = [], []
        motion_id = self.timeline.motion_id
        if motion_id is None or not self.timeline.plot.isEnabled():
            return
        proposal = self.service.of_motion(motion_id)
        if proposal is None:
            return
        chosen = matching_example(proposal, self.timeline.context.project.motion(motion_id))
        cuts: dict[int, ExampleProposal] = {}
        for example in proposal.examples:
            start, stop = example.trim.value
            cuts.setdefault(start, example)
            cuts.setdefault(stop, example)
            bold = example is chosen
            self.keys.append(self._line(example.key_frame.value, _pen(KEY_COLOUR, 2.5 if bold else 1.5),
                                        _tip(example, "key"), "proposed key" if bold else None))
        self.cuts = [self._line(frame, _pen(CUT_COLOUR, 2.0 if example is chosen else 1.2), _tip(example, "cut"))
                     for frame, example in sorted(cuts.items())]

    def _line(self, frame: int, pen, tip: str, label: str | None = None) -> pg.InfiniteLine:
        line = pg.InfiniteLine(pos=frame, movable=False, pen=pen, label=label,
                               labelOpts={"position": 0.78, "color": KEY_COLOUR})
        line.setToolTip(tip)
        line.setAcceptedMouseButtons(Qt.MouseButton.NoButton)  # the artist's marks below stay draggable
        line.setAcceptHoverEvents(False)
        line.setZValue(2)
        self.timeline.plot.addItem(line)
        return line
