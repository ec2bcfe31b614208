"""The forward model: the inextensible static solver with its branch certificate, the paper's
dynamic DER model, the equilibrium's sensitivities, the continuum elastica reference, geometry,
error measures and physical parameters. Inverse design lives in :mod:`rodbench.inverse`."""
