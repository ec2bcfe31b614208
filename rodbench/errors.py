"""Exceptions that the command line turns into one clear sentence on stderr."""


class InputError(ValueError):
    """Bad user input: a file, a shape or a parameter that rodbench cannot use.

    The message is one sentence that names the problem, meant to be shown to the user as is.
    """


class SolveError(RuntimeError):
    """A forward solve that did not reach a converged, stable equilibrium.

    The message says what was tried.
    """


class WorkerError(RuntimeError):
    """A worker process of a run that could not start.

    The message is one sentence: the worker's exit code, the last line of its log and where the
    log is.
    """
