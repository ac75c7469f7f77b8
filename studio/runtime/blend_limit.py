"""How far a transition may blend in one step without flinging a joint (METHOD §6: blend the
pose-control pose and the action pose for a smooth transition).

A transition moves its weight p from 0 (all `source`) to 1 (all `target`) over its setting's
seconds at the most. A blend of two poses that stand far apart moves every joint by their distance
per unit of p on top of what the poses themselves do, so a short transition between a standing
pose and a boxing guard swings the hands faster than any example does. Each step therefore takes
the largest p, up to what the setting allows, at which no joint of the blend's estimate
(1 − p)·source + p·target lies further than `reach` from where the blend showed it last step;
where no such p exists (the poses themselves move too fast) the one that comes closest.
"""
from __future__ import annotations

import numpy as np

CANDIDATES = 9
_SHARES = np.arange(CANDIDATES) / (CANDIDATES - 1)  # exact: CANDIDATES − 1 is a power of 2


def limited_progress(p: float, p_max: float, previous: np.ndarray, source: np.ndarray, target: np.ndarray,
                     reach: float) -> float:
    """The next transition weight in [p, p_max] (see the module docstring).

    previous, source, target: (J, 3) joint positions (metres): the blend last step, the two poses
    now; reach: metres a joint may move this step (its speed limit times dt).
    """
    if p_max <= p:
        return p
    candidates = p + (p_max - p) * _SHARES  # np.linspace(p, p_max, CANDIDATES), bit for bit, at a tenth of its cost
    candidates[-1] = p_max
    gap, step = source - previous, target - source
    offsets = gap[None] + candidates[:, None, None] * step[None]
    moved = np.sqrt(np.add.reduce(offsets * offsets, axis=-1)).max(axis=1)
    within = np.flatnonzero(moved <= reach)
    return float(candidates[within[-1]] if len(within) else candidates[np.argmin(moved)])
