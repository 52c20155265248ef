"""How the spring and damper are driven, and the anti-roll bar: plain data, validated when made.

* ``direct``: the damper between ``damper_body`` and ``damper_arm`` on ``damper_on`` (the lower
  arm, as in the paper; the upper arm; the upright).
* ``pushrod`` / ``pullrod``: a rod from ``rod_outboard`` on ``rod_on`` (lower arm, upper arm,
  upright) to ``rod_inboard`` on a rocker turning about the body axis ``rocker_axis_a`` →
  ``rocker_axis_b``; the damper between ``damper_body`` and ``damper_arm`` on the rocker.
  (Push or pull is the sign of the rod's load; the kinematics are the same.)
* A separate spring (``spring_body``, ``spring_arm``) rides on the damper's member.
* An anti-roll bar: a U-bar turning about ``arb_axis_a`` → ``arb_axis_b`` with a lever to
  ``arb_lever`` on each side, and a drop link from there to ``droplink_end`` on
  ``droplink_on`` (lower arm, upper arm, upright or rocker); ``bar_rate``, its torsional rate
  (N·mm per degree of twist), for the loads in roll.

The members enter the parameter vector as 0/1 flags (:meth:`Actuation.settings`), so that one
model serves every arrangement.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

TYPES = ("direct", "pushrod", "pullrod")
ARM_MEMBERS = ("lower_arm", "upper_arm", "upright")
DROPLINK_MEMBERS = ARM_MEMBERS + ("rocker",)


@dataclass(frozen=True)
class Actuation:
    type: str = "direct"
    damper_on: str = "lower_arm"       # direct only; a rod type has its damper on the rocker
    rod_on: str = "lower_arm"          # pushrod/pullrod: the rod's outboard member
    droplink_on: str = "lower_arm"     # the anti-roll bar's drop link, when there is a bar
    spring_rate: float | None = None   # N/mm, for the wheel rate
    bar_rate: float | None = None      # N·mm/deg of twist, for the drop link's force in roll

    def __post_init__(self) -> None:
        if self.type not in TYPES:
            raise ValueError(f"type: '{self.type}' is not one of {', '.join(TYPES)}")
        if self.damper_on not in ARM_MEMBERS:
            raise ValueError(f"damper_on: '{self.damper_on}' is not one of {', '.join(ARM_MEMBERS)}")
        if self.rod_on not in ARM_MEMBERS:
            raise ValueError(f"rod_on: '{self.rod_on}' is not one of {', '.join(ARM_MEMBERS)}")
        if self.droplink_on not in DROPLINK_MEMBERS:
            raise ValueError(f"droplink_on: '{self.droplink_on}' is not one of "
                             f"{', '.join(DROPLINK_MEMBERS)}")
        if self.spring_rate is not None and not (math.isfinite(self.spring_rate)
                                                 and self.spring_rate > 0):
            raise ValueError(f"spring_rate: must be a positive number of N/mm, got {self.spring_rate}")
        if self.bar_rate is not None and not (math.isfinite(self.bar_rate) and self.bar_rate > 0):
            raise ValueError(f"anti_roll_bar.rate: must be a positive number of N·mm/deg, got "
                             f"{self.bar_rate}")

    @property
    def rocker(self) -> bool:
        return self.type != "direct"

    @property
    def damper_member(self) -> str:
        return "rocker" if self.rocker else self.damper_on

    def settings(self) -> dict[str, float]:
        """The parameter vector's actuation entries (a finite stand-in for a missing rate)."""
        flags = {}
        for prefix, member in (("damper", self.damper_member), ("rod", self.rod_on),
                               ("droplink", self.droplink_on)):
            for other in ("upper_arm", "upright", "rocker"):
                if prefix == "rod" and other == "rocker":
                    continue
                flags[f"{prefix}_on_{other}"] = float(member == other)
        return flags | {"spring_rate": 1.0 if self.spring_rate is None else float(self.spring_rate)}


DIRECT = Actuation()
