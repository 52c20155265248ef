"""Corner mechanisms behind one interface, and the registry that names them.

A mechanism says what it is made of and how it closes, and nothing outside its own module
knows either by position:

* its **points** (required or optional, and the body each belongs to: the body, the upright,
  an arm, the rack, a rocker, the bar);
* its **states**, named, the first of them the driving coordinate (what a stroke sweep moves);
* its **closures**, named, each with the sentence that says why a state fails when it cannot
  close; a part attached to the mechanism (a rocker whose angle the design NLP carries) adds
  its state and closure after the mechanism's own;
* an optional **closed form** for analysis: the other states from the driving one and the rack,
  with each loop's reach (a magnitude above 1: that loop cannot close);
* the hooks the characteristics need where geometry differs between mechanisms: the moving
  points of a state (:class:`CornerState`), the steering axis, and the front- and side-view
  lines of the instant centres;
* its **load path** (:meth:`Mechanism.load_path`): the members and joints that carry a load
  on the wheel to the body (:mod:`dwbopt.model.statics`).

Everything the NLP, the analysis and the reports know of a mechanism they read from these
names (:attr:`Mechanism.state_names`, :attr:`Mechanism.closure_names`, :meth:`Mechanism.rows`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import casadi as ca

from ..points import BODIES, Point  # noqa: F401  (the interface's names, declared casadi-free)

if TYPE_CHECKING:
    from ..statics import Carriers, Connection
    from .state import UprightState as CornerState

Expr = ca.SX | ca.MX
@dataclass(frozen=True)
class Closure:
    """One loop closure: its name (the NLP's row block), what reports call it, the column it is
    reported in with every analysed state ('' for none), why a state fails when it cannot
    close, and the part that adds it ('' for the mechanism's own)."""

    name: str
    label: str
    column: str
    failure: str
    part: str = ""


class Mechanism:
    """The interface every corner mechanism implements (see the module's text).  Instances are
    hashable values: functions built from a mechanism are cached by it."""

    #: ``corner.type`` in a layout file.
    type: str = ""
    points: tuple[Point, ...] = ()
    states: tuple[str, ...] = ()
    closures: tuple[Closure, ...] = ()

    @property
    def state_names(self) -> tuple[str, ...]:
        return self.states

    @property
    def n_states(self) -> int:
        return len(self.states)

    #: The column that reports the driving coordinate in degrees ('' when it is no angle).
    driving_angle_column: str = ""

    @property
    def driving(self) -> str:
        """The driving coordinate: the state a stroke sweep moves."""
        return self.states[0]

    @property
    def driving_index(self) -> int:
        return self.states.index(self.driving)

    @property
    def closure_names(self) -> tuple[str, ...]:
        return tuple(c.name for c in self.closures)

    def closure(self, name: str) -> Closure:
        return next(c for c in self.closures if c.name == name)

    def rows(self, position: str = "stroke") -> tuple[str, ...]:
        """The per-state rows of the design NLP, in order: the mechanism's own closures, the
        ``position`` row (the stroke or the roll), then the closures its parts add."""
        own = tuple(c.name for c in self.closures if not c.part)
        return own + (position,) + tuple(c.name for c in self.closures if c.part)

    def symbols(self) -> tuple[ca.SX, ca.SX, ca.SX]:
        """Fresh SX symbols (p, q, rack) for this mechanism's functions."""
        from ..parameters import CORNER
        return ca.SX.sym("p", CORNER.size), ca.SX.sym("q", self.n_states), ca.SX.sym("rack")

    def state(self, p: Expr, q: Expr, rack: Expr) -> CornerState:
        """Every moving point at state ``q`` and rack ``rack``."""
        raise NotImplementedError

    def residuals(self, p: Expr, q: Expr, rack: Expr) -> dict[str, Expr]:
        """Each closure's residual in mm, by name (in :attr:`closure_names` order)."""
        raise NotImplementedError

    def residual_vector(self, p: Expr, q: Expr, rack: Expr) -> Expr:
        return ca.vertcat(*self.residuals(p, q, rack).values())

    @property
    def has_closed_form(self) -> bool:
        return False

    def closed_form(self, p: Expr, drive: Expr, rack: Expr) -> tuple[Expr, dict[str, Expr]]:
        """(q, each closed loop's reach by closure name) from the driving coordinate."""
        raise NotImplementedError(f"the {self.type} has no closed form")

    def steering_axis(self, state: CornerState) -> tuple[Expr, Expr]:
        """(a point on the steering axis, its direction, pointing up) at ``state``."""
        raise NotImplementedError

    def front_view_lines(self, state: CornerState) -> tuple[tuple[Expr, Expr], tuple[Expr, Expr]]:
        """Two points on each of the lower and upper lines whose front-view crossing is the
        paper's instant centre (eq. 65-1)."""
        raise NotImplementedError

    def side_view_lines(self, state: CornerState) -> tuple[tuple[Expr, Expr], tuple[Expr, Expr]]:
        """(a point, a direction) of the lower and upper lines whose side-view crossing is the
        side-view instant centre (ch. 3.5.5)."""
        raise NotImplementedError

    def load_path(self, state: CornerState, carriers: Carriers) -> tuple[Connection, ...]:
        """The members, joints and bodies that carry a load on the wheel to the body at
        ``state``, its parts riding where ``carriers`` says (:mod:`dwbopt.model.statics`)."""
        raise NotImplementedError


def mechanism(type_: str = "double_wishbone", rocker_state: bool = False,
              lower_links: bool = False) -> Mechanism:
    """The mechanism of ``corner.type``; ``rocker_state``: the rocker's angle is a state (the
    design NLP's), with its closure, instead of solved in closed form; ``lower_links``: a
    MacPherson on two lower links."""
    from .double_wishbone import DoubleWishbone
    from .five_link import FiveLink
    from .macpherson import MacPherson
    if type_ == MacPherson.type:
        return MacPherson(lower_links=lower_links)
    registry = {m.type: m for m in (DoubleWishbone, FiveLink)}
    return registry[type_](rocker_state=rocker_state)
