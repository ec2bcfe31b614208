"""The named, versioned benchmark suites, and problems by name.

Families are plug-ins (:mod:`rodbench.benchmark.family`). A suite is a fixed list of ``(family,
instance, seed)``; a suite's version changes whenever its list or the generator of one of its
members changes, so results of one version stay comparable.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from rodbench.benchmark.family import family_registry, get_family
from rodbench.benchmark.problem import Problem
from rodbench.errors import InputError

SCENE_FAMILIES = ("tip-loaded", "tapered", "buoyant", "clamped-clamped", "clamped-pinned",
                  "magnetic")
"""The built-in families of scenes beyond a uniform rod under its own weight (docs/physics.md,
sections 10 and 14); only solvers that claim their scenes (:attr:`rodbench.benchmark.solver.Solver.
scenes`) run on them."""
BUILTIN_FAMILIES = (
    "random-smooth", "paper-special", "tendril-sweep", "hard", "noisy", "infeasible", "mismatch",
    "unreached", *SCENE_FAMILIES, "arcs", "spline", "paper-spaces", "thickness",
)
"""The families the suites draw on, in the order the suites and listings show them: every
shipped family but those of :data:`IN_NO_SUITE`."""

Member = tuple[str, str, int]

IN_NO_SUITE = ("self-contact",)
"""Shipped families in no suite: the targets of ``self-contact`` are for the self-contact check
of :func:`rodbench.design` (docs/physics.md, section 11), which no solver of the benchmark runs."""
SMOKE_LEAVES_OUT = ("unreached", *SCENE_FAMILIES, "arcs", "spline", "paper-spaces",
                    "thickness", *IN_NO_SUITE)
"""Shipped families without an instance in ``smoke`` (the main job's suite): no design reaches
the targets of ``unreached``, so every solver but the exact ones spends its whole time limit
on each, which would make the main job a sixth longer; the scene families have their own suite,
``scenes``; ``arcs``, ``spline``, ``paper-spaces`` and ``thickness`` are posed in design
spaces, which only some solvers search (suite ``make``); ``self-contact`` is in no suite
(:data:`IN_NO_SUITE`). ``full`` has all but ``self-contact``."""


@dataclass(frozen=True)
class Suite:
    """A named, versioned list of instances."""

    name: str
    version: int
    description: str
    members: tuple[Member, ...]

    @property
    def label(self) -> str:
        return f"{self.name}@v{self.version}"


def _all(family: str, seed: int = 0) -> tuple[Member, ...]:
    return tuple((family, instance, seed) for instance in get_family(family).instances())


_SMOKE = (
    ("random-smooth", "fig3-n33", 0),
    ("random-smooth", "00", 0),
    ("paper-special", "parabola", 0),
    ("tendril-sweep", "E7", 0),
    ("hard", "soft-1", 0),
    ("noisy", "smooth-1e-3", 0),
    ("infeasible", "fig6-3node", 0),
    ("mismatch", "der-paper", 0),
)
_PAPER = (
    *(("random-smooth", f"{i:02d}", 0) for i in range(4)),
    *(("random-smooth", name, 0) for name in ("fig3-n33", "fig3-n62", "fig3-n94")),
    *_all("paper-special"),
    *_all("tendril-sweep"),
)

_REFERENCE = (
    *_PAPER,
    *(("hard", name, 0)
      for name in ("soft-1", "long-301", "stiff", "bistable", "branch-semicircles")),
    *(("noisy", name, 0) for name in ("smooth-1e-4", "smooth-1e-3", "smooth-3e-3",
                                       "smooth-irregular")),
    ("infeasible", "upright-3", 0),
)

_MAKE = (*_all("arcs"), *_all("spline"), *_all("paper-spaces"), *_all("thickness"))
"""Targets made in the design spaces a workshop can make, and the paper's curves designed in
them, and targets held by the radius of each edge (docs/physics.md, section 12)."""

_TRAIN = (
    *(("random-smooth", f"{i:02d}", 1) for i in range(4)),
    ("noisy", "smooth-1e-3", 1),
    ("hard", "soft-1", 1),
)
"""Training instances for ``rodbench tune``: the generators of the test suites with seed 1,
where every test suite uses seed 0, so no instance is shared."""

TEST_SUITES = ("smoke", "paper", "hard", "noisy", "reference", "make", "full", "scenes")
"""The suites results are reported on; ``train`` shares no instance with them."""

SUITES: dict[str, Suite] = {
    suite.name: suite
    for suite in (
        Suite("smoke", 1, "small instances of seven families, seconds in all (tests, CI); it "
              "leaves out unreached, tip-loaded, tapered, buoyant, clamped-clamped, "
              "clamped-pinned, magnetic, arcs, spline, paper-spaces, thickness and "
              "self-contact", _SMOKE),
        Suite("paper", 1, "the paper's cases: random smooth rods (Fig. 3, 7), the four special "
              "curves (Fig. 8) and the tendril sweep (Fig. 9)", _PAPER),
        Suite("hard", 1, "soft, long, looped, hanging, stiff and multi-equilibrium rods",
              _all("hard")),
        Suite("noisy", 2, "noisy and resampled measured targets", _all("noisy")),
        Suite("infeasible", 1, "targets no rod holds: the closest design that holds with a "
              "margin", _all("infeasible")),
        Suite("reference", 1, "the committed reference report: the paper suite plus a sample "
              "of hard, noisy and infeasible instances", _REFERENCE),
        Suite("make", 2, "targets made from K circular arcs and K-point curvature splines, "
              "and the paper's curves, designed in arcs:K and spline:K, and targets held by "
              "a radius per edge, designed in thickness (heuristic and model-based solvers "
              "and space-lm search the spaces, statics the thickness space)", _MAKE),
        Suite("full", 8, "every instance of every family but one, seed 0; it leaves out "
              "self-contact",
              tuple(m for family in BUILTIN_FAMILIES for m in _all(family))),
        Suite("scenes", 3, "tip-loaded, tapered and buoyant rods, rods held at both ends "
              "(clamped-clamped, clamped-pinned) and magnetic rods, for the solvers that claim "
              "their scenes",
              tuple(m for family in SCENE_FAMILIES for m in _all(family))),
        Suite("train", 1, "training instances for rodbench tune: random smooth, noisy and "
              "soft rods drawn with seed 1, disjoint from the test suites", _TRAIN),
    )
}


def family_names() -> list[str]:
    """Registered family names: the built-in ones in their order, then plug-ins by name."""
    return [*BUILTIN_FAMILIES, *(name for name in family_registry if name not in BUILTIN_FAMILIES)]


def suite_members(name: str) -> list[Member]:
    """The ``(family, instance, seed)`` triples of suite ``name``."""
    if name not in SUITES:
        raise InputError(f"no suite named {name!r}; suites: {', '.join(SUITES)}")
    return list(SUITES[name].members)


def make_problem(family: str, instance: str, seed: int = 0) -> Problem:
    """Generate one instance; unknown names raise :class:`InputError` listing the known ones."""
    return get_family(family).make(instance, seed)


def suite(name: str) -> list[Problem]:
    """The problems of suite ``name``, generated in order."""
    return [make_problem(*member) for member in suite_members(name)]


_NAME = re.compile(r"^(?P<family>[^/@\s]+)/(?P<instance>[^/@\s]+)(@(?P<seed>\d+))?$")


def get_problem(name: str) -> Problem:
    """Problem from ``"family/instance"`` or ``"family/instance@seed"`` (seed 0 by default)."""
    match = _NAME.match(name.strip())
    if match is None:
        raise InputError(f"problem names look like family/instance or family/instance@seed, "
                         f"got {name!r}")
    seed = int(match["seed"]) if match["seed"] is not None else 0
    return make_problem(match["family"], match["instance"], seed)


def load_suite(name: str) -> list[Problem]:
    """The problems of suite ``name``, every failure to make them an :class:`InputError`.

    Parameters
    ----------
    name : str
        A key of :data:`SUITES` (``smoke``, ``train``, ...).

    Returns
    -------
    list of Problem
        The suite's problems, generated in order.

    Raises
    ------
    InputError
        When there is no such suite, or a member's family cannot make its instance (a
        plug-in's ``KeyError`` or ``ValueError`` is said in one sentence too).
    """
    try:
        return suite(name)
    except InputError:
        raise
    except (KeyError, ValueError) as exc:
        detail = exc.args[0] if exc.args else name
        raise InputError(f"there is no suite {name!r} ({detail})") from None


def suite_label(name: str) -> str:
    """``NAME@vVERSION`` of a named suite (what rows record, so versions stay apart), else
    ``name`` itself."""
    return SUITES[name].label if name in SUITES else name
