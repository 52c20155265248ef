"""The whole car in the reports: ``car.csv`` (every wheel at every car state), the car
quantities at the design attitude (``car_quantities.csv`` and a table), and ``car_roll.png``."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from ..analysis.car import CAR_STATES, WHEELS, CarStates
from ..characteristics.catalogue import CAR_BY_NAME
from ..io import tables
from ..model.car import CAR_AXLES, Car
from ..studies.car import CarExploration, CarFront, CarOutcome, free_names, free_vector
from . import render
from .document import (
    Bullets,
    Column,
    Document,
    Figure,
    Paragraph,
    Section,
    Table,
    render_markdown,
)
from .html import write_html
from .plots import plain_log_ticks

UNITS = {"heave": "mm", "pitch": "deg", "roll": "deg", "rack": "mm"}


def car_section(car: Car, rates: dict[str, float]) -> Section:
    """The car's data: wheelbase, masses, tyres, each axle's spring and bar rates."""
    m = car.masses
    table = Table([Column("item"), Column("value", numeric=True), Column("unit")])
    for label, value, unit in (
            ("front axle", car.front.name, ""), ("rear axle", car.rear.name, ""),
            ("wheelbase", f"{car.wheelbase:g}", "mm"), ("sprung mass", f"{m.sprung:g}", "kg"),
            ("sprung centre of gravity height", f"{m.cg_height:g}", "mm"),
            ("sprung centre of gravity behind the front axle", f"{m.cg_to_front_axle:g}", "mm"),
            ("unsprung mass per corner, front / rear", f"{m.unsprung_front:g} / "
             f"{m.unsprung_rear:g}", "kg"),
            ("tyre rate, front / rear", f"{car.tyre_rate_front:g} / {car.tyre_rate_rear:g}", "N/mm"),
            ("spring rate, front / rear", " / ".join(f"{rates[f'{a}_spring_rate']:.4g}"
                                                     for a in CAR_AXLES), "N/mm"),
            ("anti-roll bar rate, front / rear", " / ".join(f"{rates[f'{a}_bar_rate']:.4g}"
                                                            for a in CAR_AXLES), "N·mm/deg"),
            ("brake share at the front", f"{car.front_brake_fraction:g}", ""),
            ("drive share at the front", f"{car.front_drive_fraction:g}", ""),
            ("whole car's centre of gravity height", f"{car.cg_height:.1f}", "mm")):
        table.add(label, value, unit)
    section = Section("The car")
    section.blocks.append(table)
    return section


def quantities_table(columns: dict[str, dict[str, float]]) -> Table:
    """The car quantities, one column per layout (``columns``: label → values)."""
    table = Table([Column("quantity"), *(Column(label, numeric=True) for label in columns),
                   Column("unit"), Column("what")])
    first = next(iter(columns.values()))
    for name in first:
        q = CAR_BY_NAME[name]
        cells = [_number(v[name]) for v in columns.values()]
        table.add(name, *cells, q.unit_text, q.description)
    return table


def _number(v: float) -> str:
    return "undefined" if not np.isfinite(v) else f"{v:.4g}"


def _alone(states: dict[str, np.ndarray], key: str) -> np.ndarray:
    """The states where only ``key`` differs from zero (its sweep alone), in its order."""
    others = np.all([states[k] == 0 for k in CAR_STATES if k != key], axis=0)
    idx = np.flatnonzero(others)
    return idx[np.argsort(states[key][idx], kind="stable")]


def states_section(result: CarStates) -> Section:
    """Each car state alone (the others at zero): the wheels' strokes and ground cambers."""
    section = Section("Car states")
    section.blocks.append(Paragraph(
        f"{result.n} car states, every combination of the heaves, pitches, rolls and rack "
        "strokes, in `car.csv`: each wheel's stroke, steer angle (to the left), toe, camber to "
        "the body and to the ground, its contact point in the car frame, and each axle's roll "
        "centre at the state. Heave is the body's travel towards the ground (bump positive), "
        "roll positive with the left side up (a left turn), pitch positive nose down (braking), "
        "about the sprung centre of gravity's station. Below, each state alone."))
    table = Table([Column("state"), *(Column(f"{w} stroke", "mm", True) for *_, w in WHEELS),
                   *(Column(f"{w} ground camber", "deg", True) for *_, w in WHEELS),
                   Column("front roll centre", "mm", True), Column("rear roll centre", "mm", True)])
    for key in CAR_STATES:
        for i in _alone(result.states, key):
            if key != "heave" and result.states[key][i] == 0:
                continue     # the design state, once (under heave)
            table.add(f"{key} {result.states[key][i]:g} {UNITS[key]}",
                      *(f"{result.wheels[w]['wheel_stroke'][i]:.3f}" for *_, w in WHEELS),
                      *(f"{result.wheels[w]['ground_camber'][i]:.3f}" for *_, w in WHEELS),
                      *(f"{result.axles[a]['roll_centre_height'][i]:.2f}" for a in CAR_AXLES))
    section.blocks.append(table)
    if result.failures:
        section.blocks.append(Paragraph(f"{len(result.failures)} car states where a wheel cannot "
                                        "reach the ground: " + "; ".join(result.failures[:10])))
    return section


def roll_figure(result: CarStates, path: Path) -> None:
    """Each wheel's camber to the ground and each axle's steer against the roll (alone)."""
    idx = _alone(result.states, "roll")
    roll = result.states["roll"][idx]
    fig = render.figure(figsize=(10.6, 4.4), dpi=110)
    fig.subplots_adjust(left=0.08, right=0.97, bottom=0.27, top=0.88, wspace=0.3)
    fig.suptitle(f"{result.car.name}: the car in roll")
    camber, steer = fig.add_subplot(1, 2, 1), fig.add_subplot(1, 2, 2)
    colours = {"front": "#1f4e99", "rear": "#c0392b"}
    for axle, side, short in WHEELS:
        camber.plot(roll, result.wheels[short]["ground_camber"][idx], color=colours[axle],
                    linestyle="-" if side == "left" else "--", label=f"{axle} {side}")
    for axle in CAR_AXLES:
        steer.plot(roll, result.axles[axle]["steer_angle"][idx], color=colours[axle],
                   label=f"{axle} axle, mean")
    for ax in (camber, steer):
        ax.grid(True, color="#dddddd", linewidth=0.6)
        ax.set_xlabel("body roll [deg] (left side up +, a left turn)")
        ax.legend(fontsize=7, frameon=False, loc="upper center", bbox_to_anchor=(0.5, -0.16),
                  ncol=4)
    camber.set_ylabel("camber to the ground [deg] (top outward +)")
    steer.set_ylabel("steer angle [deg] (to the left +)")
    render.save(fig, path, pil_kwargs={"compress_level": 3})


def write_car_analysis(car: Car, values: dict[str, float], rates: dict[str, float],
                       result: CarStates, folder: Path, plots: bool = True) -> None:
    """``car.csv``, ``car_quantities.csv``, ``car.md`` and (with ``plots`` and a roll sweep)
    ``car_roll.png`` into ``folder``."""
    table = result.table()
    tables.write_table(folder / "car.csv", table, [(c, c) for c in table])
    with open(folder / "car_quantities.csv", "w", encoding="utf-8") as fh:
        fh.write("quantity,unit,value\n")
        for name, v in values.items():
            fh.write(f"{name},{CAR_BY_NAME[name].unit},{v:.10g}\n")
    doc = Document(f"{car.name}: the whole car")
    if car.description:
        doc.blocks.append(Paragraph(car.description))
    doc.blocks.append(car_section(car, rates))
    quantities = doc.section("Car quantities at the design attitude")
    quantities.blocks += [Paragraph(
        "The quasi-static model of `dwbopt.characteristics.car` on each axle's exact kinematic "
        "rates at design (the README defines every formula); per g of lateral acceleration."),
        quantities_table({"value": values})]
    doc.blocks.append(states_section(result))
    drawn = plots and len(_alone(result.states, "roll")) > 1
    if drawn:
        render.job(roll_figure, result, folder / "car_roll.png")
        doc.blocks.append(Figure("car_roll.png", "Each wheel's camber to the ground and each "
                                 "axle's mean steer against the body's roll"))
    (folder / "car.md").write_text(render_markdown(doc), encoding="utf-8")


def _bounds(lower: float | None, upper: float | None) -> str:
    return f"{'−∞' if lower is None else f'{lower:g}'} … {'∞' if upper is None else f'{upper:g}'}"


def car_solution_document(outcome: CarOutcome) -> Document:
    """The report of a car solve: status, the car's rates, targets, limits and quantities, and
    where each axle's own report is."""
    problem = outcome.problem
    doc = Document(f"{problem.name}: the car designed")
    if problem.description:
        doc.blocks.append(Paragraph(problem.description))
    verdict = "verified" if outcome.verified else "NOT verified"
    doc.blocks.append(Paragraph(
        f"{outcome.message}; {outcome.iterations} iterations; objective "
        f"{outcome.objective:.6g} (both axles' targets and the car's). {verdict}: each axle "
        "re-analysed on its grid "
        f"(front {outcome.axles['front'].solution.recheck_difference:.2g}, rear "
        f"{outcome.axles['rear'].solution.recheck_difference:.2g}) and the car quantities of the "
        "solved car recomputed by the analysis path: largest relative difference "
        + (f"{outcome.recheck_difference:.2g}" if not outcome.recheck_failure
           else f"none ({outcome.recheck_failure})") + "."))
    if problem.rates:
        section = doc.section("The car's free rates")
        table = Table([Column("rate"), Column("start", numeric=True),
                       Column("solution", numeric=True), Column("box"), Column("unit")])
        for r in problem.rates:
            table.add(r.name, f"{problem.rate_start(r):.5g}", f"{outcome.rates[r.name]:.5g}",
                      _bounds(r.lower, r.upper), r.unit)
        section.blocks.append(table)
    solved = outcome.values or outcome.nlp_values
    if problem.targets:
        section = doc.section("Car targets")
        table = Table([Column("quantity"), Column("target", numeric=True),
                       Column("start", numeric=True), Column("solution", numeric=True),
                       Column("weight", numeric=True), Column("unit")])
        for t in problem.targets:
            table.add(t.quantity, f"{t.target:g}", _number(outcome.start_values[t.quantity]),
                      _number(solved[t.quantity]), f"{t.weight:g}", CAR_BY_NAME[t.quantity].unit_text)
        section.blocks.append(table)
    if problem.constraints:
        section = doc.section("Car hard limits")
        table = Table([Column("quantity"), Column("limits"), Column("start", numeric=True),
                       Column("solution", numeric=True), Column("holds"), Column("unit")])
        for i, c in enumerate(problem.constraints):
            value, ok = outcome.constraint_state(i)
            table.add(c.quantity, _bounds(c.lower, c.upper), _number(outcome.start_values[c.quantity]),
                      _number(value), "yes" if ok else "NO", CAR_BY_NAME[c.quantity].unit_text)
        section.blocks.append(table)
    section = doc.section("Car quantities at the design attitude")
    section.blocks.append(quantities_table({"start": outcome.start_values, "solution": solved}))
    section = doc.section("The axles")
    items = []
    for axle in CAR_AXLES:
        s = outcome.axles[axle].solution
        items.append(f"{axle}: {s.problem.name}, {len(s.problem.free)} free coordinates, its "
                     f"targets' objective {s.objective:.6g} at the solution; "
                     f"`{axle}.yaml` is its solved layout (the car's rates in it) and `{axle}/` "
                     "its full report.")
    section.blocks += [Bullets(items), Paragraph(
        "`car.yaml` is the solved car: `dwbopt analyze car.yaml` analyses it again.")]
    return doc


def write_car_solution(outcome: CarOutcome, folder: Path, plots: bool = True) -> None:
    """Everything a car solve produces, into ``folder``."""
    from ..io.car_file import car_yaml
    from ..io.layout_file import layout_yaml
    from .solve import solution_header, write_solution

    with render.in_parallel():
        for axle in CAR_AXLES:
            sub = folder / axle
            sub.mkdir()
            write_solution(outcome.axles[axle], sub, plots)
            s = outcome.axles[axle].solution
            (folder / f"{axle}.yaml").write_text(solution_header(s) + layout_yaml(s.layout),
                                                 encoding="utf-8")
        header = (f"# Solved by dwbopt from {outcome.problem.source or outcome.problem.name}: "
                  f"{outcome.message}\n" if outcome.verified else
                  f"# NOT SOLVED: dwbopt's last iterate for {outcome.problem.name} "
                  f"({outcome.message}); see report.md\n")
        car = outcome.car.replace(name=outcome.problem.name)
        (folder / "car.yaml").write_text(car_yaml(car, "front.yaml", "rear.yaml", header),
                                         encoding="utf-8")
        with open(folder / "car_quantities.csv", "w", encoding="utf-8") as fh:
            fh.write("quantity,unit,start,solution,nlp\n")
            solved = outcome.values or outcome.nlp_values
            for name in outcome.nlp_values:
                fh.write(f"{name},{CAR_BY_NAME[name].unit},{outcome.start_values[name]:.10g},"
                         f"{solved[name]:.10g},{outcome.nlp_values[name]:.10g}\n")
        doc = car_solution_document(outcome)
        (folder / "report.md").write_text(render_markdown(doc), encoding="utf-8")
    write_html(doc, folder)


def car_exploration_document(e: CarExploration) -> Document:
    """The report of a car multistart."""
    problem = e.problem
    n = len(e.outcomes)
    doc = Document(f"{problem.name}: the car's design space from {n} starts")
    doc.blocks.append(Paragraph(
        f"The car problem's own start and {n - 1} scrambled-Sobol starts inside the box of every "
        f"free coordinate of both axles and every free rate (seed {e.seed}), each solved by "
        f"IPOPT with the car NLP its worker built once, on {e.workers}: {e.seconds:.2f} s for the "
        f"starts after {e.startup_seconds:.2f} s to start the cluster. Starts reach the same "
        "optimum by the rule of `dwbopt explore` (the same limits active, of either axle or of "
        "the car, and the same objective or coordinates); each optimum is solved again from its "
        "best start and re-checked as `dwbopt solve` re-checks a car."))
    table = Table([Column("optimum"), Column("objective", numeric=True),
                   Column("starts", numeric=True), Column("re-verified")])
    for k, opt in enumerate(e.optima):
        table.add(str(k + 1), f"{opt.objective:.9g}", str(len(opt.members)),
                  "yes" if opt.verified else f"**no**: {opt.check}")
    doc.section("Distinct optima (best first)").blocks.append(
        table if e.optima else Paragraph("No start converged."))
    if e.optima:
        names = free_names(problem)
        own = free_vector(problem)[0]
        free = Table([Column("free value"), Column("start", numeric=True)]
                     + [Column(f"optimum {k + 1}", numeric=True) for k in range(min(len(e.optima), 5))])
        for j, name in enumerate(names):
            free.add(name, f"{own[j]:.5g}", *(f"{opt.solution[j]:.5g}" for opt in e.optima[:5]))
        doc.section("Free values at each optimum").blocks.append(free)
    failures = e.failures()
    doc.section("Starts that did not converge, by IPOPT status").blocks.append(
        Bullets([f"{s}: {c}" for s, c in sorted(failures.items(), key=lambda kv: -kv[1])])
        if failures else Paragraph("None."))
    if e.best is not None:
        doc.blocks.append(Paragraph("`best/` holds the best optimum's full car solve, as "
                                    f"`dwbopt solve` writes it: {e.best.message}."))
    return doc


def write_car_exploration(e: CarExploration, folder: Path, plots: bool = True) -> None:
    """``starts.csv`` (every start: status, objective, optimum, free values), ``report.md``
    and, where an optimum verified, ``best/``."""
    names = free_names(e.problem)
    with open(folder / "starts.csv", "w", encoding="utf-8", newline="") as fh:
        writer = csv.writer(fh)
        writer.writerow(["start", "status", "objective", "iterations", "optimum", *names])
        for o in e.outcomes:
            writer.writerow([o.index, o.status, f"{o.objective:.10g}", o.iterations,
                             e.which.get(o.index, -1) + 1 if o.success else "",
                             *(f"{v:.10g}" for v in o.solution)])
    if e.best is not None:
        (folder / "best").mkdir()
        write_car_solution(e.best, folder / "best", plots)
    doc = car_exploration_document(e)
    (folder / "report.md").write_text(render_markdown(doc), encoding="utf-8")
    write_html(doc, folder)


def car_front_document(front: CarFront) -> Document:
    """The report of a car's Pareto front."""
    problem, (a, b) = front.problem, front.between
    doc = Document(f"{problem.name}: the car's Pareto front between {a} and {b}")
    doc.blocks.append(Paragraph(
        f"Minimise the targets of group {a} (of both axles and the car) with those of group {b} "
        f"held at or below ε, for {len(front.points)} values of ε from {b}'s own minimum to its "
        f"value at {a}'s minimum, in {front.seconds:.2f} s; each point warm-started from its "
        "neighbour and re-checked as `dwbopt solve` re-checks a car. A goal is its targets' "
        "share of the objective, weight × (value − target)² summed (each axle's as its problem "
        "normalises it). The price is −d goal A / d ε, what one more unit of goal B buys in A. "
        f"The start: goal {a} {front.start[0]:.6g}, goal {b} {front.start[1]:.6g}."))
    names = free_names(problem)
    rates = [(j, n) for j, n in enumerate(names) if n in {r.name for r in problem.rates}]
    table = Table([Column("point"), Column("ε", numeric=True), Column(f"goal {a}", numeric=True),
                   Column(f"goal {b}", numeric=True), Column("price", numeric=True),
                   *(Column(n, numeric=True) for _, n in rates), Column("kept")])
    for p in front.points:
        state = ("yes" if p.kept else "dominated" if p.verified else f"no: {p.message}")
        table.add(str(p.index), f"{p.epsilon:.5g}", f"{p.goal_a:.6g}", f"{p.goal_b:.6g}",
                  f"{p.price:.4g}", *(f"{p.free[j]:.5g}" for j, _ in rates), state)
    doc.section("The front").blocks += [table, Paragraph(
        "`front.csv` has every point's free values (both axles' coordinates and the car's "
        "rates).")]
    return doc


def front_figure(front: CarFront, path: Path) -> None:
    """Goal A against goal B, the kept points joined, the start marked."""
    a, b = front.between
    fig = render.figure(figsize=(7.4, 4.8), dpi=110)
    fig.subplots_adjust(left=0.15, right=0.97, bottom=0.13, top=0.9)
    ax = fig.add_subplot(1, 1, 1)
    kept = front.kept
    ax.plot([p.goal_b for p in kept], [p.goal_a for p in kept], color="#1f4e99", marker="o",
            markersize=4, label="front")
    ax.plot([front.start[1]], [front.start[0]], linestyle="none", marker="s", color="#c0392b",
            label="start")
    positive = [p.goal_a for p in kept if p.goal_a > 0] + [front.start[0]]
    if positive and max(positive) / min(positive) > 100:
        ax.set_yscale("log")
    ax.set_xlabel(f"goal {b}: its targets' share of the objective")
    ax.set_ylabel(f"goal {a}: its targets' share")
    plain_log_ticks(ax)
    ax.grid(True, color="#dddddd", linewidth=0.6)
    ax.legend(fontsize=8, frameon=False)
    fig.suptitle(f"{front.problem.name}: Pareto front")
    render.save(fig, path, pil_kwargs={"compress_level": 3})


def write_car_front(front: CarFront, folder: Path, plots: bool = True) -> None:
    """``front.csv``, ``report.md`` and (with ``plots``) ``front.png``."""
    names = free_names(front.problem)
    with open(folder / "front.csv", "w", encoding="utf-8", newline="") as fh:
        writer = csv.writer(fh)
        writer.writerow(["point", "epsilon", "status", "verified", "dominated", "goal_a",
                         "goal_b", "price", *names])
        for p in front.points:
            writer.writerow([p.index, f"{p.epsilon:.10g}", p.status, p.verified, p.dominated,
                             f"{p.goal_a:.10g}", f"{p.goal_b:.10g}", f"{p.price:.10g}",
                             *(f"{v:.10g}" for v in p.free)])
    doc = car_front_document(front)
    with render.in_parallel():
        if plots and front.kept:
            render.job(front_figure, front, folder / "front.png")
            doc.blocks.append(Figure("front.png", "the car's Pareto front"))
        (folder / "report.md").write_text(render_markdown(doc), encoding="utf-8")
    write_html(doc, folder)
