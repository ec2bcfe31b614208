"""Inverse design: from a target deformed shape to a natural shape.

- :mod:`~rodbench.inverse.closed_form`: the closed form and its certificate;
- :mod:`~rodbench.inverse.levenberg_marquardt`: the one Levenberg-Marquardt iteration, and the
  regularised fit of a target's nodes the gradient solvers share;
- :mod:`~rodbench.inverse.regularisation`: the difference operators, the noise estimate and the
  discrepancy principle of every regularised fit;
- :mod:`~rodbench.inverse.refinement`: the closed form refined where it misses the target;
- :mod:`~rodbench.inverse.measured`: the fit of measured points;
- :mod:`~rodbench.inverse.stable_set` and :mod:`~rodbench.inverse.closest`: the stable set and
  the closest design on it;
- :mod:`~rodbench.inverse.margin`: the stiffness margin;
- :mod:`~rodbench.inverse.ipop_cmaes`: the IPOP-CMA-ES driver the CMA-ES searches share;
- :mod:`~rodbench.inverse.space_fit`: Levenberg-Marquardt in a design space;
- :mod:`~rodbench.inverse.protocol`: the few members of a counted objective the fits read.

Everything here calls the forward model in :mod:`rodbench.model`; nothing there calls back, and
nothing here imports :mod:`rodbench.benchmark`: the fits take plain arrays and a counted
objective that meets :mod:`~rodbench.inverse.protocol`.
"""
