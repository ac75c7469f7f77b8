"""Controller steps with non-finite and extreme dt and controls: whatever comes in, every number
of the controller's state and every joint it outputs stays finite, τ and the blend in [0, 1]."""
from __future__ import annotations

import random
from types import SimpleNamespace

import numpy as np

from studio.runtime.controller import MAX_STEP
from studio.runtime.controls import Controls

from . import LOADED

ODD = [np.nan, np.inf, -np.inf, 1e308, -1e308, 1e-320, 0.0, -0.0, 1 / 60, 0.5, MAX_STEP, -1.0]


def controls(k: int, values: list[float], execute: bool, direct: bool):
    """k θ, 3 φ, t and s from `values` (k + 6): through `Controls` (clipped to what it accepts)
    when `direct`, else raw, as a caller that bypasses its checks would pass them."""
    if direct:
        v = np.clip(np.nan_to_num(np.asarray(values, dtype=float)), -1, 1)
        return Controls(v[:k], v[k:k + 3], t=v[k + 3], s=v[k + 4:k + 6], execute=execute)
    return SimpleNamespace(theta=np.array(values[:k]), phi=np.array(values[k:k + 3]), t=values[k + 3],
                           s=np.array(values[k + 4:k + 6]), execute=execute)


def mutate(rng: random.Random, k: int) -> tuple[float, list[float], bool, bool]:
    """One step's (dt, values, execute, direct): each number odd with probability 0.3."""
    values = [rng.choice(ODD) if rng.random() < 0.3 else rng.uniform(-1.5, 1.5) for _ in range(k + 6)]
    dt = rng.choice(ODD) if rng.random() < 0.3 else rng.uniform(0, 0.1)
    return dt, values, rng.random() < 0.05, rng.random() < 0.5


def finite(controller) -> bool:
    numbers = [controller.tau, controller.blend, controller.yaw, *controller.position, *controller.offset]
    feet = controller.feet  # its pins are NaN where nothing is pinned, by design
    arrays = [a for a in (controller.output, controller.snapshot, controller.source, controller.shown,
                          feet.shift, feet.turn, feet.pelvis) if a is not None]
    return bool(np.isfinite(numbers).all() and all(np.isfinite(a).all() for a in arrays))


def check(controller, k: int, dt: float, values: list[float], execute: bool, direct: bool) -> str:
    """One step on `controller` (which keeps its state from the steps before)."""
    out = controller.step(controls(k, values, execute, direct), dt)
    assert finite(controller) and np.isfinite(out.global_positions).all(), "a non-finite state or pose"
    assert 0.0 <= out.t <= 1.0 and 0.0 <= out.blend <= 1.0, f"t {out.t} or blend {out.blend} outside [0, 1]"
    return LOADED
