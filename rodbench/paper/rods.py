"""The paper's rods: radius, density, edge length and Young's moduli (paper section 2.1, eq. 21).

Every rod of the paper is a polymer rod of radius 1 mm and density 1000 kg/m^3 discretised with
edges of 1 cm; only Young's modulus changes, which sets the one number dl/L_gb
(docs/physics.md, section 2).
"""

from __future__ import annotations

import numpy as np

PAPER_RADIUS = 1e-3
"""Rod radius of the paper's rods, m (paper section 2.1)."""
PAPER_DENSITY = 1000.0
"""Density of the paper's rods, kg/m^3."""
PAPER_DL = 0.01
"""Edge length of the paper's rods, m."""
PAPER_YOUNGS_MODULUS = 1.78e7
"""Young's modulus of the paper's default rod, Pa (dl/L_gb = 0.1639)."""


def eq21_youngs_moduli(
    n_values: int = 7, e_min: float = 5e7, e_max: float = 5e9
) -> np.ndarray:
    """Paper eq. (21): ``n_values`` Young's moduli uniform in log space, Pa (Fig. 9).

    ``E_i = 10^(log10 e_min + (i - 1) (log10 e_max - log10 e_min) / (n_values - 1))``.
    """
    return 10.0 ** np.linspace(np.log10(e_min), np.log10(e_max), n_values)
