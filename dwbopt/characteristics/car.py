"""Quantities of the whole car at its design attitude, in CasADi: the quasi-static model of
ride, roll and pitch built on each axle's exact kinematic rates.

Inputs are each axle's design corner's characteristics at design (``front``, ``rear``:
name → value, :data:`CAR_INPUTS`) and the car's data (:data:`CAR_PARAMETERS`); the axles are
mirror-symmetric.  The same expressions serve the car analysis and the car's design NLP.  Units:
mm, N, kg, degrees; stiffnesses in N·mm/deg inside, N·m/deg out; per g of lateral acceleration.

For each axle i (f, r), with T_i its design track, k_s its spring rate, MR_s the spring's motion
ratio, k_t a tyre's rate, k_b the bar's torsional rate (N·mm per degree of twist), r_φ = dψ/ds the
rate of the roll angle that keeps a wheel's contact point on the rolled ground (deg/mm, the
corner's ``roll_rate``: it holds the contact point's sideways travel too) and r_b the bar's twist
per mm of one wheel's stroke (the corner's ``arb_ratio``):

* wheel rate k_w = k_s·MR_s²; ride rate k_r = k_w·k_t/(k_w + k_t); ride frequency
  f = √(k_r / m_c)/(2π), m_c the sprung mass on one corner, m_s·b_i/(2·WB) (b_f = WB − a,
  b_r = a, a the sprung centre of gravity behind the front axle).
* roll stiffness of the springs K_s = (180/π)·2·k_w / r_φ² (the second derivative of the springs'
  energy ½·k_w·s² per wheel in roll, each wheel's stroke |s| = φ/r_φ), of the bar
  K_b = k_b·(2·r_b/r_φ)² (its twist 2·r_b/r_φ per degree of roll); K_i = K_s + K_b at the
  wheels, and K'_i = K_i·K_t/(K_i + K_t) in series with the tyres, K_t = k_t·T_i²/2·π/180.
* roll axis through the front and rear roll centres (heights z_f, z_r above the ground, each
  axle's kinematic roll centre in heave); its height under the sprung centre of gravity
  z_a = z_f + (z_r − z_f)·a/WB; roll moment arm h₁ = h_s − z_a.
* roll gradient dφ/dA_y = m_s·g·h₁ / (K'_f + K'_r − m_s·g·h₁·π/180) (deg/g; the denominator's
  last term is the sprung mass's own overturning as it rolls).
* lateral load transfer per g at axle i, ΔW_i·T_i = K'_i·dφ/dA_y (elastic, through the springs
  and bar) + m_s·g·(b_i/WB)·z_i (geometric, through the links at the roll centre) +
  2·m_u,i·g·h_u,i (the unsprung masses at their height h_u); the lateral load transfer
  distribution LLTD = 100·ΔW_f/(ΔW_f + ΔW_r) %, and each part's share of ΔW_f + ΔW_r.
* pitch centre: where the side-view lines through the front and rear contact points normal to
  their paths (dY_R/ds, dZ_R/ds) meet, its Y behind the front axle and height above the ground.
* the understeer gradient K = dδ/dA_y − L/R·d/dA_y (deg/g), positive understeer, as the sum of
  its parts (Gillespie, ch. 6; left turn, A_y > 0, the body rolling φ = dφ/dA_y·A_y):
  - the tyres: W_f/C_αf − W_r/C_αr, W_i the axle's static load (N), C_αi its two tyres'
    cornering stiffness (N/deg);
  - roll camber: (C_γf/C_αf·ε_γf − C_γr/C_αr·ε_γr)·dφ/dA_y, ε_γ the outer wheel's camber to
    the ground per degree of roll (the corner's ``roll_camber``, top outward +), C_γ the camber
    stiffness: a wheel leaning out of the turn loses camber thrust;
  - roll steer: (ε_r − ε_f)·dφ/dA_y, ε_i the axle's mean steer (to the left +) per degree of
    roll (left side up +), at design the corner's ``roll_steer``: front wheels steered into the
    turn by the roll, or rear wheels out of it, are oversteer;
  - lateral-force compliance steer: (ε_cr − ε_cf), ε_ci = c_i·W_i/2000 the axle's mean steer
    per g, c_i the corner's ``lateral_compliance_steer`` (deg/kN of inboard force at the contact
    patch: the outer wheel's force is inboard, the inner's outboard, so the mean is c·W/2);
    0 for an axle without a compliance block (rigid).
  The tyres' and roll camber's parts need the tyres' stiffnesses (``tyres:`` of the car file).
"""

from __future__ import annotations

import casadi as ca

from ..model.car import GRAVITY

DEG = 180.0 / ca.pi

#: Each axle's design-corner characteristics the car quantities are made of.
CAR_INPUTS = ("half_track", "roll_rate", "roll_centre_height", "spring_motion_ratio",
              "arb_ratio", "roll_steer", "roll_camber", "contact_point_y", "contact_point_z",
              "contact_y_rate", "contact_z_rate", "anti_dive", "anti_lift", "anti_squat",
              "lateral_compliance_steer")
#: Each axle's data (prefixed front_/rear_), then the car's.
AXLE_DATA = ("spring_rate", "bar_rate", "tyre_rate", "unsprung_mass", "unsprung_height",
             "offset_y", "offset_z", "axle_load", "cornering_stiffness", "camber_stiffness")
CAR_DATA = ("wheelbase", "sprung_mass", "cg_height", "cg_to_front_axle", "ground_z")
CAR_PARAMETERS = tuple(f"{a}_{d}" for a in ("front", "rear") for d in AXLE_DATA) + CAR_DATA


def _roll_stiffness(axle: dict, data: dict) -> dict[str, ca.SX]:
    """One axle's rates (see the module's text), N·mm/deg and N/mm."""
    wheel_rate = data["spring_rate"] * axle["spring_motion_ratio"] ** 2
    track = 2 * axle["half_track"]
    springs = DEG * 2 * wheel_rate / axle["roll_rate"] ** 2
    bar = data["bar_rate"] * (2 * axle["arb_ratio"] / axle["roll_rate"]) ** 2
    tyres = data["tyre_rate"] * track**2 / 2 / DEG
    suspension = springs + bar
    return {"wheel_rate": wheel_rate, "track": track, "springs": springs, "bar": bar,
            "suspension": suspension, "with_tyres": suspension * tyres / (suspension + tyres),
            "ride_rate": wheel_rate * data["tyre_rate"] / (wheel_rate + data["tyre_rate"])}


def car_exprs(front: dict, rear: dict, parameters: dict) -> dict[str, ca.SX]:
    """The car quantities (:data:`dwbopt.characteristics.catalogue.CAR_QUANTITY_NAMES`) from
    both axles' :data:`CAR_INPUTS` and the :data:`CAR_PARAMETERS` (``parameters``: name →
    value)."""
    wb, m_s = parameters["wheelbase"], parameters["sprung_mass"]
    h_s, a = parameters["cg_height"], parameters["cg_to_front_axle"]
    axles = {"front": front, "rear": rear}
    data = {k: {d: parameters[f"{k}_{d}"] for d in AXLE_DATA} for k in axles}
    share = {"front": (wb - a) / wb, "rear": a / wb}
    rates = {k: _roll_stiffness(axles[k], data[k]) for k in axles}
    z_f, z_r = front["roll_centre_height"], rear["roll_centre_height"]
    axis_at_cg = z_f + (z_r - z_f) * a / wb
    arm = h_s - axis_at_cg
    weight = m_s * GRAVITY                                   # N per g
    overturning = weight * arm / DEG
    roll_gradient = weight * arm / (rates["front"]["with_tyres"] + rates["rear"]["with_tyres"]
                                    - overturning)
    out: dict[str, ca.SX] = {}
    transfer = {}
    for k, axle in axles.items():
        r, d, track = rates[k], data[k], rates[k]["track"]
        corner_mass = m_s * share[k] / 2
        parts = {"elastic": r["with_tyres"] * roll_gradient / track,
                 "geometric": weight * share[k] * axle["roll_centre_height"] / track,
                 "unsprung": 2 * d["unsprung_mass"] * GRAVITY * d["unsprung_height"] / track}
        transfer[k] = parts
        out |= {f"{k}_roll_centre_height": axle["roll_centre_height"],
                f"{k}_wheel_rate": r["wheel_rate"], f"{k}_ride_rate": r["ride_rate"],
                f"{k}_ride_frequency": ca.sqrt(r["ride_rate"] * 1000 / corner_mass) / (2 * ca.pi),
                f"{k}_roll_stiffness_springs": r["springs"] / 1000,
                f"{k}_roll_stiffness_bar": r["bar"] / 1000,
                f"{k}_roll_stiffness": r["suspension"] / 1000,
                f"{k}_roll_stiffness_with_tyres": r["with_tyres"] / 1000,
                f"{k}_load_transfer": parts["elastic"] + parts["geometric"] + parts["unsprung"],
                **{f"{k}_load_transfer_{p}": v for p, v in parts.items()},
                f"{k}_roll_steer": axle["roll_steer"], f"{k}_roll_camber": axle["roll_camber"]}
    total = out["front_load_transfer"] + out["rear_load_transfer"]
    out |= {"roll_axis_height_at_cg": axis_at_cg, "roll_moment_arm": arm,
            "roll_axis_inclination": ca.atan((z_r - z_f) / wb) * DEG,
            "roll_gradient": roll_gradient,
            "roll_stiffness_distribution": 100 * rates["front"]["with_tyres"]
            / (rates["front"]["with_tyres"] + rates["rear"]["with_tyres"]),
            "lltd_front": 100 * out["front_load_transfer"] / total,
            **{f"lltd_front_{p}": 100 * transfer["front"][p] / total
               for p in ("elastic", "geometric", "unsprung")},
            **_understeer(axles, data, roll_gradient),
            "front_anti_dive": front["anti_dive"], "front_anti_lift": front["anti_lift"],
            "rear_anti_squat": rear["anti_squat"], "rear_anti_lift": rear["anti_lift"],
            **_pitch_centre(front, rear, data, parameters["ground_z"])}
    return out


def _understeer(axles: dict, data: dict, roll_gradient: ca.SX) -> dict[str, ca.SX]:
    """The understeer gradient's parts (deg/g; see the module's text)."""
    def part(per_axle) -> ca.SX:
        return per_axle("front") - per_axle("rear")
    # Each axle's slip angle per g: its load on its two tyres' cornering stiffness.
    tyres = part(lambda k: data[k]["axle_load"] / (2 * data[k]["cornering_stiffness"]))
    camber = part(lambda k: data[k]["camber_stiffness"] / data[k]["cornering_stiffness"]
                  * axles[k]["roll_camber"]) * roll_gradient
    roll_steer = -part(lambda k: axles[k]["roll_steer"]) * roll_gradient
    # Each wheel's toe change under its share of the axle's load per g, inboard on the outer
    # wheel and outboard on the inner: the mean steer c·W/2 (c per kN).
    compliance = -part(lambda k: axles[k]["lateral_compliance_steer"] * data[k]["axle_load"]
                       / 2000)
    return {"understeer_tyres": tyres, "understeer_roll_camber": camber,
            "understeer_roll_steer": roll_steer, "understeer_compliance_steer": compliance,
            "understeer_gradient": tyres + camber + roll_steer + compliance}


def _pitch_centre(front: dict, rear: dict, data: dict, ground_z: ca.SX) -> dict[str, ca.SX]:
    """The side-view lines n·P = n·R through both axles' contact points (car frame), met by
    Cramer's rule."""
    def line(axle: dict, offset: dict) -> tuple:
        y = axle["contact_point_y"] + offset["offset_y"]
        z = axle["contact_point_z"] + offset["offset_z"]
        a, b = axle["contact_y_rate"], axle["contact_z_rate"]
        return a, b, a * y + b * z
    a, b, e = line(front, data["front"])
    c, d, f = line(rear, data["rear"])
    det = a * d - b * c
    return {"pitch_centre_y": (e * d - b * f) / det,
            "pitch_centre_height": (a * f - e * c) / det - ground_z}
