"""Subpackages that can be called: ``hydromount.simulate(...)``, ``hydromount.compare(...)``.

``simulate`` and ``compare`` are both subpackages and the top-level verbs of the notebook API;
once the subpackage is imported, ``from hydromount import simulate`` gives the module, so the
module itself is made callable and calls the verb.
"""

from __future__ import annotations

import sys
import types

__all__ = ["make_callable"]


class _CallableModule(types.ModuleType):
    def __call__(self, *args, **kwargs):
        return getattr(self, self.__dict__["_verb"])(*args, **kwargs)


def make_callable(module_name: str, verb: str) -> None:
    """Calling the module ``module_name`` calls its function ``verb``."""
    module = sys.modules[module_name]
    module.__dict__["_verb"] = verb
    module.__class__ = _CallableModule
