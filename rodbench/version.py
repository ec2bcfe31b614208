"""The version of rodbench, in a module of its own so that a worker process can record it
without importing the whole package. The one source of the version: ``pyproject.toml`` reads it
from here (``[tool.setuptools.dynamic]``), ``rodbench --version`` prints it, and every results
row records it (``rodbench_version``). ``CHANGELOG.md`` says what each version changed."""

__version__ = "0.3.0"
