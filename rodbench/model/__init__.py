"""The forward model: the inextensible static solver, the paper's dynamic DER model, the
closed-form inverse and its sensitivities, the continuum elastica reference, geometry, error
measures and physical parameters."""
