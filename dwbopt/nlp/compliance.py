"""The wheel's compliance as quantities of the design NLP (``lateral_compliance_steer``, ...,
:data:`~dwbopt.characteristics.catalogue.COMPLIANCE_QUANTITIES`): targets and hard limits like
any characteristic, from the analysis' own expressions
(:func:`dwbopt.analysis.compliance.compliance_function`) on the NLP's states, so that their
derivatives are exact in both constructions and for every mechanism."""

from __future__ import annotations

from ..analysis.analyze import Analysis
from ..analysis.compliance import compliance_function, compliance_values
from ..analysis.loads import carriers
from ..characteristics.catalogue import COMPLIANCE_NAMES
from ..model.layout import Layout
from ..model.mechanisms import Mechanism
from ..problem.problem import Problem


def compliance_names(problem: Problem) -> tuple[str, ...]:
    """Every compliance quantity the problem's targets and constraints ask for, in order."""
    asked = [i.quantity for i in (*problem.targets, *problem.constraints)]
    return tuple(dict.fromkeys(n for n in asked if n in COMPLIANCE_NAMES))


def compliance_exprs(problem: Problem, mechanism: Mechanism, p, q, rack, names) -> dict:
    """Each compliance quantity of ``names`` at the state (p, q, rack) of ``mechanism``."""
    names = [n for n in names if n in COMPLIANCE_NAMES]
    if not names:
        return {}
    f = compliance_function(mechanism, carriers(problem.start), problem.start.compliance)
    values = f(p, q, rack)[0]
    return {n: values[COMPLIANCE_NAMES.index(n)] for n in names}


def with_compliance_values(problem: Problem, layout: Layout, analysis: Analysis) -> Analysis:
    """``analysis`` on the problem's grid with its compliance quantities (NaN where a state
    does not assemble)."""
    names = compliance_names(problem)
    if not names:
        return analysis
    analysis.put(compliance_values(layout, layout.mechanism, layout.params(), analysis.q,
                                   analysis.rack, names))
    return analysis
