"""Inverse design: from a target deformed shape to a natural shape.

- :mod:`~rodbench.inverse.closed_form`: the closed form and its certificate;
- :mod:`~rodbench.inverse.levenberg_marquardt`: the regularised fit the gradient solvers share;
- :mod:`~rodbench.inverse.measured`: the fit of measured points;
- :mod:`~rodbench.inverse.stable_set` and :mod:`~rodbench.inverse.closest`: the stable set and
  the closest design on it;
- :mod:`~rodbench.inverse.margin`: the stiffness margin;
- :mod:`~rodbench.inverse.ipop_cmaes`: the IPOP-CMA-ES driver the CMA-ES searches share.

Everything here calls the forward model in :mod:`rodbench.model`; nothing there calls back.
"""
