"""The bench's compliance row: the wheel's compliance quantities (:mod:`dwbopt.analysis.
compliance`) at many analysed states, in CasADi's VM (what ``dwbopt analyze --cases`` runs) and
folded and JIT-compiled on two threads, with the largest difference between the two."""

from __future__ import annotations

import functools

import numpy as np

from ..analysis.analyze import analyze_points
from ..analysis.compliance import compliance_function, folded_compliance_function
from ..analysis.forward import compiler_available
from ..analysis.functions import on_numpy
from ..analysis.loads import carriers
from ..characteristics.catalogue import COMPLIANCE_NAMES
from ..io.examples import example
from ..io.layout_file import read_layout
from .timing import median_time

#: The bushed corner the bench times (a five-link: no closed form).
COMPLIANCE_LAYOUT = "five_link_rear_bushed.yaml"


def bench_compliance(n_states: int, repeats: int = 5) -> dict:
    """Compliant states per second at ``n_states`` random analysed states (stroke ±40 mm)."""
    layout = read_layout(example(COMPLIANCE_LAYOUT))
    rng = np.random.default_rng(6)
    a = analyze_points(layout, np.zeros(n_states), strokes=rng.uniform(-40.0, 40.0, n_states))
    n = a.q.shape[1]
    f = compliance_function(layout.mechanism, carriers(layout), layout.compliance).map(n)
    params = layout.params()

    def vm() -> np.ndarray:
        return np.asarray(f(params, a.q, a.rack[None, :])[0])

    out = {"layout": COMPLIANCE_LAYOUT, "states": n, "vm_states_per_s": n / median_time(vm, repeats)}
    if compiler_available():
        fast = folded_compliance_function(layout, n)
        run = functools.partial(on_numpy, fast, a.q, a.rack[None, :])
        out |= {"compiled_states_per_s": n / median_time(run, repeats),
                "max_difference": float(np.abs(run() - vm()).max())}
    return out


def compliance_markdown(row: dict) -> list[str]:
    """The bench report's lines for the compliance row."""
    fast = row.get("compiled_states_per_s")
    return ["", "## Compliance (`dwbopt analyze --cases`: the wheel's K&C quantities at a state)",
            "", f"The {len(COMPLIANCE_NAMES)} compliance quantities of `{row['layout']}` (six "
            "bushings, a compliant tie rod) at random analysed states: the statics' "
            "complementary energy and its Hessian per state, in CasADi's VM and with the "
            "layout folded in, JIT-compiled (-O3) on 2 threads. Goal: ≥ 100 k compliant "
            "states/s.", "",
            "| states | VM: states/s | compiled: states/s | speed-up | largest difference |",
            "|---:|---:|---:|---:|---:|",
            f"| {row['states']} | {row['vm_states_per_s']:,.0f} | "
            + (f"{fast:,.0f} | ×{fast / row['vm_states_per_s']:.1f} | {row['max_difference']:.2g} |"
               if fast else "— | — | — |")]
