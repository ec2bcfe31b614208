"""``tendril-sweep``: the tendril (curve IV) on seven rods of eq. 21 (paper Fig. 9).

Young's modulus runs from 5e7 to 5e9 Pa uniformly in log space (eq. 21, N_Y = 7), so that with
r = 1 mm, rho = 1000 kg/m^3 and dl = 1 cm the governing number dl/L_gb falls from 0.1162 to
0.0250. Instance ``E<i>`` is the i-th modulus. The target is the same 101-node tendril as in
``paper-special`` (see there for how eq. 20 is read); the stability certificate decides
``feasible``. It fails for i = 1..3 (dl/L_gb >= 0.0696: no rod holds the tendril); at i = 4
(0.0539) the tendril is a stable equilibrium that the loaded rod does not reach; from i = 5
(0.0418) on it is reached, which is where the paper reports errors of about 5e-5.
"""

from __future__ import annotations

from rodbench.benchmark.family import ProblemFamily, register_family
from rodbench.benchmark.problem import Problem
from rodbench.paper.rods import eq21_youngs_moduli
from rodbench.problems._common import special_problem

FAMILY = "tendril-sweep"
YOUNGS_MODULI = eq21_youngs_moduli()


@register_family
class TendrilSweep(ProblemFamily):
    """``tendril-sweep``: the tendril (curve IV) on seven rods of eq. 21 (paper Fig. 9)."""

    name = FAMILY
    description = 'the tendril (curve IV) on seven rods of eq. 21 (paper Fig. 9).'

    def instances(self) -> list[str]:
        return [f"E{i}" for i in range(1, YOUNGS_MODULI.size + 1)]

    def build(self, instance: str, seed: int) -> Problem:
        """Tendril on the rod ``E<i>``; the seed is recorded but the instances are fixed."""
        youngs_modulus = float(YOUNGS_MODULI[int(instance[1:]) - 1])
        return special_problem(FAMILY, instance, seed, "tendril", youngs_modulus, "Fig. 9, eq. 21")
