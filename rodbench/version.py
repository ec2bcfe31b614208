"""The version of rodbench, in a module of its own so that a worker process can record it
without importing the whole package."""

__version__ = "0.1.0"
