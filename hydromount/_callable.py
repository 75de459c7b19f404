"""Subpackages that can be called: ``hydromount.simulate(...)``, ``hydromount.study(...)``.

``simulate``, ``compare``, ``study`` and ``export`` are subpackages and also top-level verbs of
the notebook API; once the subpackage is imported, ``from hydromount import simulate`` gives the
module, so the module itself is made callable and calls the verb.  ``simulate`` and ``compare``
register themselves (their ``__init__`` calls :func:`make_callable` with the name of their own
function); ``study`` and ``export`` are registered by the top-level package whenever they are
imported (:mod:`hydromount`), with the verb of :mod:`hydromount.api`.
"""

from __future__ import annotations

import sys
import types
from collections.abc import Callable

__all__ = ["make_callable"]


class _CallableModule(types.ModuleType):
    def __call__(self, *args, **kwargs):
        verb = self.__dict__["_verb"]
        return (verb if callable(verb) else getattr(self, verb))(*args, **kwargs)


def make_callable(module_name: str, verb: str | Callable) -> None:
    """Calling the module ``module_name`` calls ``verb``: the name of one of its functions, or
    a function."""
    module = sys.modules[module_name]
    module.__dict__["_verb"] = verb
    module.__class__ = _CallableModule
