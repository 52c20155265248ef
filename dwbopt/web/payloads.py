"""What the web app's page is sent: plain JSON-ready data computed by the same functions as the
command line's (the layout file reader, the closed-form analysis, the views' poses), so that
the page shows what ``dwbopt analyze`` writes.

* :func:`layout_payload`: a layout's hardpoints (the table), its YAML, its corner type;
* :func:`curves`: chosen characteristics over a stroke × rack grid (:func:`analyze_points`,
  or with an axle quantity :func:`~dwbopt.analysis.axle.analyze_with_axle`);
* :func:`scene`: both corners' points at one state (stroke and rack, or body roll), their
  members by part, the wheel's outline, the steering axis and the front-view instant-centre
  construction, for the 3-D view; with envelopes, their outlines and the least clearance's
  pair at that state.
"""

from __future__ import annotations

import math
from functools import lru_cache
from pathlib import Path

import numpy as np

from ..analysis.analyze import analyze_points, analyze_rolls
from ..analysis.axle import axle_points
from ..analysis.clearance import outlines, with_values, worst_scene
from ..characteristics.catalogue import (
    AXLE_QUANTITY_NAMES,
    BY_NAME,
    QUANTITY_NAMES,
    STATE_POINTS,
    quantity_info,
    unavailable,
)
from ..errors import InputError, LinkageError
from ..io.layout_file import layout_yaml, read_layout
from ..model.axle import axle_of
from ..model.checks import check_linkage
from ..model.clearance import packaging
from ..model.layout import Layout
from ..problem.grid import Grid
from ..report.views import PART_COLOURS, pose

#: Plotted when the page opens (those the layout has).
DEFAULT_CURVES = ("toe_change", "camber", "caster_trail", "roll_centre_height", "motion_ratio")
#: The most grid points one request may ask for (an edit is answered while the user waits).
MAX_POINTS = 2000


def _clean(values: np.ndarray) -> list[float | None]:
    """JSON has no NaN: a state that does not assemble, or a quantity undefined there, is null."""
    return [None if not math.isfinite(v) else round(float(v), 9) for v in np.ravel(values)]


@lru_cache(maxsize=32)
def _read(path: Path, text: str | None, stamp: tuple) -> Layout:
    return read_layout(path, text)


def edited(path: Path, text: str | None, hardpoints: dict | None) -> Layout:
    """The layout of ``path`` (or of its unsaved ``text``) with ``hardpoints`` (name → x, y, z
    in dwbopt's frame) moved; each fault an :class:`InputError` naming the field.  The file is
    read once while it stays unchanged (a drag sends an edit many times a second)."""
    try:
        info = path.stat()
        stamp = (info.st_mtime_ns, info.st_size)
    except OSError:
        stamp = ()
    layout = _read(path, text, stamp)
    if not hardpoints:
        return layout
    moved = dict(layout.hardpoints)
    for name, xyz in hardpoints.items():
        if name not in moved:
            raise InputError(str(path), f"hardpoints.{name}", "is not a point of this layout")
        try:
            vector = np.array([float(v) for v in xyz])
        except (TypeError, ValueError):
            raise InputError(str(path), f"hardpoints.{name}", "needs three numbers") from None
        if vector.shape != (3,) or not np.all(np.isfinite(vector)):
            raise InputError(str(path), f"hardpoints.{name}", "needs three finite numbers")
        moved[name] = vector
    try:
        changed = layout.replace(hardpoints=moved)
        check_linkage(changed)      # the checks a file's corner gets
    except LinkageError as exc:
        raise InputError(str(path), f"hardpoints.{exc.point}", exc.reason) from None
    except ValueError as exc:
        raise InputError(str(path), "hardpoints", str(exc)) from None
    return changed


def _packaged(layout: Layout) -> tuple[str, ...]:
    """The layout's packaging quantities (none without envelopes)."""
    pack = packaging(layout)
    return () if pack is None else pack.quantities


def layout_payload(layout: Layout) -> dict:
    """The hardpoint table (dwbopt's frame), the layout's YAML and what it is."""
    infos = [BY_NAME[q] for q in QUANTITY_NAMES + AXLE_QUANTITY_NAMES
             if unavailable(q, layout) is None and q not in ("wheel_stroke",)]
    infos += [quantity_info(q) for q in _packaged(layout)]
    return {"name": layout.name, "corner_type": layout.corner_type, "side": layout.side,
            "hardpoints": {n: [float(c) for c in v] for n, v in layout.hardpoints.items()},
            "yaml": layout_yaml(layout),
            "quantities": [{"name": q.name, "unit": q.unit, "description": q.description}
                           for q in infos],
            "default_curves": [q for q in DEFAULT_CURVES if unavailable(q, layout) is None]}


def curves(layout: Layout, strokes: np.ndarray, racks: np.ndarray,
           quantities: list[str]) -> dict:
    """Each of ``quantities`` over ``strokes`` (one curve per rack): ``values[name][r]`` over the
    strokes at rack ``racks[r]`` (null where a state does not assemble)."""
    packed = _packaged(layout)
    unknown = [q for q in quantities if q not in BY_NAME and q not in packed]
    if unknown:
        raise InputError("request", "quantities", f"'{unknown[0]}' is not a characteristic"
                         + (" or a packaging quantity of this corner" if packed else ""))
    grid = Grid(np.asarray(strokes, float), np.asarray(racks, float))
    if grid.size > MAX_POINTS:
        raise InputError("request", "strokes", f"{grid.size} states; at most {MAX_POINTS}")
    packed_asked = tuple(q for q in quantities if q in packed)
    asked = [q for q in quantities if q in packed or unavailable(q, layout) is None]
    plain = [q for q in asked if q not in packed]
    if any(q in AXLE_QUANTITY_NAMES for q in plain):
        a = axle_points(layout, grid.point_racks, grid.point_strokes, tuple(plain))
    else:
        a = analyze_points(layout, grid.point_racks, strokes=grid.point_strokes,
                           quantities=tuple(dict.fromkeys(plain + ["wheel_stroke"])))
    a = with_values(layout, a, packed_asked)
    ok = a.assembled if a.assembled is not None else np.ones(grid.size, bool)
    out: dict[str, list] = {}
    for q in asked:
        full = np.full(grid.size, np.nan)
        # Over the states that assemble; an axle quantity is absent when either corner fails.
        if q in a.values:
            full[ok] = a[q][:int(ok.sum())]
        # The grid's points run rack by rack, the strokes within each.
        out[q] = [_clean(row) for row in full.reshape(len(grid.racks), len(grid.strokes))]
    return {"strokes": _clean(grid.strokes), "racks": _clean(grid.racks), "values": out,
            "units": {q: quantity_info(q).unit for q in asked},
            "failures": [f.describe() for f in a.failures[:5]]}


def _corner_scene(layout: Layout, stroke: float, rack: float) -> dict:
    p = pose(layout, stroke, rack)
    pts = p.points
    members = [{"a": a, "b": b, "part": part, "colour": PART_COLOURS[part]}
               for a, b, part in p.members if a in pts and b in pts]
    # The front-view instant-centre construction: the lines of the ball joints' arms seen end
    # on, through the instant centre, and the contact point's line to it.
    a = analyze_points(layout, np.array([rack]), strokes=np.array([stroke]),
                       quantities=("front_view_ic_x", "front_view_ic_z", "side_view_ic_y",
                                   "side_view_ic_z", "wheel_stroke"))
    # Each view's construction (the paper's): the ball joints' lines to the instant centre in
    # the view's plane through the contact point, and the contact point's line to it.
    construction, side_construction = [], []
    contact = pts["contact_point"]
    for keys, out, at in ((("front_view_ic_x", "front_view_ic_z"), construction,
                           lambda u, w: np.array([u, contact[1], w])),
                          (("side_view_ic_y", "side_view_ic_z"), side_construction,
                           lambda u, w: np.array([contact[0], u, w]))):
        if a.n and all(math.isfinite(a[k][0]) for k in keys):
            ic = at(a[keys[0]][0], a[keys[1]][0])
            for joint in ("lower_ball_joint", "upper_ball_joint", "contact_point"):
                if joint in pts:
                    out.append([[float(c) for c in pts[joint]], [float(c) for c in ic]])
    envelopes, nearest = [], None
    scene_ = worst_scene(layout, a) if layout.envelopes is not None and a.n else None
    if scene_ is not None:
        envelopes = [np.round(line.T, 6).tolist() for _, line in outlines(scene_)]
        w = scene_.worst
        nearest = {"points": [[float(c) for c in w.on_first], [float(c) for c in w.on_second]],
                   "label": f"{w.pair[0]} – {w.pair[1]}: {w.clearance:.1f} mm"}
    return {"side": layout.side, "envelopes": envelopes, "nearest": nearest,
            "points": {n: [float(c) for c in v] for n, v in pts.items()},
            "body_points": sorted(n for n in layout.hardpoints if n not in STATE_POINTS),
            "members": members, "wheel": np.round(p.wheel.T, 6).tolist(),
            "kingpin": np.round(p.kingpin.T, 6).tolist(), "ground_z": float(p.ground_z),
            "construction": construction, "side_construction": side_construction,
            "stroke": float(stroke)}


def scene(layout: Layout, stroke: float = 0.0, rack: float = 0.0, roll: float = 0.0) -> dict:
    """Both corners at one state: the same wheel stroke and rack, or (``roll`` ≠ 0) body roll φ
    at rack 0, the left wheel at −φ and the right at +φ towards it (positive φ: the left side
    rises).  A view's construction is left out where its instant centre is at infinity (arms
    parallel in that view)."""
    axle = axle_of(layout)
    corners = []
    for corner, towards in ((axle.left, -roll), (axle.right, roll)):
        at = stroke
        if roll:
            a = analyze_rolls(corner, np.array([towards]))
            if not a.n:
                raise InputError("request", "roll", f"{corner.side} wheel: "
                                 f"{a.failures[0].reason if a.failures else 'cannot reach the ground'}")
            at, rack = float(a["wheel_stroke"][0]), 0.0
        corners.append(_corner_scene(corner, at, rack))
    return {"corners": corners, "stroke": stroke, "rack": rack, "roll": roll}
