"""The stroke grid: wheel stroke (or lower-arm angle) × rack stroke, and roll points.

The one place that knows the order of the grid's points, the index of a (stroke, rack) pair
and a point's label.  Points are rack-major: one block of strokes per rack stroke, strokes
in the given order within each block; then the roll points, if any: the corner at rack 0 with
its contact point on the ground rolled by each angle towards it (``roll_angle``), as the outer
wheel of its mirror-symmetric axle.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: How far a requested stroke or rack value may lie from a grid value and still select it (mm).
SELECTION_TOL = 1e-9

BY = {"wheel_stroke": ("stroke", "mm"), "lower_arm_angle": ("lower-arm angle", "deg")}


class SelectionError(ValueError):
    """A requested value that is not on the grid; ``axis`` is "stroke", "rack" or "roll"."""

    def __init__(self, axis: str, value: float, grid: np.ndarray, unit: str = "mm"):
        self.axis, self.value = axis, value
        shown = ", ".join(f"{a:g}" for a in grid[:12])
        super().__init__(f"{value:.10g} {unit} is not on the grid's {axis} values ({shown}"
                         f"{', ...' if len(grid) > 12 else ''})")


def _axis(values: object, what: str) -> np.ndarray:
    arr = np.array(values, dtype=float).ravel()
    if arr.size == 0:
        raise ValueError(f"a grid needs at least one {what}")
    if not np.isfinite(arr).all():
        raise ValueError(f"{what} values must be finite")
    if len(np.unique(arr)) != len(arr):
        raise ValueError(f"a grid lists a {what} twice")
    if arr.size > 1 and np.min(np.diff(np.sort(arr))) <= SELECTION_TOL:
        raise ValueError(f"two {what} values lie within {SELECTION_TOL:g} of each other: a selection "
                         "could not tell them apart")
    arr.setflags(write=False)
    return arr


@dataclass(frozen=True, eq=False)
class Grid:
    """``strokes`` (mm, or degrees of θ_L when ``by="lower_arm_angle"``) × ``racks`` (mm)."""

    strokes: np.ndarray
    racks: np.ndarray
    by: str = "wheel_stroke"
    rolls: np.ndarray = ()      # roll points, degrees towards the corner, at rack 0

    def __post_init__(self) -> None:
        if self.by not in BY:
            raise ValueError(f"by must be one of {', '.join(BY)}, got {self.by!r}")
        object.__setattr__(self, "strokes", _axis(self.strokes, BY[self.by][0]))
        object.__setattr__(self, "racks", _axis(self.racks, "rack stroke"))
        rolls = np.array(self.rolls, dtype=float).ravel()
        if rolls.size:
            rolls = _axis(rolls, "roll angle")
            if self.by != "wheel_stroke":
                raise ValueError("roll points need a wheel-stroke grid")
        rolls.setflags(write=False)
        object.__setattr__(self, "rolls", rolls)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Grid):
            return NotImplemented
        return (self.by == other.by and np.array_equal(self.strokes, other.strokes)
                and np.array_equal(self.racks, other.racks)
                and np.array_equal(self.rolls, other.rolls))

    __hash__ = None  # type: ignore[assignment]

    @classmethod
    def steering(cls, racks: np.ndarray, arm_angle: bool = False) -> Grid:
        """Racks at zero wheel stroke, or at θ_L = 0 with ``arm_angle``."""
        return cls([0.0], racks, "lower_arm_angle" if arm_angle else "wheel_stroke")

    @property
    def size(self) -> int:
        return len(self.strokes) * len(self.racks) + len(self.rolls)

    @property
    def block_size(self) -> int:
        """The stroke × rack points, which come first."""
        return len(self.strokes) * len(self.racks)

    @property
    def point_strokes(self) -> np.ndarray:
        """The stroke (or θ_L) of every point, in point order; NaN at the roll points, whose
        stroke follows from their roll."""
        return np.concatenate([np.tile(self.strokes, len(self.racks)), np.full(len(self.rolls), np.nan)])

    @property
    def point_racks(self) -> np.ndarray:
        """The rack stroke of every point, in point order."""
        return np.concatenate([np.repeat(self.racks, len(self.strokes)), np.zeros(len(self.rolls))])

    @property
    def point_rolls(self) -> np.ndarray:
        """The roll (deg) of every point; NaN at the stroke × rack points."""
        return np.concatenate([np.full(self.block_size, np.nan), self.rolls])

    @property
    def is_roll(self) -> np.ndarray:
        return np.arange(self.size) >= self.block_size

    def index(self, stroke_index: int, rack_index: int) -> int:
        """The point index of the pair (``strokes[stroke_index]``, ``racks[rack_index]``)."""
        return rack_index * len(self.strokes) + stroke_index

    def _pair(self, j: int) -> tuple[float, float]:
        """(stroke, rack) of stroke × rack point j, without building the point arrays (the
        rows of a large NLP are labelled point by point)."""
        rack_index, stroke_index = divmod(j, len(self.strokes))
        return float(self.strokes[stroke_index]), float(self.racks[rack_index])

    def label(self, j: int) -> str:
        """E.g. "stroke 10 mm, rack 25 mm", or "roll 1.5 deg"."""
        if j >= self.block_size:
            return f"roll {self.rolls[j - self.block_size]:g} deg"
        what, unit = BY[self.by]
        stroke, rack = self._pair(j)
        return f"{what} {stroke:g} {unit}, rack {rack:g} mm"

    def short_label(self, j: int) -> str:
        """E.g. "stroke 10, rack 25" (mm), for dense tables."""
        if j >= self.block_size:
            return f"roll {self.rolls[j - self.block_size]:g}"
        stroke, rack = self._pair(j)
        return f"{BY[self.by][0]} {stroke:g}, rack {rack:g}"

    def axis_indices(self, axis: str, values: list[float] | None) -> list[int]:
        """Indices into ``strokes`` or ``racks`` (``axis`` "stroke" or "rack") of ``values``
        (None: all), each matched within :data:`SELECTION_TOL`; raises SelectionError."""
        grid = {"stroke": self.strokes, "rack": self.racks, "roll": self.rolls}[axis]
        if values is None:
            return list(range(len(grid)))
        out = []
        for v in values:
            hit = np.flatnonzero(np.isclose(grid, v, rtol=0, atol=SELECTION_TOL))
            if hit.size == 0:
                unit = {"stroke": BY[self.by][1], "rack": "mm", "roll": "deg"}[axis]
                raise SelectionError(axis, v, grid, unit)
            out.append(int(hit[0]))
        return out

    def select(self, strokes: list[float] | None = None,
               racks: list[float] | None = None, rolls: list[float] | None = None) -> np.ndarray:
        """Point indices of the given stroke and rack values (None: all), rack by rack; or,
        with ``rolls``, of those roll points."""
        if rolls is not None:
            return np.array([self.block_size + i for i in self.axis_indices("roll", rolls)], dtype=int)
        s_idx = self.axis_indices("stroke", strokes)
        r_idx = self.axis_indices("rack", racks)
        return np.array([self.index(s, r) for r in r_idx for s in s_idx], dtype=int)

    def regrid(self, strokes: object | None = None, racks: object | None = None,
               rolls: object | None = None) -> Grid:
        """A new grid with the given axes replaced."""
        return Grid(self.strokes if strokes is None else strokes,
                    self.racks if racks is None else racks, self.by,
                    self.rolls if rolls is None else rolls)
