"""Pictures of the linkage: front, side, top and isometric views at one state, and a GIF over
the stroke and rack range (``dwbopt view``, and the views in the reports).

Each view draws the arms (body pivots to ball joints), the upright (ball joints, steering arm,
spindle to the wheel centre), the tie rod, the damper, the wheel, the ground under the contact
point, and the kingpin axis extended to the ground, each part in a colour of its own (named in
a legend) and the ball joints and the wheel centre labelled.  The wheel is the tyre's two
sidewalls and the rim, drawn to typical proportions (the layout gives the loaded radius only):
a section :data:`TYRE_WIDTH` of the tyre's diameter wide, the rim :data:`RIM` of it across.
The front and side views add the instant-centre construction (the paper's: lines through the
ball joints along the arms' view lines, and the contact point to their intersection).  Several
layouts are overlaid, one line style each (a solve's start and solution).
"""

from __future__ import annotations

import io
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..characteristics.catalogue import STATE_POINTS
from ..errors import GeometryError
from ..model.geometry_numeric import unit_circle
from ..model.layout import Layout
from ..problem.grid import Grid
from . import render

COLOURS = ("#1f4e99", "#c0392b", "#2e8b57", "#8e44ad", "#d35400")
#: The wheel drawn to typical proportions of the tyre's diameter: section width and rim.
TYRE_WIDTH, RIM = 0.36, 0.62
#: Each part's colour, in the legend's order; a layout overlaid on another gets its own line
#: style (solid, dashed, dotted).
PART_COLOURS = {"lower arm": "#1f4e99", "upper arm": "#2e8b57", "lower links": "#1f4e99",
                "upper links": "#2e8b57", "strut": "#8e44ad", "upright": "#444444",
                "tie rod": "#d35400", "damper and spring": "#8e44ad", "pushrod and rocker": "#a0522d",
                "anti-roll bar": "#008b8b", "wheel": "#777777"}
LINE_STYLES = ("-", "--", ":", "-.")
#: Points labelled in the views (of the first layout).
LABELS = {"lower_ball_joint": "LBJ", "upper_ball_joint": "UBJ", "tie_rod_outer": "TRo",
          "tie_rod_inner": "TRi", "wheel_centre": "W"}
VIEWS = {"front": (0, 2), "side": (1, 2), "top": (0, 1), "iso": None}
AXIS_NAMES = "XYZ"
#: Isometric projection: seen from the front-left, above (azimuth 35°, elevation 25°).
_AZ, _EL = np.radians(35.0), np.radians(25.0)
ISO = np.array([[np.cos(_AZ), -np.sin(_AZ), 0.0],
                [np.sin(_AZ) * np.sin(_EL), np.cos(_AZ) * np.sin(_EL), np.cos(_EL)]])


#: The parts' members drawn on every corner type, each with its part.
PART_MEMBERS = (("tie_rod_inner", "tie_rod_outer", "tie rod"),
                ("damper_body", "damper_arm", "damper and spring"),
                ("spring_body", "spring_arm", "damper and spring"),
                ("rod_outboard", "rod_inboard", "pushrod and rocker"),
                # The rocker as a triangle on its axis, the bar's lever and its drop link.
                ("rocker_axis_a", "rocker_axis_b", "pushrod and rocker"),
                ("rocker_axis_a", "rod_inboard", "pushrod and rocker"),
                ("rod_inboard", "damper_arm", "pushrod and rocker"),
                ("damper_arm", "rocker_axis_a", "pushrod and rocker"),
                ("arb_axis_a", "arb_axis_b", "anti-roll bar"),
                ("arb_axis_b", "arb_lever", "anti-roll bar"),
                ("arb_lever", "droplink_end", "anti-roll bar"))
#: Each corner type's members (its arms or links and its upright), then the parts'.
MEMBERS = {
    "double_wishbone": (("lower_front_pivot", "lower_ball_joint", "lower arm"),
                        ("lower_rear_pivot", "lower_ball_joint", "lower arm"),
                        ("upper_front_pivot", "upper_ball_joint", "upper arm"),
                        ("upper_rear_pivot", "upper_ball_joint", "upper arm"),
                        ("lower_ball_joint", "upper_ball_joint", "upright"),
                        ("upper_ball_joint", "tie_rod_outer", "upright"),
                        ("tie_rod_outer", "lower_ball_joint", "upright"),
                        ("spindle_point", "wheel_centre", "upright")) + PART_MEMBERS,
    "five_link": (("lower_front_pivot", "lower_front_outer", "lower links"),
                  ("lower_rear_pivot", "lower_rear_outer", "lower links"),
                  ("upper_front_pivot", "upper_front_outer", "upper links"),
                  ("upper_rear_pivot", "upper_rear_outer", "upper links"),
                  ("lower_front_outer", "lower_rear_outer", "upright"),
                  ("lower_rear_outer", "upper_rear_outer", "upright"),
                  ("upper_rear_outer", "upper_front_outer", "upright"),
                  ("upper_front_outer", "lower_front_outer", "upright"),
                  ("lower_rear_outer", "tie_rod_outer", "upright"),
                  ("upper_rear_outer", "tie_rod_outer", "upright"),
                  ("spindle_point", "wheel_centre", "upright")) + PART_MEMBERS,
    "macpherson": (("lower_front_pivot", "lower_ball_joint", "lower arm"),
                   ("lower_rear_pivot", "lower_ball_joint", "lower arm"),
                   ("lower_ball_joint", "strut_lower", "upright"),
                   ("strut_lower", "tie_rod_outer", "upright"),
                   ("tie_rod_outer", "lower_ball_joint", "upright"),
                   ("spindle_point", "wheel_centre", "upright"),
                   ("strut_lower", "strut_top", "strut")) + PART_MEMBERS,
    "macpherson_links": (("lower_front_pivot", "lower_front_outer", "lower links"),
                         ("lower_rear_pivot", "lower_rear_outer", "lower links"),
                         ("lower_front_outer", "lower_rear_outer", "upright"),
                         ("lower_front_outer", "strut_lower", "upright"),
                         ("lower_rear_outer", "strut_lower", "upright"),
                         ("strut_lower", "tie_rod_outer", "upright"),
                         ("tie_rod_outer", "lower_rear_outer", "upright"),
                         ("spindle_point", "wheel_centre", "upright"),
                         ("strut_lower", "strut_top", "strut")) + PART_MEMBERS,
}


@dataclass
class Pose:
    """Every point of one layout at one state (mm, body frame)."""

    label: str
    points: dict[str, np.ndarray]
    wheel: np.ndarray             # the tyre's outline, 3 × k
    kingpin: np.ndarray           # upper ball joint → the ground, 3 × 2
    ground_z: float
    stroke: float
    rack: float
    members: tuple[tuple[str, str, str], ...] = MEMBERS["double_wishbone"]
    labels: dict[str, str] = field(default_factory=lambda: dict(LABELS))


def labels(layout: Layout) -> dict[str, str]:
    """The point labels of ``layout``'s views: a link pair's virtual joint marked v, a
    MacPherson's upper end of the steering axis its top mount."""
    out = dict(LABELS)
    for arm, tag in (("lower", "LBJ"), ("upper", "UBJ")):
        if f"{arm}_front_outer" in layout.hardpoints:
            out[f"{arm}_ball_joint"] = "v" + tag
    if layout.corner_type == "macpherson":
        out["upper_ball_joint"] = "top"
    return out


def pose(layout: Layout, stroke: float = 0.0, rack: float = 0.0, label: str = "") -> Pose:
    """The layout's points at (stroke, rack), from the closed-form analysis."""
    from ..analysis.analyze import analyze  # the model here, not where the views are drawn

    a = analyze(layout, Grid([stroke], [rack]))
    if a.failures:
        raise GeometryError(f"{layout.name}: cannot assemble at {a.failures[0].describe()}")
    moving = {n: np.array([a[f"{n}_{c}"][0] for c in "xyz"]) for n in STATE_POINTS
              if f"{n}_x" in a.values}
    points = {n: np.asarray(v, float) for n, v in layout.hardpoints.items()} | moving
    contact = np.array([a[f"contact_point_{c}"][0] for c in "xyz"])
    points["contact_point"] = contact
    w, wp = points["wheel_centre"], points["spindle_point"]
    s = (w - wp) / np.linalg.norm(w - wp)
    ring = unit_circle(s)
    diameter = layout.tire_diameter or 2 * layout.tire_radius
    half = 0.5 * TYRE_WIDTH * diameter * s[:, None]
    rim = 0.5 * RIM * diameter
    # Outer and inner sidewalls, then the rim's two flanges: 4 rings of 73 points.
    wheel = np.hstack([w[:, None] + layout.tire_radius * ring + half,
                       w[:, None] + layout.tire_radius * ring - half,
                       w[:, None] + rim * ring + 0.8 * half, w[:, None] + rim * ring - 0.8 * half])
    # The steering axis (a double wishbone's kingpin, a five-link's virtual one) from where it
    # meets the ground (scrub radius and caster trail, eqs. 63-64) up to the upper joint's
    # height, along its caster and KPI (eqs. 61-62).
    ground = contact[2]
    foot = contact - np.array([layout.sign * a["scrub_radius"][0], a["caster_trail"][0], 0.0])
    k = np.array([-layout.sign * np.tan(np.radians(a["kpi"][0])),
                  np.tan(np.radians(a["caster"][0])), 1.0])
    top = foot + k * (points["upper_ball_joint"][2] - ground)
    return Pose(label or layout.name, points, wheel, np.stack([top, foot], axis=1), ground,
                stroke, rack, MEMBERS[layout.corner_type + ("_links" if layout.lower_links else "")],
                labels(layout))


def project(view: str, xyz: np.ndarray) -> np.ndarray:
    if view == "iso":
        return ISO @ xyz
    i, j = VIEWS[view]
    return xyz[[i, j]]


def _line_2d(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    return np.cross(np.append(p, 1.0), np.append(q, 1.0))


def _construction(ax, view: str, p: Pose, colour: str) -> None:
    """The instant-centre construction in the front or side view: the arms' lines (a
    five-link's virtual arms'), or a MacPherson's lower arm and its strut's top line."""
    pts = p.points
    lines_of = ("lower",) if "strut_lower" in pts else ("lower", "upper")
    if view == "front":
        # The ball joints' lines through the feet of their perpendiculars on the arm axes.
        def foot(joint, front, rear):
            a = pts[rear] - pts[front]
            a = a / np.linalg.norm(a)
            return pts[front] + a * np.dot(pts[joint] - pts[front], a)
        lines = [(pts[f"{arm}_ball_joint"], foot(f"{arm}_ball_joint", f"{arm}_front_pivot",
                                                  f"{arm}_rear_pivot")) for arm in lines_of]
    else:
        # Through each ball joint, parallel to its arm's pivot axis (the paper's ch. 3.5.5).
        lines = [(pts[f"{arm}_ball_joint"], pts[f"{arm}_ball_joint"] + pts[f"{arm}_rear_pivot"]
                  - pts[f"{arm}_front_pivot"]) for arm in lines_of]
    if "strut_lower" in pts:
        # A strut's top line: through the top mount, normal to the strut in this view.
        i, j = VIEWS[view]
        axis = pts["strut_top"] - pts["strut_lower"]
        normal = np.zeros(3)
        normal[i], normal[j] = axis[j], -axis[i]
        lines.append((pts["strut_top"], pts["strut_top"] + normal))
    (a1, a2), (b1, b2) = [(project(view, u), project(view, v)) for u, v in lines]
    ic = np.cross(_line_2d(a1, a2), _line_2d(b1, b2))
    if abs(ic[2]) < 1e-12:
        return                                      # parallel: the centre is at infinity
    ic = ic[:2] / ic[2]
    for start in (a1, b1, project(view, pts["contact_point"])):
        ax.plot([start[0], ic[0]], [start[1], ic[1]], color=colour, linewidth=0.6, linestyle=":")
    ax.plot([ic[0]], [ic[1]], marker="+", color=colour, markersize=8)


def draw_view(ax, view: str, poses: list[Pose], construction: bool = True) -> None:
    """One view of every pose (overlaid), with its axes' names: each part in its colour
    (:data:`PART_COLOURS`), each pose in its line style."""
    extent = []
    for n, p in enumerate(poses):
        colour = COLOURS[n % len(COLOURS)]
        style = LINE_STYLES[n % len(LINE_STYLES)]
        pts = p.points
        for a, b, part in p.members:
            if a in pts and b in pts:
                seg = project(view, np.stack([pts[a], pts[b]], axis=1))
                ax.plot(seg[0], seg[1], color=PART_COLOURS[part], linestyle=style,
                        linewidth=1.8 if "pivot" in a else 1.3, solid_capstyle="round")
        wheel = project(view, p.wheel)
        for k in range(4):          # the sidewalls, then the rim's flanges
            ring = wheel[:, 73 * k:73 * (k + 1)]
            ax.plot(ring[0], ring[1], color=PART_COLOURS["wheel"], linestyle=style,
                    linewidth=0.9 if k < 2 else 0.6, alpha=0.8)
        kp = project(view, p.kingpin)
        ax.plot(kp[0], kp[1], color=PART_COLOURS["upright"], linewidth=0.7, linestyle="--")
        joints = np.stack([v for k, v in pts.items() if k != "contact_point"], axis=1)
        j2 = project(view, joints)
        ax.plot(j2[0], j2[1], linestyle="none", marker="o", markersize=2.5, color=colour,
                label=p.label)
        if n == 0:
            for name, tag in p.labels.items():
                if name in pts:
                    x, y = project(view, pts[name])
                    ax.annotate(tag, (x, y), xytext=(3, 3), textcoords="offset points",
                                fontsize=6, color="#222222")
        extent.append(np.hstack([j2, wheel]))
        if construction and view in ("front", "side"):
            _construction(ax, view, p, colour)
    box = np.hstack(extent)
    lo, hi = box.min(axis=1), box.max(axis=1)
    margin = 0.08 * (hi - lo).max()
    if view in ("front", "side"):
        ax.axhline(poses[0].ground_z, color="#777777", linewidth=0.8)        # the ground
    ax.set_xlim(lo[0] - margin, hi[0] + margin)
    ax.set_ylim(lo[1] - margin, hi[1] + margin)
    ax.set_aspect("equal", adjustable="box")
    if view == "iso":
        ax.set_xticks([])
        ax.set_yticks([])
        ax.set_title("isometric (from the front left, above)", fontsize=9)
    else:
        i, j = VIEWS[view]
        names = {"front": "front view (from ahead)", "side": "side view (from the left)",
                 "top": "top view"}
        ax.set_title(names[view], fontsize=9)
        ax.set_xlabel(f"{AXIS_NAMES[i]} [mm]" + (" (left +)" if i == 0 else " (rearward +)"))
        ax.set_ylabel(f"{AXIS_NAMES[j]} [mm]" + (" (up +)" if j == 2 else " (rearward +)"))
    ax.grid(True, color="#eeeeee", linewidth=0.5)


VIEW_BOX = {"left": 0.13, "right": 0.97, "bottom": 0.2, "top": 0.9}


def view_figure(poses: list[Pose], view: str, path: Path) -> None:
    """One view of ``poses`` into ``path``."""
    fig = render.figure(figsize=(6.4, 5.2), dpi=100)
    ax = fig.add_subplot(1, 1, 1)
    draw_view(ax, view, poses)
    parts_legend(fig, poses)
    state = poses[0]
    fig.suptitle(f"stroke {state.stroke:.1f} mm, rack {state.rack:.1f} mm", fontsize=9)
    # Fixed margins that hold the labels: a layout engine would draw the figure twice.
    fig.subplots_adjust(**VIEW_BOX)
    render.save(fig, path, pil_kwargs={"compress_level": 3})


def parts_legend(fig, poses: list[Pose]) -> None:
    """The parts' colours that these poses draw, and each pose's line style, below the axes."""
    from matplotlib.lines import Line2D

    drawn = {part for p in poses for a, b, part in p.members if a in p.points and b in p.points}
    handles = [Line2D([], [], color=c, linewidth=1.6, label=part)
               for part, c in PART_COLOURS.items() if part in drawn or part == "wheel"]
    if len(poses) > 1:
        handles += [Line2D([], [], color="#222222", linestyle=LINE_STYLES[n % len(LINE_STYLES)],
                           label=p.label) for n, p in enumerate(poses)]
    fig.legend(handles=handles, fontsize=6.5, frameon=False, loc="lower center",
               ncol=min(len(handles), 5), bbox_to_anchor=(0.5, 0.0))


def view_figures(poses: list[Pose], folder: Path, prefix: str = "view") -> list[str]:
    """``<prefix>_front.png`` … ``<prefix>_iso.png`` of ``poses``, one :func:`render.job`
    each; the file names."""
    names = [f"{prefix}_{view}.png" for view in VIEWS]
    for view, name in zip(VIEWS, names, strict=True):
        render.job(view_figure, poses, view, folder / name)
    return names


def animation(layout: Layout, strokes: np.ndarray, racks: np.ndarray, path: Path) -> int:
    """A GIF: the four views over ``strokes`` at rack 0, then ``racks`` at stroke 0 (states
    that cannot assemble are left out); the number of frames."""
    from PIL import Image

    states = [(float(s), 0.0) for s in strokes] + [(0.0, float(r)) for r in racks]
    frames = []
    for stroke, rack in states:
        try:
            p = pose(layout, stroke, rack)
        except GeometryError:
            continue
        fig = render.figure(figsize=(8.0, 6.4), dpi=70)
        for k, view in enumerate(VIEWS):
            draw_view(fig.add_subplot(2, 2, k + 1), view, [p], construction=False)
        fig.suptitle(f"{layout.name}: stroke {stroke:.1f} mm, rack {rack:.1f} mm", fontsize=10)
        fig.subplots_adjust(left=0.08, right=0.98, bottom=0.13, top=0.92, hspace=0.35, wspace=0.3)
        parts_legend(fig, [p])
        buffer = io.BytesIO()
        fig.savefig(buffer, format="png")
        frames.append(Image.open(buffer).convert("P", palette=Image.Palette.ADAPTIVE))
    if not frames:
        raise GeometryError(f"{layout.name}: no state of the animation assembles")
    frames[0].save(path, save_all=True, append_images=frames[1:], duration=120, loop=0)
    return len(frames)
