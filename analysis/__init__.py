"""Entropy of jammed matter: analysis package of the jammed-matter entropy workflow.

Layers (dependencies point one way, top to bottom):

- numerical core, numpy in / numpy out: ``packing``, ``voronoi``, ``fluctuations``,
  ``eos``, ``shannon``, ``meso``, ``protocol``;
- I/O and steps: ``io`` (dumps, tables), ``steps`` (one function per workflow step);
- figures: ``plots`` (functions that take and return a matplotlib ``Axes``).
"""

__version__ = "0.1.0"
