"""The sub-commands of ``hydromount``, one module per part of the line.

Importing a module registers its commands (``@command`` / ``@fit_command`` in
:mod:`hydromount.commands.common`); :mod:`hydromount.cli` builds the parser from the registries.
"""
