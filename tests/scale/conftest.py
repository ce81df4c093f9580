"""A local Ray with 2 CPUs shared by the scale tests of one module, shut down after it."""

from __future__ import annotations

import pytest


@pytest.fixture(scope="module")
def local_ray():
    import ray

    from knowplan.episodes import start_ray

    started = start_ray("auto", num_cpus=2)
    yield ray
    if started:
        ray.shutdown()
