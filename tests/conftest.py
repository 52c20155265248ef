from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from dwbopt.io.examples import example
from dwbopt.io.layout_file import read_layout
from dwbopt.model.layout import Layout


@pytest.fixture(scope="session")
def repo_root() -> Path:
    return Path(__file__).resolve().parent.parent


@pytest.fixture(scope="session")
def offset() -> Layout:
    """The paper's hand-tuned offset-caster layout."""
    return read_layout(example("mori2014_offset.yaml"))


@pytest.fixture(scope="session")
def zero_offset() -> Layout:
    """The paper's zero-offset reference layout."""
    return read_layout(example("mori2014_zero_offset.yaml"))


def perturbed(layout: Layout, seed: int, spread: float = 12.0) -> Layout:
    """The layout with every hardpoint moved by up to ±spread mm and new static angles."""
    rng = np.random.default_rng(seed)
    hp = {k: v + rng.uniform(-spread, spread, 3) for k, v in layout.hardpoints.items()}
    return Layout(f"{layout.name}-perturbed-{seed}", hp, layout.spindle_length + rng.uniform(-10, 10),
                  rng.uniform(-0.5, 0.5), layout.static_camber + rng.uniform(-1, 1),
                  layout.tire_radius + rng.uniform(-15, 15))


@pytest.fixture(scope="session")
def random_layouts(offset: Layout) -> list[Layout]:
    return [perturbed(offset, seed) for seed in range(4)]


# Compiling is on, as on a user's path: a structure the cache has not seen is solved
# uncompiled while it compiles in the background; later runs load it from the cache.
