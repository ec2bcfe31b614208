"""The predictor-corrector continuation of ``solve_static``: few steps, and no branch jumps.

The reference is :func:`rodbench.model.inextensible.follow_load`, a plain continuation in
equal load steps (docs/physics.md, section 7).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import rodbench
from rodbench.model import _inextensible_kernels as kernels
from rodbench.model.inextensible import follow_load
from rodbench.model.parameters import gravity_weight
from rodbench.studies.branch import node_distance
from rodbench.studies.forward import full_load_newton, soft_natural

# Rod 1045 of ``bench branch --samples 2000 --seed 1`` (N = 81, L/L_gb = 33.8, clamp
# horizontal): its stable branch folds at load fraction 0.524133 (both reference
# continuations). A predictor-corrector step of 1.7e-4 in load across the fold, accepted on its
# contraction alone (0.19), landed on the branch the rod snaps to with a first correction of
# 1.59 rad from a far shorter prediction; the bend check (MAX_BEND) rejects it.
FOLD_NATURAL = np.array([
    0.3735911144732993   , -0.38491631089014094  , -0.885803046361228    ,
    -0.20577841445765233  ,  0.7960283795931962   ,  0.8660348662174004   ,
    -0.9476182264751761   ,  0.3605371832103291   , -0.1705758575481428   ,
    -0.5171689916133414   , -0.5162862877325974   , -0.18280650979579344  ,
    0.45040303158731065  , -0.0737816615212543   ,  0.4136024768274572   ,
    0.5433068876554817   , -0.08943843327599646  , -0.3043362885479207   ,
    0.09743410187548757  ,  0.12668865014021793  ,  0.09481020861642307  ,
    -0.08816870042681496  , -0.37317982949698036  , -0.3557666663217765   ,
    0.21946182131222938  ,  0.36425821809819586  ,  0.23094189900115297  ,
    0.20142680158992932  , -0.16630660675825856  , -0.4321108245112325   ,
    -0.22720596338395832  ,  0.3093143103103258   , -0.5788948601640854   ,
    0.06166186924859357  ,  0.023829887379157103 , -0.1607415122394859   ,
    -0.6973784960138212   ,  0.1202577743614205   , -0.06513976365751147  ,
    0.06857374443671159  , -0.35315676509958893  , -0.1830464728531943   ,
    -0.07459520735657438  , -0.8224203236325099   ,  0.01103867382764403  ,
    -0.4135024068844408   ,  0.0027327785136307885, -0.9143368259596034   ,
    -0.012577965846949299 ,  0.058387265069856226 , -0.43156013832607387  ,
    -0.8745553077983309   ,  0.43121236472071395  , -0.5285341769944776   ,
    0.1608735286372241   ,  0.1117373122437799   ,  0.7743655205091616   ,
    1.167270606327888    , -0.1959453128377715   , -0.31320394188401113  ,
    -0.04637850729486701  ,  0.0862124710925229   ,  0.6448071519399546   ,
    -0.5783599019511477   ,  0.46512328587770657  , -0.22814930159261576  ,
    -0.6994441201188616   , -0.19820940151800762  , -0.327112184090225    ,
    -0.17228583717363094  , -0.2993388805265896   , -0.18932099753161222  ,
    -0.1965425681143464   , -0.032668940673631026 ,  0.8159460946003595   ,
    0.2856910156661784   ,  0.3170789290003718   ,  0.11731032523640268  ,
    0.42649006402208883,
])
FOLD_RATIO = 0.42235907242670184
FOLD_LOAD = 0.5241333419

# Rod 1255 of the same sample (N = 60, L/L_gb = 49.0, clamp upright): the branch turns
# sharply near load fraction 1.5e-4 (an imperfect heavy column past its buckling load), so
# sharply that the bend check rejects every step there, yet it reaches full load without a
# fold; the careful continuation follows it.
TURN_NATURAL = np.array([
    3.7338941753576604e-01,  1.2652052249715828e-01,  7.8024432658548515e-01,
    -9.2847432163260954e-02,  4.5114012804315812e-01, -5.2622017950851585e-01,
    -4.3783927919368448e-01,  2.8204794566666958e-01,  1.2878705232695531e-01,
    -1.9750805016181786e-01,  1.5180299994148475e-01, -3.0209326422309563e-01,
    -1.0198943791496334e-02,  2.0438393510941771e-01, -6.0941067158518936e-01,
    -3.1446176868900033e-01,  8.9579448900513614e-02, -4.9593984474001301e-01,
    1.9675819831246227e-01, -3.0269957943786308e-01, -3.6987005892932974e-02,
    5.7018285281128667e-01, -2.0965342099381751e-02, -3.2856013329759881e-01,
    1.3900596643107160e-01, -2.7541121953594905e-01,  1.3975099176774428e-01,
    1.0486362117473674e-04,  7.9197189472509436e-02,  2.8467660883650242e-01,
    -1.5417977271309937e-02, -4.0228134633593637e-01, -1.3658575510387605e-01,
    2.7377551990317650e-01,  9.8924265420151217e-02, -4.9193397235232250e-01,
    2.7784143728468130e-01,  1.8570125896252082e-01, -3.8454454215464715e-02,
    3.4254552788740494e-01, -8.3299125001515872e-02, -4.6257408645777431e-01,
    2.1840192351741577e-01,  9.5727542628318854e-02,  2.9044915821852899e-02,
    5.5518208032269617e-02, -6.1310537953615674e-01,  6.3987040131804362e-01,
    4.4497353105572635e-01,  5.8176962802912797e-02, -4.0236867641649687e-01,
    1.0281926725049254e-01, -1.0901916565759398e-01,  6.3156121807170007e-02,
    -4.1685789973402970e-01, -3.5817427424603676e-01, -2.7467407228177629e-02,
    5.9482183428044046e-02,
])
TURN_RATIO = 0.8304218859074487


def test_a_fold_is_flagged_not_stepped_over():
    eq = rodbench.solve_static(FOLD_NATURAL, FOLD_RATIO, 0.0)
    ref = follow_load(FOLD_NATURAL, FOLD_RATIO, 0.0, steps=400)
    assert ref.fold and ref.fold_load == pytest.approx(FOLD_LOAD, abs=1e-8)
    assert eq.fold and eq.fold_load == pytest.approx(FOLD_LOAD, abs=1e-5)
    assert eq.fold_load <= FOLD_LOAD


def test_a_sharp_turn_is_followed_to_full_load():
    eq = rodbench.solve_static(TURN_NATURAL, TURN_RATIO, math.pi / 2)
    ref = follow_load(TURN_NATURAL, TURN_RATIO, math.pi / 2, steps=4000)
    assert ref.converged and eq.ok and not eq.fold
    assert node_distance(eq.xy, ref.xy) < 1e-6


@pytest.mark.parametrize(("length", "most_steps"), [(5.0, 5), (10.0, 7), (50.0, 13)])
def test_soft_rods_take_a_handful_of_steps_on_the_fine_branch(length, most_steps):
    natural = soft_natural(101)
    eq = rodbench.solve_static(natural, length / 100)
    assert eq.ok and not eq.fold and eq.info["branch_certificate"] <= 0.0
    assert 0 < eq.info["continuation_steps"] <= most_steps
    ref = follow_load(natural, length / 100, steps=4000)
    assert node_distance(eq.xy, ref.xy) < 1e-6
    # the yardstick solves the same energy: where it lands on the same branch, same shape
    newton = full_load_newton(natural, length / 100)
    assert newton.converged
    if node_distance(newton.xy, ref.xy) < 1e-3:
        assert node_distance(newton.xy, eq.xy) < 1e-6


def _equilibrium_state(natural, ratio):
    eq = rodbench.solve_static(natural, ratio)
    w, kappabar, _ = kernels.natural_state(natural, 0.0)
    theta = np.concatenate(([0.0], np.cumsum(eq.turning)))
    return theta, kappabar, gravity_weight(ratio), w


def test_corrector_rejects_a_correction_much_longer_than_the_prediction():
    natural = soft_natural(41)
    theta, kappabar, gamma, w = _equilibrium_state(natural, 5.0 / 40)
    far = theta.copy()
    far[-10:] += 0.4  # a shape 0.4 rad off near the free end, at the same load
    for predicted, accepted in ((0.01, False), (2.0, True)):
        work = np.zeros((kernels.N_WORK, theta.size))
        trial = far.copy()
        ok, converged, _, first, contraction, _, _ = kernels.corrector(
            trial, kappabar, None, w, None, gamma, predicted, 1e-11, 0.0, 100, kernels.STABLE_PIVOT,
            work)
        assert first > 0.1 and ok == accepted
        if accepted:
            assert converged and contraction <= kernels.MAX_CONTRACTION
            assert np.abs(trial - theta).max() < 1e-8
