"""Griffe extension: a name a module imports stays out of that module's API reference.

Static analysis records a module's imports, and mkdocstrings then leaves the imported names out
of the module's members unless its ``__all__`` lists them. Inspection (``force_inspection``,
which some entries of the API reference need) records none: it turns every object defined in
another module into an alias and the module would list them all. This extension records each
such alias as an import of its module, as static analysis does.
"""

from __future__ import annotations

from typing import Any

import griffe


class InspectedImports(griffe.Extension):
    """Record the aliases that inspection makes as imports of their module."""

    def on_alias_instance(self, *, alias: griffe.Alias, **kwargs: Any) -> None:
        parent = alias.parent
        if parent is not None and parent.is_module:
            parent.imports[alias.name] = alias.target_path
