"""The benchmark contract: problems and their families, the counted objective, solvers and
their registry, and the named suites."""
