"""Every default of rodbench in one place, each with its reason.

The commands, the Python API and the runner read them from here, so a default cannot differ
between two ways of asking for the same thing.
"""

from __future__ import annotations

MARGIN = 0.01
"""Relative error of Young's modulus a design must tolerate: 1%, the spread of a datasheet
value for one batch of a common polymer or wire (docs/physics.md, section 9)."""
