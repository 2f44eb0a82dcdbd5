"""The output tables, declared once: columns, units and descriptions (plain data, no pandas).

``STATE_POINT_COLUMNS`` name a packing of the sweep.
"""

from __future__ import annotations

STATE_POINT_COLUMNS = ["mu", "Gamma", "phi_i", "N", "seed"]
