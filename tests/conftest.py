import os

import pytest

os.environ.setdefault("MPLBACKEND", "Agg")


@pytest.fixture(scope="session")
def baseline():
    from parachute.presets import BASELINE

    return BASELINE


@pytest.fixture(scope="session")
def section4():
    """Baseline at the Section IV density, 1 kg/m^3, C_N_alpha = 0.015 /deg."""
    from parachute.presets import BASELINE

    return BASELINE.replace(density=1.0, cn_alpha=0.015)
