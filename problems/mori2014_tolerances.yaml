# Manufacturing tolerances for the paper's corner (an example of dwbopt's own): every
# hardpoint within ±0.5 mm on each axis, the rack-end joint within ±0.3 mm, normally
# distributed with ± as 3σ.
description: ±0.5 mm on every hardpoint (±0.3 mm at the inner tie-rod joint), ± = 3σ
distribution: normal
tolerances:
  default: 0.5
  tie_rod_inner: 0.3
