"""hydromount: identification and simulation of hydraulic engine mounts with an inertia track.

The model is Kim & Singh's nonlinear lumped-parameter model ("Nonlinear Analysis of Automotive
Hydraulic Engine Mount"); the subpackages follow the data flow: ``identify`` (bench fits),
``simulate``, ``compare``, ``reports``; ``datasets`` reads and writes every file.
"""

__version__ = "0.1.0"
