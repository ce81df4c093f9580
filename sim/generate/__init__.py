"""World generators: random stores and tabletops nobody tuned for, each with
orders set up in known situations and their ground truth.

    >>> from sim.generate import generate_store
    >>> world = generate_store(7)
    >>> world.scene.robot.model, world.orders[0].situation in SITUATIONS
    ('mobile_panda', True)

The same seed gives the same world (``numpy.random.Generator`` only). ``world.data`` is
the scene as a dict (``world.to_yaml()`` for a scene file); ``world.scene`` is it validated.
"""

from sim.generate.common import CAUSES, SHIPPED_IDS, SITUATIONS, GeneratedWorld, GeneratorError, Order
from sim.generate.store import generate_store
from sim.generate.tabletop import TABLETOP_SITUATIONS, generate_tabletop

__all__ = ["CAUSES", "SHIPPED_IDS", "SITUATIONS", "TABLETOP_SITUATIONS", "GeneratedWorld", "GeneratorError", "Order",
           "generate_store", "generate_tabletop"]
