"""Problem families for rodbench (one module per family)."""
