"""The forward model: the inextensible static solver with its branch certificate, the paper's
dynamic DER model, the equilibrium's sensitivities, the continuum elastica reference, geometry,
error measures and physical parameters, radius profiles (:mod:`~rodbench.model.profile`) and
the design spaces' maps to natural shapes (:mod:`~rodbench.model.design_space`). Inverse design
lives in :mod:`rodbench.inverse`."""
