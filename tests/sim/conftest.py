import pytest

from sim.world import SimWorld


@pytest.fixture
def grocery():
    with SimWorld("grocery", seed=0) as world:
        yield world
