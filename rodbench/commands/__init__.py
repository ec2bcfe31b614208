"""Command modules of the ``rodbench`` command line, one per command."""
