"""The benchmark contract: problems and their families, the counted objective (a budget and a
forward model composed), solvers and their registry, the views of design spaces, and the named
suites."""
