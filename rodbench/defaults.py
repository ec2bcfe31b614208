"""Every default of rodbench in one place, each with its reason.

The commands, the Python API and the runner read them from here, so a default cannot differ
between two ways of asking for the same thing.
"""

from __future__ import annotations

import math

MARGIN = 0.01
"""Relative error of Young's modulus a design must tolerate: 1%, the spread of a datasheet
value for one batch of a common polymer or wire (docs/physics.md, section 9)."""

NATURAL_BOX = (-math.pi / 2, math.pi / 2)
"""Bounds of every natural turning angle searched by the box solvers and by
:func:`rodbench.blackbox`, radians: a quarter turn either way holds every target of the suites
and keeps the box inside ``(-pi, pi)``, where a turning angle is one."""

BUDGET_WORK = 100_000.0
"""Work budget (full-rod solves) of a solver run given no budget at all (no evaluations, work
or time), and of a ``rodbench run`` task given neither ``--budget-evals`` nor
``--budget-work``: solvers size their runs from the budget, so a run always has one, and work
charges each solve what it costs, so a method built on sub-rod solves is not penalised."""

DESIGN_TIME_LIMIT_S = 10.0
"""Time budget of :func:`rodbench.design` (and ``rodbench design``) given no budget: a solver
that cannot reach the target (no rod holds it, or a heuristic) spends it searching for a
closer design, and a person waits for the answer."""

TASK_TIME_LIMIT_S = 600.0
"""Time limit of a runner task made without one (:func:`rodbench.runner.make_tasks`): a
backstop against a task that hangs; ``rodbench run`` passes its own, shorter
:data:`RUN_TIME_LIMIT_S`."""

RUN_SUITE = "smoke"
"""Suite of ``rodbench run`` (and of its main job): every family, seconds in all."""
RUN_SOLVERS = (
    "statics", "gauss-newton", "least-squares", "bottom-up", "sa", "ga", "pso", "cma-es",
    "closest-stable",
)
"""Solvers of ``rodbench run``: the comparison the project exists for, the paper's bottom-up
beside whole-vector SA, GA, PSO, CMA-ES and least squares, with the closed form and
Gauss-Newton, and ``closest-stable``, the answer where no rod holds the target."""
RUN_SEEDS = 3
"""Seeded repeats per problem and solver of ``rodbench run``: three show the spread of a
randomised solver's results at three times the cost of one run."""
RUN_TIME_LIMIT_S = 60.0
"""Seconds per task of ``rodbench run``: a task still running a few seconds past it is killed
and recorded as ``timeout``. The work budget is what ends a task as designed; the limit
catches one that does not."""
RUN_OUT = "results"
"""Run folders of ``rodbench run`` go to ``results/SUITE`` unless ``-o/--output`` says otherwise."""
BENCH_OUT = "reports/bench"
"""Report folder of ``rodbench bench``: the committed timing and robustness reports."""
PAPER_OUT = "results/paper"
"""Output folder of ``rodbench paper``: outside the tracked tree (``results/`` is ignored), so
that a plain run rewrites no committed file; ``-o reports/paper`` refreshes the committed
reproduction of the paper's figures."""
MAIN_JOB_BUDGET_WORK = 30_000.0
"""Work budget of the main job's tasks (``rodbench run`` with no arguments): one bottom-up
sweep of a 101-node rod takes 26 000."""
MAIN_JOB_TIME_LIMIT_S = 5.0
"""Time limit of the main job's tasks, so that it ends within minutes on two cores."""

TUNE_SUITE = "train"
"""Training suite of ``rodbench tune``: the test suites' generators with seed 1, so no
instance a preset is tuned on is in a suite that results are reported on."""
TUNE_TRIALS = 30
"""Optuna trials of ``rodbench tune``: a small study, whose first trial is the solver's
defaults, so the tuned preset scores at least as well on the training problems."""
TUNE_BUDGET_WORK = 5000.0
"""Work per solve of ``rodbench tune`` (full-rod solves): every trial solves every training
problem, so a tuning solve gets a twentieth of a benchmark task's budget."""
TUNE_TIME_LIMIT_S = 10.0
"""Seconds per solve of ``rodbench tune``, so one slow trial cannot hold up the study."""
PRESETS_DIR = "presets"
"""Folder ``rodbench tune`` writes presets to and ``SOLVER:NAME`` reads them from, unless
``$RODBENCH_PRESETS`` or ``--presets`` says otherwise: in the current folder."""
TUNE_PRESET_NAME = "tuned"
"""Name of the preset ``rodbench tune`` writes: ``SOLVER:tuned``."""

DER_RADIUS_OVER_DL = 0.1
"""``r / dl`` of the DER model when the rod's material is not given: the paper's rods,
r = 1 mm with dl = 1 cm."""

BLAS_THREADS = 1
"""BLAS threads of every command, of the paper's figures and of closest-stable's SLSQP, as of
the runner's workers: the dense algebra here is small (about 100 x 100, Levenberg-Marquardt
steps and SLSQP), which a multi-threaded BLAS makes slower, by 3x on ``statics``' run on a
soft tendril and 13x on one SLSQP run on two cores."""

RADIUS_OVER_DL = DER_RADIUS_OVER_DL
"""Rod radius over edge length assumed by the self-contact check of :func:`rodbench.design`
and :func:`rodbench.designable` where the material is given as ``dl_over_lgb`` alone: the
same rod as the DER model's, the paper's (docs/physics.md, section 11). ``radius_over_dl``
(``--radius-over-dl``) states it."""
CONTACT_FREE_STEPS = 16
"""Equal steps from a self-contacting design to the target's own shape at which
:func:`rodbench.design` looks for the closest design free of self-contact: each costs three
forward solves (the stiffness margin), and 16 find a clear region a sixteenth wide."""
CONTACT_FREE_BISECTIONS = 8
"""Bisections that bring the first clear step of :data:`CONTACT_FREE_STEPS` towards the design,
to 1/4096 of the way."""

DESIGNABLE_BOUNDS = (1e-3, 1.0)
"""dl/L_gb scanned by :func:`rodbench.designable`: from a rod so stiff that it keeps its shape
(the paper's stiffest, 0.02, over 20) to one whose every edge is a gravito-bending length,
which holds almost nothing but a hanging shape (docs/physics.md, section 2)."""
DESIGNABLE_SCAN = 37
"""Points of the log-spaced scan over :data:`DESIGNABLE_BOUNDS` before bisection: 12 a decade,
so that a designable interval narrower than a fifth of its dl/L_gb would be missed."""
DESIGNABLE_TOLERANCE = 1e-3
"""Relative tolerance of each end of a designable range: a tenth of the 1% margin's 0.34%
change of dl/L_gb (docs/physics.md, section 9)."""
DESIGNABLE_RADIUS_BOUNDS = (1e-3, 1.0)
"""Radii over the edge length searched for a material's smallest radius: a rod thinner than a
thousandth of an edge, or thicker than an edge, is no rod the discrete model describes."""

UNITS_LENGTH_OVER_LGB = 100.0
"""Rod length over the gravito-bending length above which :func:`rodbench.design`,
:func:`rodbench.forward` and :func:`rodbench.designable` ask whether the shape's units are
metres instead of solving: five times the floppiest rods of the benchmark (random-smooth, up to
99 edges at dl/L_gb 0.2, L/L_gb about 20); such a rod hangs like a chain but for a
gravito-bending length at the clamp, and a shape in millimetres makes a rod 1000 times too
long (docs/physics.md, section 2)."""
SLENDER_RADIUS_OVER_LENGTH = 1.0 / 20.0
"""Largest radius over the rod's length that the functions take: a rod shorter than ten of its
diameters is a stubby beam, not the slender rod of the model (no shear, no cross-section
beyond its bending stiffness)."""
TIP_MASS_OVER_ROD = 100.0
"""Largest tip (or point) mass over the rod's own mass that the functions take without asking
whether its units are right: beyond it the rod is a string holding a weight, and a mass in
grams given as kg is 1000 times too large."""

SPACE_CURVATURE_MAX = 32 * math.pi
"""Bound of every curvature parameter of the ``arcs:K`` and ``spline:K`` design spaces, over
the rod length (``k L``): sixteen full turns of a rod of constant curvature, past the curliest
of the paper's curves (the tendril's tip, 99.5; docs/physics.md, section 12)."""
THICKNESS_RADIUS_RANGE = (0.5, 2.0)
"""Bounds ``[r_min, r_max]`` of every edge's radius over the reference radius in the
``thickness`` design space: stiffness from 1/16 to 16 times the reference rod's, weight from
1/4 to 4 times (docs/physics.md, section 12)."""
MAGNETISATION_MAX = 30.0
"""Bound of every magneto-elastic number ``|lam| = A |M| B L^2 / EI`` of the ``magnetisation``
design space: a 20 mm silicone rod (E = 1 MPa, r = 0.5 mm) magnetised to 100 kA/m reaches 30
at 47 mT, the field strength of magnetic soft robots' coils (docs/physics.md, section 14)."""

DESIGN_MAX_NODES = 1001
"""Most nodes a design takes: the search's dense steps (SLSQP's and Levenberg-Marquardt's) cost
``O(N^3)`` between two checks of the deadline, so past it a design overruns its time limit.
Measured on the AMD EPYC 2-core VM under load 8, ``closest-stable`` with ``--time-limit 5``:
the solver ran 4.4 s at 1001 nodes, 4.9 s at 1501, 7.1 s at 2001; 16 s at 3001 with a 10 s
limit (``rodbench design ... --resample N --time-limit S --json``, its ``wall_time_s``)."""

# The names and tolerances the command line's help states: here, so that ``rodbench --help``
# and a refusal of bad input answer without importing the model.
AUTO_SOLVER = "gauss-newton"
"""What ``solver="auto"`` runs where the closed-form design holds the (fitted) target and the
rod loaded slowly from it reaches the target: Levenberg-Marquardt with the exact Jacobian from
the closed-form start, round-off accuracy in a few forward solves (on a resampled polyline it
also smooths to the noise level it estimates). Elsewhere ``auto`` runs
:data:`INFEASIBLE_SOLVER`."""
INFEASIBLE_SOLVER = "closest-stable"
"""What ``solver="auto"`` runs where no rod holds the target, or where the closed-form design
holds it but the loaded rod settles on another branch (docs/physics.md, section 7): the
closest design whose loaded path reaches a stable shape with the stiffness margin."""
SPACE_SOLVER = "space-lm"
"""What ``solver="auto"`` runs in a design space: Levenberg-Marquardt over the space's
parameters with exact sensitivities, from the space's fit of the closed-form design."""
FABRICATION_TOLERANCE = 1e-3
"""Largest distance, over ``L``, between the made rod and its target within which a design with
a material reaches the target."""
CRITERIA = ("least-stress", "straightest")
"""The criteria that choose a member of the family of exact designs of a rod held at both ends
(:mod:`rodbench.inverse.held`)."""
THICKNESS_SPACE = "thickness"
"""The name ``--space`` gives the space of a radius per edge."""
THICKNESS_SOLVER = "moment-balance"
"""What answers in the thickness space: the bottom-up moment balance, a closed form."""
MODELS = ("static", "der")
"""The forward models: inextensible statics (exact, the default) and the paper's DER model."""
