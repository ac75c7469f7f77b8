"""The control parameters of METHOD.md Table 2, and the scripted-slider file that replays them."""
from __future__ import annotations

import json
import math
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from studio import json_reading


def _vector(values, size: int | None = None) -> np.ndarray:
    array = np.asarray(values, dtype=float)
    if array.ndim != 1:
        raise ValueError(f"expected a flat list of numbers, got {values!r}")
    if size is not None and len(array) != size:
        raise ValueError(f"expected {size} values, got {array.size}")
    floats = array.tolist()
    if not _in_range(floats):
        raise ValueError(f"values must be finite and in [-1, 1], got {floats}")
    return array


def _valid(values) -> bool:
    """Every value finite and in [-1, 1]; a float needs no array."""
    return _in_range([values] if isinstance(values, float) else np.asarray(values, dtype=float).ravel().tolist())


def _in_range(floats: list[float]) -> bool:
    """Every float in [-1, 1] (a NaN fails the comparison). Controls hold a few values: a plain
    loop over Python floats costs less than numpy's reductions, and than all() over a generator."""
    for value in floats:
        if not -1.0 <= value <= 1.0:
            return False
    return True


def _number(value) -> float:
    """One number in [-1, 1] (a plain float is checked without numpy)."""
    number = value if isinstance(value, float) else float(_vector(np.reshape(value, 1))[0])
    if not -1.0 <= number <= 1.0:
        raise ValueError(f"values must be finite and in [-1, 1], got {[number]}")
    return number


@dataclass(frozen=True, eq=False)
class Controls:
    """One frame of control parameters, all in [-1, 1] (METHOD.md Table 2).

    theta (k,): pose-control PC weights. phi (n',): key-pose PC weights of the current action.
    t: action execution time; t <= 0 means no action, t in (0, 1] the target normalised time.
    s (2,): point in the action selection space. execute: the mouse fallback's "play the
    action" trigger (the hand pipeline drives t directly and leaves it False).
    """

    theta: np.ndarray
    phi: np.ndarray
    t: float = 0.0
    s: np.ndarray = field(default_factory=lambda: np.zeros(2))
    execute: bool = False

    def __post_init__(self) -> None:
        theta, phi, s, t = _vector(self.theta), _vector(self.phi), _vector(self.s, 2), _number(self.t)
        if not isinstance(self.execute, (bool, np.bool_)):
            raise ValueError(f"execute must be true or false, got {self.execute!r}")
        for array in (theta, phi, s):
            array.setflags(write=False)  # half the cost of array.flags.writeable = False
        # frozen: one update of the instance's dict costs less than five object.__setattr__ calls
        self.__dict__.update(theta=theta, phi=phi, s=s, t=t, execute=bool(self.execute))

    @classmethod
    def coerce(cls, controls) -> Controls:
        """`controls` (a Controls, or anything with its fields) as valid Controls: returned as it is
        when it already is, else rebuilt with every non-finite value zeroed and the rest clipped to
        [-1, 1], so a NaN that got past the constructor cannot enter the controller's state."""
        values = [controls.theta, controls.phi, controls.t, controls.s]
        if isinstance(controls, Controls) and all(map(_valid, values)):
            return controls
        theta, phi, t, s = (np.clip(np.nan_to_num(np.asarray(v, dtype=float), nan=0.0), -1.0, 1.0) for v in values)
        return cls(theta.ravel(), phi.ravel(), float(np.ravel(t)[0]), s.ravel(), bool(controls.execute))

    @classmethod
    def neutral(cls, k: int, n_phi: int) -> Controls:
        """All zero: the average pose, the average key pose, no action, s at the origin."""
        return cls(np.zeros(k), np.zeros(n_phi))

    def to_dict(self) -> dict:
        """The JSON-ready form of one line of a controls file (without dt)."""
        return {
            "theta": self.theta.tolist(),
            "phi": self.phi.tolist(),
            "t": self.t,
            "s": self.s.tolist(),
            "execute": self.execute,
        }

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Controls):
            return NotImplemented
        return (
            np.array_equal(self.theta, other.theta)
            and np.array_equal(self.phi, other.phi)
            and self.t == other.t
            and np.array_equal(self.s, other.s)
            and self.execute == other.execute
        )

    __hash__ = None  # arrays inside: equal by value, not hashable


_KEYS = {"dt", "theta", "phi", "t", "s", "execute"}


def _control(value) -> bool:
    """A JSON number in [-1, 1] (true/false are no numbers; NaN fails the comparison)."""
    return isinstance(value, (int, float)) and not isinstance(value, bool) and -1.0 <= value <= 1.0


def _field_error(row: dict, k: int, n_phi: int) -> str:
    """The first field of a controls line that is not what it must be, as "name: expected ..., got
    ..."; empty when every field is."""
    sizes = {"theta": (k, "the pose model's components"), "phi": (n_phi, "the action models' components")}
    for name, value in row.items():
        got = json_reading.shown(value)
        if name in sizes:
            size, whose = sizes[name]
            ok = isinstance(value, list) and len(value) <= size and all(map(_control, value))
            expected = f"a list of at most {size} numbers in [-1, 1] ({whose})"
            got = f"{len(value)} values" if isinstance(value, list) and len(value) > size else got
        elif name == "dt":
            ok = isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value) and value >= 0
            expected = "a number of seconds >= 0"
        elif name == "t":
            ok, expected = _control(value), "a number in [-1, 1]"
        elif name == "s":
            ok = isinstance(value, list) and len(value) == 2 and all(map(_control, value))
            expected = "a list of 2 numbers in [-1, 1]"
        else:
            ok, expected = isinstance(value, bool), "true or false"
        if not ok:
            return f"{name}: expected {expected}, got {got}"
    return ""


def read_controls_jsonl(
    path: str | Path, k: int | None = None, n_phi: int | None = None
) -> list[tuple[float, Controls]]:
    """Read a scripted-slider file: JSON Lines, one step per line.

    Each line: {"dt": seconds >= 0, "theta": [k floats], "phi": [n' floats], "t": float,
    "s": [x, y], "execute": bool}; only dt is required (the rest default to zero / false),
    values in [-1, 1], blank lines are skipped. theta and phi are padded with zeros to k and n_phi
    (default: the longest list in the file). Returns [(dt, Controls), ...].
    A bad line raises ValueError naming the file, the line number, the field and what it must be.
    """
    path = Path(path)
    rows: list[tuple[int, dict]] = []
    with path.open("rb") as handle:
        for number, raw in enumerate(handle, start=1):
            if not raw.strip():
                continue
            try:
                row = json_reading.loads(json_reading.decode(raw))
                if not isinstance(row, dict):
                    raise ValueError("a line must be a JSON object")
                unknown = set(row) - _KEYS
                if unknown:
                    raise ValueError(f"unknown keys {sorted(unknown)}")
                if "dt" not in row:
                    raise ValueError("missing dt")
            except ValueError as error:
                raise ValueError(f"{path}:{number}: {error}") from None
            rows.append((number, row))
    def longest(key: str) -> int:
        return max((len(row[key]) for _, row in rows if isinstance(row.get(key), list)), default=0)

    k = longest("theta") if k is None else k
    n_phi = longest("phi") if n_phi is None else n_phi
    steps = []
    for number, row in rows:
        error = _field_error(row, k, n_phi)
        if error:
            raise ValueError(f"{path}:{number}: {error}")
        theta, phi = row.get("theta", []), row.get("phi", [])
        steps.append((float(row["dt"]), Controls(
            theta=theta + [0.0] * (k - len(theta)), phi=phi + [0.0] * (n_phi - len(phi)), t=row.get("t", 0.0),
            s=row.get("s", [0.0, 0.0]), execute=row.get("execute", False))))
    return steps


def write_controls_jsonl(path: str | Path, steps: Iterable[tuple[float, Controls]]) -> None:
    """Write (dt, Controls) steps as a controls file that `read_controls_jsonl` reads back."""
    with Path(path).open("w", encoding="utf-8", newline="\n") as handle:
        for dt, controls in steps:
            handle.write(json.dumps({"dt": float(dt), **controls.to_dict()}) + "\n")
