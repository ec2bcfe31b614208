"""Solver plug-ins for rodbench (one module per solver)."""
