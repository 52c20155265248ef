"""The paper's offset-caster study: solve the redesign, compare it with the paper's layouts.

A study names a design problem, the reference layout whose behaviour is to be kept (the
zero-offset layout) and the hand-tuned layout to match or beat (the paper's offset layout).
:func:`run_study` solves the problem and compares the three layouts on the figures the paper's
layout was tuned for.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..analysis.compare import Compared, Comparison, compared, metrics
from ..model.layout import Layout
from ..nlp.solution import Solution, solve
from ..problem.problem import Problem

#: The figures the paper's offset layout was tuned for (smaller is better), and their labels.
FIGURES = (
    ("max_toe_change", "max |toe change| over ±60 mm at rack 0 [deg]"),
    ("camber_rms_deviation", "RMS deviation of body camber from the zero-offset curve, rack 0 [deg]"),
    ("roll_centre_shift", "static kinematic roll-centre height shift from zero offset [mm]"),
    ("swing_arm_angle_change", "change of the side-view swing-arm angle from zero offset [deg]"),
)
LABELS = ("zero offset", "offset (paper)", "offset (dwbopt)")
#: Where a study's result folder keeps the solve, named in its comparison.
SOLUTION_FOLDER = "redesign"


@dataclass(frozen=True)
class Study:
    name: str
    problem: Problem
    reference: Layout       # the behaviour to keep
    paper: Layout           # the hand-tuned layout to match or beat
    description: str = ""
    source: str = ""


@dataclass
class StudyResult:
    study: Study
    solution: Solution
    comparison: Comparison              # zero offset, the paper's offset, dwbopt's offset
    verdicts: dict[str, bool]           # dwbopt at least as good as the paper, per figure
    camber_spread: tuple[float, float]  # (at equal steer angle, at equal rack stroke) [deg]

    @property
    def worse(self) -> list[str]:
        """Labels of the figures on which dwbopt's layout is worse than the paper's."""
        return [label for key, label in FIGURES if not self.verdicts[key]]

    @property
    def verified(self) -> bool:
        return self.solution.verified and not self.worse


def camber_spread(items: list[Compared]) -> tuple[float, float]:
    """Largest camber difference between layouts at equal steer angle and at equal rack stroke
    (θ_L = 0, over the steer range all layouts reach): the finding of the paper's Fig. 16."""
    lo = max(c.steering["steer_angle"].min() for c in items)
    hi = min(c.steering["steer_angle"].max() for c in items)
    steer = np.linspace(lo, hi, 200)
    by_steer = [np.interp(steer, np.sort(c.steering["steer_angle"]),
                          c.steering["camber"][np.argsort(c.steering["steer_angle"])]) for c in items]
    by_rack = [c.steering["camber"] for c in items]
    return (float(np.max(np.ptp(np.array(by_steer), axis=0))),
            float(np.max(np.ptp(np.array(by_rack), axis=0))))


def compare_with_paper(study: Study, solution: Solution) -> StudyResult:
    """The three layouts side by side, and dwbopt's verdict against the paper per figure."""
    items = [compared(study.reference, LABELS[0]), compared(study.paper, LABELS[1]),
             compared(solution.layout.replace(source=f"{SOLUTION_FOLDER}/solution.yaml"), LABELS[2])]
    comparison = Comparison(items, [metrics(c, items[0]) for c in items])
    m_paper, m_ours = comparison.metrics[1:]
    verdicts = {key: m_ours[key] <= m_paper[key] for key, _ in FIGURES}
    return StudyResult(study, solution, comparison, verdicts, camber_spread(items))


def run_study(study: Study) -> StudyResult:
    """Solve the study's problem and compare the result with the paper's layouts."""
    return compare_with_paper(study, solve(study.problem))
