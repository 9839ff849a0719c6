"""Property-based tests of particle merging and splitting (section 3.2)."""
import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from evapsph.physics.merge_split import merge_and_split, split_candidates
from evapsph.engine.neighbours import NeighbourList
from evapsph.engine.records import Fields
from evapsph.physics.kernels import KERNEL_IDS, normalisation, support_radius
from evapsph.engine.state import GAS, LIQUID

DX = 1.0
H = 1.3


@st.composite
def systems(draw):
    n = draw(st.integers(6, 14))
    jitter = draw(st.floats(0.0, 0.3))
    seed = draw(st.integers(0, 2**31 - 1))
    rng = np.random.default_rng(seed)
    ii, jj = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    x = np.column_stack([ii.ravel(), jj.ravel()]).astype(float) * DX + rng.uniform(-jitter, jitter, (n * n, 2))
    r = np.hypot(x[:, 0] - n / 2, x[:, 1] - n / 2)
    phase = np.where(r < n / 4, LIQUID, GAS).astype(np.int64)
    rho = np.where(phase == LIQUID, 1000.0, 1.2) * rng.uniform(0.9, 1.1, n * n)
    m_ref = np.where(phase == LIQUID, 1000.0, 1.2) * DX * DX
    m = m_ref * np.where(phase == LIQUID, rng.uniform(0.3, 1.2, n * n), rng.uniform(0.8, 2.5, n * n))
    v = rng.normal(0, 1, (n * n, 2))
    T = rng.uniform(300, 380, n * n)
    Y = np.where(phase == GAS, rng.uniform(0, 0.5, n * n), 0.3)
    M = np.where(phase == GAS, m * Y, 0.0)
    dist = draw(st.floats(0.3, 1.0))
    dmin = draw(st.floats(0.0, 0.29))
    return x, v, rho, m, T, Y, M, phase, dist, dmin


def _nlist(x):
    kid = KERNEL_IDS["hyperbolic"]
    nl = NeighbourList(x.min(axis=0) - 3, x.max(axis=0) + 3, support_radius(kid, H), kid, H,
                       normalisation(kid, H, 2), DX)
    nl.rebuild(x)
    return nl


def _fields(x, v, rho, m, T, Y, M, phase):
    return Fields(x, v, rho, m, m / rho, np.zeros_like(m), phase, T, Y, M, np.ones(1))


@settings(max_examples=60, deadline=None)
@given(systems())
def test_merge_split_conserves_mass_momentum_energy_and_count(system):
    x, v, rho, m, T, Y, M, phase, dist, dmin = system
    before = {
        "n": (phase == LIQUID).sum() + (phase == GAS).sum(),
        "mass_l": m[phase == LIQUID].sum(), "mass_g": m[phase == GAS].sum(), "vapour": M[phase == GAS].sum(),
        "mom": (m[:, None] * v).sum(axis=0),
        "energy_l": (m * T)[phase == LIQUID].sum(), "energy_g": (m * T)[phase == GAS].sum(),
        "V": (m / rho).sum(),
    }
    n_light = int(((phase == LIQUID) & (m < 500.0)).sum())
    x0, phase0 = x.copy(), phase.copy()
    nl = _nlist(x)
    order = split_candidates(m, phase, 1.2, max(n_light, 1))
    k = merge_and_split(_fields(x, v, rho, m, T, Y, M, phase), nl.rows, 500.0, order, 0.5 * dist, dmin * dmin, False,
                        False, np.zeros((3, 3)))
    assert 0 <= k <= n_light
    assert (phase == LIQUID).sum() + (phase == GAS).sum() == before["n"]        # count constant
    assert np.isclose(m[phase == LIQUID].sum(), before["mass_l"], rtol=1e-14)    # liquid stays liquid
    assert np.isclose(m[phase == GAS].sum(), before["mass_g"], rtol=1e-14)
    assert np.isclose(M[phase == GAS].sum(), before["vapour"], rtol=1e-14)
    np.testing.assert_allclose((m[:, None] * v).sum(axis=0), before["mom"], rtol=1e-13, atol=1e-10)
    assert np.isclose((m * T)[phase == LIQUID].sum(), before["energy_l"], rtol=1e-14)
    assert np.isclose((m * T)[phase == GAS].sum(), before["energy_g"], rtol=1e-14)
    assert np.isclose((m / rho).sum(), before["V"], rtol=1e-13)                  # volume kept
    assert np.allclose(Y[phase == GAS], M[phase == GAS] / m[phase == GAS], rtol=1e-12)
    # the merged-away particles are exactly the ones that became daughters: no light liquid left
    # unless no split site was available
    if k == n_light:
        assert not ((phase == LIQUID) & (m < 500.0)).any()
    # each former liquid slot that became gas is a second daughter, `dist` from its sibling
    second = np.flatnonzero((phase0 == LIQUID) & (phase == GAS))
    assert second.size == k
    moved_gas = np.flatnonzero((phase0 == GAS) & (np.abs(x - x0).sum(axis=1) > 0))
    assert moved_gas.size == k
    for a in second:
        d = np.hypot(*(x[moved_gas] - x[a]).T)
        assert np.isclose(d, dist, rtol=1e-9).any()


def test_merging_happens_in_the_generated_systems():
    """The property test above is not vacuous: its systems do merge and split."""
    from hypothesis import find

    find(systems(), lambda sy: _count(sy) > 2)


def _count(system):
    x, v, rho, m, T, Y, M, phase, dist, dmin = (a.copy() if isinstance(a, np.ndarray) else a for a in system)
    nl = _nlist(x)
    order = split_candidates(m, phase, 1.2, 8)
    return merge_and_split(_fields(x, v, rho, m, T, Y, M, phase), nl.rows, 500.0, order, 0.5 * dist, dmin * dmin,
                           False, False, np.zeros((3, 3)))


def test_heaviest_gas_splits_first():
    m = np.array([1.0, 3.0, 2.0, 5.0, 4.0])
    phase = np.array([GAS, GAS, LIQUID, GAS, GAS])
    assert list(split_candidates(m, phase, 1.0, 1)) == [3, 4, 1, 0]
