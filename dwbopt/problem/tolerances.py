"""Manufacturing tolerances on the hardpoints (± mm per coordinate) and on bushings' rates
(± N/mm per ``bushings.PICKUP.radial`` or ``.axial``; a file may give them in per cent of the
rate), and a distribution.

``uniform``: each coordinate anywhere within ±t (σ = t/√3); ``normal``: ±t is 3σ.  Plain data,
validated when made; sampling is reproducible from a seed.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np

from ..errors import ProblemError
from ..model.parameters import AXES, CORNER, POINT_NAMES, is_rate

DISTRIBUTIONS = ("uniform", "normal")
#: How a robust constraint takes the tolerance stack: the linear worst case over the tolerance
#: box, Σ|∂c/∂p_i|·t_i, or three standard deviations of the linear stack, 3·√Σ(∂c/∂p_i·σ_i)².
STACKS = ("worst_case", "rss")


@dataclass(frozen=True, eq=False)
class Tolerances:
    """``values``: ``point.axis`` → ±mm (every coordinate of a point given as ``point``)."""

    values: Mapping[str, float]
    distribution: str = "uniform"

    def __post_init__(self) -> None:
        expanded: dict[str, float] = {}
        for key, value in dict(self.values).items():
            rate = is_rate(key)
            names = [f"{key}.{a}" for a in AXES] if "." not in key else [key]
            point = key.split(".")[0]
            if not rate and (point not in POINT_NAMES
                             or ("." in key and key.split(".")[1] not in AXES)):
                raise ProblemError(("tolerances", key), "is not a hardpoint, a coordinate "
                                   "point.axis or a bushing's rate bushings.PICKUP.radial|axial")
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0):
                raise ProblemError(("tolerances", key), f"expected a tolerance ≥ 0 in mm, got {value!r}")
            for name in names:
                expanded[name] = float(value)
        if not any(v > 0 for v in expanded.values()):
            raise ProblemError(("tolerances",), "gives no tolerance above zero")
        if self.distribution not in DISTRIBUTIONS:
            raise ProblemError(("distribution",), f"'{self.distribution}' is not one of "
                               f"{', '.join(DISTRIBUTIONS)}")
        object.__setattr__(self, "values", MappingProxyType(
            {k: v for k, v in sorted(expanded.items(), key=lambda kv: CORNER.index(kv[0])) if v > 0}))

    def __reduce__(self):
        return (Tolerances, (dict(self.values), self.distribution))

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(self.values)

    @property
    def indices(self) -> np.ndarray:
        """Their entries in the model's parameter vector."""
        return np.array([CORNER.index(n) for n in self.names], dtype=int)

    @property
    def plus_minus(self) -> np.ndarray:
        return np.array(list(self.values.values()))

    @property
    def sigma(self) -> np.ndarray:
        """Each coordinate's standard deviation: t/√3 (uniform) or t/3 (normal, ±t = 3σ)."""
        return self.plus_minus / (math.sqrt(3) if self.distribution == "uniform" else 3.0)

    def scaled(self, factor: float) -> Tolerances:
        return Tolerances({k: v * factor for k, v in self.values.items()}, self.distribution)

    def sample(self, n: int, seed: int) -> np.ndarray:
        """n × coordinates deviations (mm), reproducible from ``seed``."""
        rng = np.random.default_rng(seed)
        t = self.plus_minus
        if self.distribution == "uniform":
            return rng.uniform(-1.0, 1.0, (n, len(t))) * t
        return rng.standard_normal((n, len(t))) * (t / 3.0)
