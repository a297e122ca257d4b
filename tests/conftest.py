import os
from pathlib import Path

import pytest
from hypothesis import HealthCheck, settings

from oracle import IN_CI

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = ROOT / "examples"

# Two cores and several suites: keep property tests bounded.
settings.register_profile("default", max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
# CI (CI=true, as GitHub Actions and most services set it) runs the same examples every time: a
# red run is a bug that reproduces, never a draw. Each property's own @settings inherit this.
settings.register_profile("ci", parent=settings.get_profile("default"), derandomize=True, database=None)
settings.register_profile("thorough", max_examples=600, deadline=None)


def _profile() -> str:
    if "HYPOTHESIS_PROFILE" in os.environ:
        return os.environ["HYPOTHESIS_PROFILE"]
    return "ci" if IN_CI else "default"


settings.load_profile(_profile())


@pytest.fixture
def examples_dir() -> Path:
    return EXAMPLES
