"""The design pipeline: from a target in units of ``dl`` to a checked design.

The layer between the benchmark contract (problems, the counted objective, solvers) and the
Python API. :func:`rodbench.pipeline.steps.run_design` runs the steps of a design in order,
each a small function with a typed result: the tolerance rule (:mod:`~rodbench.pipeline.options`),
the closed form and its branch check (:mod:`~rodbench.pipeline.closed_form`), the choice of
solver (:mod:`~rodbench.pipeline.solver_choice`), the search, the measurement with the stiffness
margin (:mod:`~rodbench.pipeline.result`), the verdict (:mod:`~rodbench.pipeline.verdict`) and
self-contact (:mod:`~rodbench.pipeline.contact`). Beside it: designability
(:mod:`~rodbench.pipeline.designability`), the thickness design
(:mod:`~rodbench.pipeline.thickness`), a design space's summary
(:mod:`~rodbench.pipeline.space`), the export for fabrication
(:mod:`~rodbench.pipeline.export`) and the design figure (:mod:`~rodbench.pipeline.figures`).
It sits above the benchmark layer because a design runs a registered solver plug-in.
"""
