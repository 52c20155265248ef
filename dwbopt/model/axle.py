"""The axle: two corners on one rack.

By default a layout's axle is its corner and that corner's mirror image in the centre plane
X = 0; an asymmetric axle gives both (:attr:`dwbopt.model.layout.Layout.other`).
"""

from __future__ import annotations

from dataclasses import dataclass

from .layout import Layout
from .vehicle import Vehicle


@dataclass(frozen=True)
class Axle:
    left: Layout
    right: Layout

    @property
    def vehicle(self) -> Vehicle:
        return self.left.vehicle

    @property
    def symmetric(self) -> bool:
        """True when the right corner is the left one's mirror image."""
        return self.left.mirrored() == self.right.replace(name=self.left.name)

    def corner(self, side: str) -> Layout:
        return self.left if side == "left" else self.right


def axle_of(layout: Layout) -> Axle:
    """The axle ``layout`` belongs to: it and its ``other`` corner, or its mirror image."""
    other = layout.other if layout.other is not None else layout.mirrored()
    corners = {layout.side: layout.replace(other=None), other.side: other}
    return Axle(corners["left"], corners["right"])
