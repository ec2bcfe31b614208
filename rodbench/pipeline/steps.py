"""The design pipeline: a target in units of ``dl`` to a :class:`DesignResult`, step by step.

:func:`run_design` is what :func:`rodbench.design` calls once its inputs are read, checked and
put in the models' frame (:class:`DesignRequest`). Its steps, each a small function of this
package with a typed result:

1. the tolerance rule (:func:`rodbench.pipeline.options.tolerance`);
2. the closed form and its branch check (:mod:`rodbench.pipeline.closed_form`), or for a rod
   held at both ends the family of exact designs;
3. the choice of solver and its hyperparameters (:mod:`rodbench.pipeline.solver_choice`);
4. the search (:func:`rodbench.benchmark.solver.run_solver`, the counted objective);
5. the measurement: the loaded rod, the stiffness margin and the verdict
   (:func:`rodbench.pipeline.result.measure`, :mod:`rodbench.pipeline.verdict`);
6. self-contact, and where the radius is known the closest design clear of itself
   (:func:`settle_contact`);
7. where the radius is known, the loaded rod's largest bending strain against the elastic
   limit (:func:`rodbench.pipeline.strain.limit_strain`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np

from rodbench.benchmark.problem import Problem
from rodbench.benchmark.solver import SolveResult, run_solver
from rodbench.defaults import DESIGN_MAX_NODES
from rodbench.errors import InputError
from rodbench.inverse.contact_free import contact_free_design
from rodbench.inverse.measured import MeasuredFit
from rodbench.model.design_space import parse_space
from rodbench.model.scene import Scene
from rodbench.pipeline.closed_form import (
    REVERSED_HINT,
    ClosedForm,
    closed_form,
    held_closed_form,
    reaches_reversed,
)
from rodbench.pipeline.contact import ContactRadius, DesignContact, find_contact
from rodbench.pipeline.frame import Shape
from rodbench.pipeline.options import DesignOptions, remaining_time, tolerance
from rodbench.pipeline.result import DesignResult, measure
from rodbench.pipeline.solver_choice import choose_solver, solver_params
from rodbench.pipeline.space import space_summary
from rodbench.pipeline.strain import limit_strain
from rodbench.pipeline.verdict import joined, miss_words, worded


@dataclass(frozen=True)
class DesignRequest:
    """What the pipeline designs: a target in its frame and the rod it is made of.

    Attributes
    ----------
    shape : Shape
        The target (fitted or resampled) with its frame: the pipeline works in units of
        ``shape.dl`` and answers in the shape's units.
    dl_over_lgb : float
        Edge length over the gravito-bending length (paper eq. 5).
    scene : Scene or None
        Loads and profiles beyond the rod's own weight, nondimensional; None for the default.
    radius : ContactRadius
        The radius of the self-contact check, the target's units.
    fit : MeasuredFit or None
        How the points were fitted as measurements; None for a resampled polyline.
    criterion : str
        How a rod held at both ends picks its design in the family of exact ones.
    space : str or None
        A design space the natural shape must lie in (``"arcs:K"``, ``"spline:K"``).
    resampled : bool
        The shape is a polyline resampled to equally spaced nodes (its noise, where not
        stated, is estimated); else its points were fitted (``fit``) or taken as exact.
    yield_strain : float or None
        The material's elastic-limit strain; None checks none.
    precision : float
        The precision of the numbers the target was given in, its units
        (:func:`rodbench.inverse.reach.given_precision`; 0 for none).
    """

    shape: Shape
    dl_over_lgb: float
    scene: Scene | None
    radius: ContactRadius
    fit: MeasuredFit | None
    criterion: str
    space: str | None
    resampled: bool = False
    yield_strain: float | None = None
    precision: float = 0.0

    @property
    def held(self) -> bool:
        """The rod is held at both ends (its far end pinned or clamped)."""
        return self.scene is not None and self.scene.support != "clamped-free"

    def problem(self, seed: int) -> Problem:
        """The request as a benchmark :class:`~rodbench.benchmark.problem.Problem` (units of
        ``dl``), the form a solver takes."""
        return Problem(family="design", instance=self.shape.name, seed=seed,
                       target=self.shape.in_dl, dl_over_lgb=self.dl_over_lgb, scene=self.scene)


def run_design(request: DesignRequest, options: DesignOptions) -> DesignResult:
    """The design of ``request`` under ``options``: the steps of this module's docstring.

    Raises
    ------
    InputError
        A space that is not one of natural shapes; a held target whose far end is not at the
        far support; more than :data:`~rodbench.defaults.DESIGN_MAX_NODES` nodes.
    """
    shape, fit = request.shape, request.fit
    if shape.n_nodes > DESIGN_MAX_NODES:
        raise InputError(f"a design of {shape.n_nodes} nodes is more than a design takes within "
                         f"its time limit (at most {DESIGN_MAX_NODES}: its dense steps grow as "
                         f"N^3); ask for {DESIGN_MAX_NODES} nodes or fewer (--resample N, "
                         "--n-nodes N)")
    problem = request.problem(options.seed)
    design_space = None if request.space is None else parse_space(
        request.space, problem.n_nodes, None, request.scene)
    # the magnetisation space sets the magnetic scene's magnetisation (docs/physics.md, section 14)
    in_field = design_space is not None and design_space.keeps_scene
    if in_field:
        problem = replace(problem, tags={**problem.tags, "space": design_space.name})
    if design_space is not None and design_space.designs_scene and not in_field:
        raise InputError(f"{request.space} sets a radius per edge, not a natural shape: "
                         "design it with space='thickness' (design --space thickness)")
    limit = tolerance(options, problem.target, shape.length,
                      fit.noise if fit is not None else None if request.resampled else 0.0,
                      request.precision)
    family = None
    if request.held:
        form, family = held_closed_form(shape, problem, limit, request.criterion,
                                        options.margin)
    else:
        form = closed_form(shape, problem, limit)
    auto = options.solver is None
    options = choose_solver(options, form, request.scene is not None and not in_field,
                            design_space is not None, request.held)
    params = solver_params(options, resampled=request.resampled, length=shape.length,
                           criterion=request.criterion if request.held else None,
                           contact_radius=(request.radius.radius / shape.dl
                                           if request.radius.known else None),
                           tolerance=limit)
    solved = run_solver(options.solver, problem, params=params, seed=options.seed,
                        budget_evals=options.budget_evals, budget_work=options.budget_work,
                        time_limit=remaining_time(options).time_limit, space=design_space)
    if in_field:
        problem = design_space.posed(problem, solved.parameters)
    if solved.n_evals == 0 and solved.status == "budget" and form.stable and design_space is None:
        solved = closed_form_answer(solved, problem, form)
    result = measure(shape, problem, solved, options, form, limit, fit)

    def remeasure(natural: np.ndarray) -> DesignResult:
        return measure(shape, problem, replace(solved, natural=natural,
                                               score=problem.score(natural)),
                       options, form, limit, fit)

    if auto and design_space is None:
        result = keep_closed_form(result, form, remeasure)
    if family is not None:
        result = replace(result, held=family.to_dict())
    if design_space is not None:
        result = replace(result, space=space_summary(design_space, solved.parameters,
                                                     shape.length))
    settled = settle_contact(result, problem, request.radius, options.margin, remeasure,
                             avoid=design_space is None)
    if settled.verdict and request.scene is None and not form.reached and reaches_reversed(
            problem, limit):
        settled = replace(settled, verdict=joined(settled.verdict, REVERSED_HINT))
    return limit_strain(settled, request.radius, request.yield_strain, request.scene)


CONTACT_HEADLINE = "the design passes through itself at the rod's radius"
"""The first line of a verdict that only reports self-contact."""


def closed_form_answer(solved: SolveResult, problem: Problem, form: ClosedForm) -> SolveResult:
    """Where the budget ended before the solver evaluated a design (its answer is then its
    start, the straight rod for some), the closed-form design instead: it holds the target."""
    natural = form.turning
    said = "the closed-form design answered instead"
    return replace(solved, natural=natural, score=problem.score(natural),
                   message=f"{solved.message}; {said}" if solved.message else said)


def keep_closed_form(result: DesignResult, form: ClosedForm,
                     remeasure: Callable[[np.ndarray], DesignResult]) -> DesignResult:
    """``result`` of the solver ``auto`` chose, or where it misses the target, the closed form
    measured (``remeasure``) where that reaches the target or lands closer while holding the
    margin as well: a search's iterations are judged by the counted objective's forward
    solves, whose tolerance leaves about 1e-9 near a soft mode, and can step off the exact
    design there; and a search in a scene can end further off than the closed form it started
    from. (A named solver's answer stays.)"""
    if result.reached or not (form.reached or form.distance < result.max_deviation):
        return result
    closed = remeasure(form.turning)
    if closed.reached:
        said = f"the search's design missed it by {result.error:.2g}"
        return replace(closed, message=joined(result.message, "answered the closed form, which "
                                              f"reaches the target where {said}"))
    if closed.max_deviation < result.max_deviation and (closed.holds_margin
                                                       or not result.holds_margin):
        return replace(closed, message=joined(
            result.message, f"answered the closed form, which lands {closed.max_deviation:.3g} L "
            f"from the target where the search's design lands {result.max_deviation:.3g} L"))
    return result


def _with(result: DesignResult, contact: DesignContact, verdict: str) -> DesignResult:
    return replace(result, contact=contact, verdict=verdict)


def settle_contact(result: DesignResult, problem: Problem, radius: ContactRadius,
                   margin: float, remeasure: Callable[[np.ndarray], DesignResult],
                   avoid: bool = True) -> DesignResult:
    """The design with its :class:`~rodbench.pipeline.contact.DesignContact` and a verdict
    that says where it passes through itself. Where the radius is known and it does, the
    closest clear design instead (:func:`rodbench.inverse.contact_free.contact_free_design`,
    measured by ``remeasure(natural_turning)``), or the design with the sentence that none was
    found. ``problem`` is the design's problem (units of ``dl``); ``avoid`` false keeps the
    design as it is (a design space keeps its design) and only reports.
    """
    dl = result.length / (result.n_nodes - 1)
    contact = find_contact(result.natural_xy, result.deformed, result.target, radius)
    sentence = contact.sentence(dl)
    if not contact.found:
        return _with(result, contact, result.verdict)
    if not radius.known or not avoid:
        return _with(result, contact, joined(result.verdict, sentence, CONTACT_HEADLINE))
    if contact.target.found:
        note = f"{sentence}; the target itself passes through itself: no rod reaches it"
        return _with(result, replace(contact, note=note),
                     joined(result.verdict, note, "the target passes through itself"))
    if problem.scene is not None:
        note = (f"{sentence}; the search for a design free of self-contact models the rod's "
                "own weight only, not this scene, so this is the plain design")
        return _with(result, replace(contact, note=note),
                     joined(result.verdict, note, CONTACT_HEADLINE))
    found = contact_free_design(problem.target, problem.dl_over_lgb, problem.theta0,
                                radius.radius / dl, margin, result.natural_turning,
                                result.target_turning)
    if found is None:
        note = (f"{sentence}; no design free of self-contact was found between it and the "
                "target's own shape, so this is the closest design")
        return _with(result, replace(contact, note=note),
                     joined(result.verdict, note, CONTACT_HEADLINE))
    clear = remeasure(found.natural)
    note = (f"in the plain design {sentence}; answered instead the closest "
            "design found free of self-contact (a line search from that design towards the "
            "target's own shape, then Levenberg-Marquardt with a clearance penalty), holding "
            f"the {margin:.0%} stiffness margin")
    if result.verdict:  # the plain design missed too: the clear one's miss and why come first
        verdict = joined(clear.verdict, note)
    else:
        verdict = worded(f"the closest design clear of itself "
                         f"{miss_words(clear.max_deviation, clear.length)}",
                         f"{note}, which misses the target by "
                         f"{clear.max_deviation * clear.length:.3g} in its units "
                         f"({clear.max_deviation:.3g} L; eq. 7 error {clear.error:.3g})")
    clear_contact = replace(find_contact(clear.natural_xy, clear.deformed, clear.target,
                                         radius), note=note)
    return _with(clear, clear_contact, verdict)
