"""The quantities a problem asks for beyond the catalogue's, added to an analysis of a layout
on its grid: the loads (:mod:`.loads`), the packaging (:mod:`dwbopt.analysis.clearance`) and
the compliance (:mod:`.compliance`)."""

from __future__ import annotations

from ..analysis.analyze import Analysis
from ..analysis.clearance import with_problem_values
from ..model.layout import Layout
from ..problem.problem import Problem
from .compliance import with_compliance_values
from .loads import with_load_values


def with_problem_quantities(problem: Problem, layout: Layout, analysis: Analysis) -> Analysis:
    """``analysis`` of ``layout`` on the problem's grid with its load, packaging and compliance
    quantities."""
    analysis = with_problem_values(problem, layout, with_load_values(problem, layout, analysis))
    return with_compliance_values(problem, layout, analysis)
