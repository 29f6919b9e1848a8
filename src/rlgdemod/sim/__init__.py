"""A simulator of mechanically dithered RLGs with ground truth, and its named scenarios.

>>> from rlgdemod.sim import simulate
>>> simulate("static", seconds=0.5, seed=1).counts.shape
(2000,)
"""

from rlgdemod.sim.simulator import list_scenarios, simulate

__all__ = ["list_scenarios", "simulate"]
