"""The taper of a uniformly magnetised rod (docs/physics.md, section 14): the sweep of the
moment balance with the magnetisation's torque, against the continuum's closed form and against
a profile it must give back."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from scipy.integrate import quad

from rodbench.errors import InputError
from rodbench.inverse.closed_form import natural_from_turning
from rodbench.inverse.thickness import thickness_from_turning
from rodbench.model.geometry import xy_to_turning
from rodbench.model.profile import scene_of_sections
from rodbench.model.scene import Scene
from rodbench.model.scene_static import solve_scene

LAM, CURL = 5.0, 1.0


def target_angle(s):
    """A target curling up towards a field along +y: theta = c (1 - (1 - s)^2)."""
    return CURL * (1.0 - (1.0 - s) ** 2)


def closed_form_section(s: float) -> float:
    """The continuum's ``(r / r_ref)^2`` for the target above, weightless, straight natural
    shape: ``lam / (2 sqrt(kappa(s))) int_s^1 -sin(theta - phi_B) / sqrt(kappa) ds'``, with
    ``t = sqrt(1 - s')`` taking out the free end's ``1 / sqrt(kappa)``."""
    def integrand(t):
        return 2.0 * np.cos(target_angle(1.0 - t * t)) / np.sqrt(2.0 * CURL)
    integral = quad(integrand, 0.0, np.sqrt(1.0 - s), epsabs=1e-13)[0]
    return LAM / (2.0 * np.sqrt(2.0 * CURL * (1.0 - s))) * integral


def test_the_taper_converges_to_the_continuums_closed_form():
    errors = []
    for n in (51, 101, 201):
        dl = 1.0 / (n - 1.5)                      # the mid-clamp reading: edge e at s = e dl
        s_e = np.arange(n - 1) * dl
        turning = np.diff(target_angle(np.minimum(s_e, 1.0)))
        field = Scene(magnetic_field=(0.0, 1.0), gravity_scale=0.0,
                      magnetoelastic_number=LAM * ((n - 1) / (n - 1.5)) ** 2)
        result = thickness_from_turning(turning, 0.01, 0.0, None, field)
        assert result.ok
        reference = np.array([closed_form_section(s) for s in s_e[1:-1]])
        errors.append(np.abs(result.radius_ratio[1:-1] ** 2 / reference - 1.0).max())
    assert errors[1] < 0.005
    assert errors[1] / errors[0] == pytest.approx(0.5, abs=0.05)   # first order, the clamp's
    assert errors[2] / errors[1] == pytest.approx(0.5, abs=0.05)


def closed_form_stiffness(s: float) -> float:
    """The continuum's ``EI(s) / EI`` at a fixed magnetic moment per length (only the
    stiffness tapered), weightless, straight natural shape:
    ``lam int_s^1 -sin(theta - phi_B) ds' / kappa(s)``."""
    integral = quad(lambda t: np.cos(target_angle(t)), s, 1.0, epsabs=1e-13)[0]
    return LAM * integral / (2.0 * CURL * (1.0 - s))


def test_the_stiffness_only_taper_is_section_10s_closed_form_read_for_the_stiffness():
    errors = []
    for n in (51, 101, 201):
        dl = 1.0 / (n - 1.5)
        s_e = np.arange(n - 1) * dl
        turning = np.diff(target_angle(np.minimum(s_e, 1.0)))
        field = Scene(magnetic_field=(0.0, 1.0), gravity_scale=0.0,
                      magnetoelastic_number=LAM * ((n - 1) / (n - 1.5)) ** 2)
        natural = natural_from_turning(turning, 0.01, 0.0, scene=field).natural
        kappa, kappabar = 2.0 * np.tan(turning / 2.0), 2.0 * np.tan(natural / 2.0)
        stiffness = (kappa - kappabar) / kappa    # b_j that makes the natural shape straight
        reference = np.array([closed_form_stiffness(s) for s in s_e[1:] - dl / 2.0])
        errors.append(np.abs(stiffness / reference - 1.0).max())
    assert errors[2] < 1e-4                                           # node j at (j - 1/2) dl
    assert errors[1] / errors[0] == pytest.approx(0.25, abs=0.03)      # second order
    assert errors[2] / errors[1] == pytest.approx(0.25, abs=0.03)


def test_the_sweep_gives_back_the_taper_that_made_a_target_under_field_and_weight():
    n = 61
    s = np.linspace(0.0, 1.0, n - 1)
    x = (1.2 - 0.5 * s) ** 2
    field = Scene(magnetic_field=(0.6, 0.8), magnetoelastic_number=4.0, gravity_scale=1.0)
    made = scene_of_sections(x)
    scene = replace(made, magnetic_field=field.magnetic_field,
                    magnetoelastic_number=tuple(4.0 * x))
    eq = solve_scene(np.zeros(n - 2), 0.05, 0.0, scene)
    assert eq.ok
    theta0, turning, _ = xy_to_turning(eq.xy)
    result = thickness_from_turning(turning, 0.05, theta0, None, field)
    assert result.ok
    assert np.abs(result.radius_ratio[1:] ** 2 / x[1:] - 1.0).max() < 1e-8


def test_a_graded_magnetisation_is_refused_for_the_taper():
    with pytest.raises(InputError, match="one magnetoelastic_number"):
        thickness_from_turning(np.full(9, 0.1), 0.05, 0.0, None,
                               Scene(magnetic_field=(0.0, 1.0),
                                     magnetoelastic_number=tuple(np.ones(10))))
