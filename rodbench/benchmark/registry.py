"""A name -> plug-in class registry, shared by solvers and problem families.

Built-in plug-ins are the public modules of one package (``rodbench.solvers``,
``rodbench.problems``), each registering its classes with the :meth:`Registry.register`
decorator when imported; plug-ins of other installed distributions are the classes named in
one entry-point group (``rodbench.solvers``, ``rodbench.problems``). Both are loaded on first
use. A duplicate name is an error.

A plug-in may also register a namespace (:meth:`Registry.register_namespace`): a prefix such as
``ng`` whose names ``ng:NAME`` are classes built on first use from ``NAME`` (the optimisers of
another library's own registry), too many to register one by one. Iteration lists the
registered classes only; ``registry["ng:NAME"]`` and ``"ng:NAME" in registry`` reach the
namespace.
"""

from __future__ import annotations

import functools
import importlib
import importlib.metadata
import pkgutil
from collections.abc import Callable, Iterator, Mapping
from typing import Generic, TypeVar

T = TypeVar("T", bound=type)


class Registry(Mapping[str, T], Generic[T]):
    """Registered name -> class; :meth:`register` doubles as a class decorator.

    Parameters
    ----------
    kind : str
        What the registry holds, for messages ("solver", "problem family").
    package : str
        Package whose public modules define the built-in plug-ins.
    group : str
        Entry-point group of plug-ins from other distributions.
    """

    def __init__(self, kind: str, package: str, group: str) -> None:
        self.kind, self.package, self.group = kind, package, group
        self._classes: dict[str, T] = {}
        self._builtin: dict[str, T] | None = None
        self._namespaces: dict[str, tuple[T, Callable[[str], T]]] = {}
        self._loaded = False

    def register(self, cls: T) -> T:
        """Add ``cls`` under ``cls.name``; a different class of the same name is an error."""
        name = getattr(cls, "name", "")
        if not name:
            raise ValueError(f"{cls.__qualname__} has no name")
        if self._classes.get(name, cls) is not cls:
            raise ValueError(f"a {self.kind} named {name!r} is already registered")
        self._classes[name] = cls
        return cls

    def register_namespace(self, base: T, build: Callable[[str], T]) -> None:
        """Answer every name ``base.name:NAME`` with ``build(NAME)``, a class named so.

        ``base`` stands for the namespace (``list solvers`` shows it, its ``requires`` are
        recorded); ``build`` raises ``KeyError`` for a ``NAME`` it does not know, or
        :class:`~rodbench.errors.InputError` (one sentence: what to install) where the
        namespace's library is missing. Built classes are kept, so one name is one class.
        """
        prefix = getattr(base, "name", "")
        if not prefix or ":" in prefix:
            raise ValueError(f"{base.__qualname__} needs a name without ':' to be a namespace")
        if self._namespaces.get(prefix, (base,))[0] is not base:
            raise ValueError(f"a {self.kind} namespace {prefix!r} is already registered")
        self._namespaces[prefix] = (base, functools.cache(build))

    @property
    def namespaces(self) -> dict[str, T]:
        """Namespace prefix -> the class that stands for it."""
        self._load()
        return {prefix: base for prefix, (base, _) in self._namespaces.items()}

    def unregister(self, name: str) -> T:
        """Remove and return the class registered under ``name`` (``KeyError`` if none)."""
        cls = self[name]
        del self._classes[name]
        return cls

    def reload(self) -> None:
        """Forget classes registered at run time and look for installed plug-ins again.

        Afterwards the registry holds the built-in classes and those named by the
        entry-point group now, e.g. after a plug-in distribution was installed; the classes
        of namespaces are built anew.
        """
        if self._builtin is not None:
            self._classes = dict(self._builtin)
        for _, build in self._namespaces.values():
            build.cache_clear()
        self._loaded = False

    def _load(self) -> None:
        if self._loaded:
            return
        if self._builtin is None:
            package = importlib.import_module(self.package)
            for module in pkgutil.iter_modules(package.__path__):
                if not module.name.startswith("_"):
                    importlib.import_module(f"{self.package}.{module.name}")
            self._builtin = {
                name: cls for name, cls in self._classes.items()
                if cls.__module__.startswith(f"{self.package}.")
            }
        for ep in importlib.metadata.entry_points(group=self.group):
            self.register(ep.load())
        self._loaded = True

    def __getitem__(self, name: str) -> T:
        self._load()
        prefix, colon, rest = name.partition(":")
        if colon and prefix in self._namespaces:
            return self._namespaces[prefix][1](rest)
        try:
            return self._classes[name]
        except KeyError:
            known = ", ".join([*sorted(self._classes), *(f"{p}:NAME" for p in self._namespaces)])
            raise KeyError(f"no {self.kind} named {name!r}; known: {known}") from None

    def __iter__(self) -> Iterator[str]:
        self._load()
        return iter(sorted(self._classes))

    def __len__(self) -> int:
        self._load()
        return len(self._classes)
