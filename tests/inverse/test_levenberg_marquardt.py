"""The one Levenberg-Marquardt iteration and the regularisation every fit shares
(:mod:`rodbench.inverse.levenberg_marquardt`, :mod:`rodbench.inverse.regularisation`)."""

from __future__ import annotations

import numpy as np
import pytest

from rodbench.inverse.levenberg_marquardt import LMIterate, levenberg_marquardt
from rodbench.inverse.regularisation import (
    DISCREPANCY_BAND,
    discrepancy_principle,
    estimate_noise,
    second_differences,
)
from rodbench.model.geometry import turning_to_xy


class _Curve:
    """``r(x) = (cos x_i - c_i, sin x_i - s_i)``: points on the unit circle at angles ``x``
    fitted to noisy ones, with ``R = D2`` (a nonlinear problem whose fit is known)."""

    gain_rtol = 1e-15
    exact_rms = 1e-15

    def __init__(self, points: np.ndarray, scaled: bool) -> None:
        self.points, self.scaled = points, scaled
        self.reg = second_differences(points.shape[0])

    def evaluate(self, x: np.ndarray, alpha: float) -> LMIterate:
        r = (np.column_stack((np.cos(x), np.sin(x))) - self.points).ravel()
        return LMIterate(x, r, float(np.sum((self.reg @ x) ** 2)), alpha, True)

    def jacobian(self, fit: LMIterate) -> np.ndarray:
        m = fit.x.size
        jac = np.zeros((m, 2, m))
        jac[np.arange(m), 0, np.arange(m)] = -np.sin(fit.x)
        jac[np.arange(m), 1, np.arange(m)] = np.cos(fit.x)
        return jac.reshape(2 * m, m)

    def project(self, x: np.ndarray) -> np.ndarray:
        return x

    def damping(self, normal: np.ndarray) -> np.ndarray:
        return np.diag(normal) if self.scaled else np.ones(normal.shape[0])

    def fit_at(self, fit: LMIterate, alpha: float) -> LMIterate:
        return levenberg_marquardt(self, fit.at(alpha), 200)


def _noisy_arc(sigma: float, m: int = 40, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    angles = np.linspace(0.0, 2.0, m)
    points = np.column_stack((np.cos(angles), np.sin(angles)))
    return angles, points + np.random.default_rng(seed).normal(0.0, sigma, points.shape)


def test_second_differences_annihilate_straight_lines():
    d2 = second_differences(7)
    assert d2.shape == (5, 7)
    assert np.allclose(d2 @ np.arange(7.0), 0.0)
    assert np.allclose(d2 @ np.arange(7.0) ** 2, 2.0)
    assert second_differences(2).shape == (0, 2)


@pytest.mark.parametrize("scaled", [False, True])
def test_iteration_reaches_the_stationary_point_of_the_regularised_cost(scaled):
    angles, points = _noisy_arc(0.05)
    problem = _Curve(points, scaled)
    alpha = 0.3
    fit = problem.fit_at(problem.evaluate(angles + 0.3, 0.0), alpha)
    grad = problem.jacobian(fit).T @ fit.residuals + alpha * problem.reg.T @ (problem.reg @ fit.x)
    assert np.max(np.abs(grad)) < 1e-8
    # without noise the points themselves are the fit, to round-off
    exact = _Curve(np.column_stack((np.cos(angles), np.sin(angles))), scaled)
    fit = exact.fit_at(exact.evaluate(angles + 0.3, 0.0), 0.0)
    assert np.max(np.abs(fit.x - angles)) < 1e-12


def test_discrepancy_principle_meets_the_level_from_below():
    angles, points = _noisy_arc(0.05)
    problem = _Curve(points, scaled=False)
    start = problem.fit_at(problem.evaluate(angles, 0.0), 0.0)
    level = 0.06  # RMS 0.056 unregularised, 0.064 at alpha = 10
    fit, alpha = discrepancy_principle(problem.fit_at, start, level, (-8.0, 4.0))
    assert alpha > 0.0 and fit.alpha == alpha
    assert DISCREPANCY_BAND * level <= fit.rms <= level
    assert problem.fit_at(fit, 10.0 * alpha).rms > level  # the residual grows with alpha


def test_estimate_noise_reads_the_noise_of_a_smooth_target():
    clean = turning_to_xy(np.full(98, 0.02))
    sigma = 1e-3
    noisy = clean + np.random.default_rng(1).normal(0.0, sigma * 99, clean.shape)
    assert estimate_noise(noisy) == pytest.approx(sigma, rel=0.3)
    assert estimate_noise(clean) < 1e-9
