"""rodbench: inverse design of planar clamped-free elastic rods under gravity.

The forward models (the exact static solver, the paper's dynamic DER model), geometry, error
measures, and the benchmark framework around them. From Python as from the command line:
:func:`design` and :func:`forward` for a shape in its own units (the material as a :class:`Rod`
or as ``dl_over_lgb``), :func:`load_results` and :func:`write_report` for run folders;
:func:`blackbox` and :mod:`rodbench.interop` for optimisers and frameworks outside rodbench.

Importing the package is quick: each name below loads its module (Numba, SciPy and the model
among them) when first used, so that ``rodbench --help`` answers without them.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

from rodbench.version import __version__

if TYPE_CHECKING:
    from rodbench import interop
    from rodbench.api import (
        Designability,
        DesignResult,
        ForwardResult,
        design,
        designable,
        forward,
        load_results,
        write_report,
    )
    from rodbench.api.many import design_many
    from rodbench.benchmark.blackbox import BlackBox, blackbox
    from rodbench.benchmark.catalogue import (
        list_families,
        list_instances,
        list_solvers,
        list_suites,
    )
    from rodbench.benchmark.drawing import problem_figure
    from rodbench.benchmark.objective import BudgetExhausted
    from rodbench.benchmark.tuning import tune_preset
    from rodbench.errors import InputError, SolveError
    from rodbench.model.der import simulate_der
    from rodbench.model.elastica import cantilever_elastica
    from rodbench.model.equilibrium import Equilibrium
    from rodbench.model.geometry import (
        check_shape,
        edge_angles,
        read_shape_csv,
        resample_polyline,
        turning_to_xy,
        write_shape_csv,
        xy_to_turning,
    )
    from rodbench.model.inextensible import solve_static, solve_static_batch
    from rodbench.model.metrics import error_eq7, max_deviation, turning_rms_error
    from rodbench.model.parameters import Rod, dl_over_lgb_from_physical, gravito_bending_length
    from rodbench.model.scene import Scene
    from rodbench.model.scene_static import solve_scene
    from rodbench.pipeline.many import DesignFailure
    from rodbench.runner.suite_run import run_suite

_EXPORTS: dict[str, str] = {
    "DesignFailure": "rodbench.pipeline.many",
    "design_many": "rodbench.api.many",
    "BlackBox": "rodbench.benchmark.blackbox",
    "blackbox": "rodbench.benchmark.blackbox",
    "BudgetExhausted": "rodbench.benchmark.objective",
    "cantilever_elastica": "rodbench.model.elastica",
    "check_shape": "rodbench.model.geometry",
    "design": "rodbench.api",
    "Designability": "rodbench.api",
    "designable": "rodbench.api",
    "DesignResult": "rodbench.api",
    "dl_over_lgb_from_physical": "rodbench.model.parameters",
    "edge_angles": "rodbench.model.geometry",
    "Equilibrium": "rodbench.model.equilibrium",
    "error_eq7": "rodbench.model.metrics",
    "forward": "rodbench.api",
    "ForwardResult": "rodbench.api",
    "gravito_bending_length": "rodbench.model.parameters",
    "InputError": "rodbench.errors",
    "interop": "rodbench.interop",
    "list_families": "rodbench.benchmark.catalogue",
    "list_instances": "rodbench.benchmark.catalogue",
    "list_solvers": "rodbench.benchmark.catalogue",
    "list_suites": "rodbench.benchmark.catalogue",
    "load_results": "rodbench.api",
    "max_deviation": "rodbench.model.metrics",
    "problem_figure": "rodbench.benchmark.drawing",
    "read_shape_csv": "rodbench.model.geometry",
    "resample_polyline": "rodbench.model.geometry",
    "Rod": "rodbench.model.parameters",
    "run_suite": "rodbench.runner.suite_run",
    "Scene": "rodbench.model.scene",
    "simulate_der": "rodbench.model.der",
    "solve_scene": "rodbench.model.scene_static",
    "solve_static": "rodbench.model.inextensible",
    "solve_static_batch": "rodbench.model.inextensible",
    "SolveError": "rodbench.errors",
    "tune_preset": "rodbench.benchmark.tuning",
    "turning_rms_error": "rodbench.model.metrics",
    "turning_to_xy": "rodbench.model.geometry",
    "write_report": "rodbench.api",
    "write_shape_csv": "rodbench.model.geometry",
    "xy_to_turning": "rodbench.model.geometry",
}
"""Each public name -> the module that defines it (``interop``: the module itself)."""

__all__ = [
    "BlackBox",
    "BudgetExhausted",
    "DesignFailure",
    "DesignResult",
    "Designability",
    "Equilibrium",
    "ForwardResult",
    "InputError",
    "Rod",
    "Scene",
    "SolveError",
    "__version__",
    "blackbox",
    "cantilever_elastica",
    "check_shape",
    "design",
    "design_many",
    "designable",
    "dl_over_lgb_from_physical",
    "edge_angles",
    "error_eq7",
    "forward",
    "gravito_bending_length",
    "interop",
    "list_families",
    "list_instances",
    "list_solvers",
    "list_suites",
    "load_results",
    "max_deviation",
    "problem_figure",
    "read_shape_csv",
    "resample_polyline",
    "run_suite",
    "simulate_der",
    "solve_scene",
    "solve_static",
    "solve_static_batch",
    "tune_preset",
    "turning_rms_error",
    "turning_to_xy",
    "write_report",
    "write_shape_csv",
    "xy_to_turning",
]


def __getattr__(name: str) -> Any:
    """The public ``name``, its module imported on first use (PEP 562)."""
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'rodbench' has no attribute {name!r}")
    value = importlib.import_module(module)
    if name != "interop":
        value = getattr(value, name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *__all__})

