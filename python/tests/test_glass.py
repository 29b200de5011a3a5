"""Glass: arrays, steps, copies, read-outs."""

import numpy as np
import pytest

import qmep

FIELDS = ["ell", "stress", "sigma_plus", "sigma_minus", "x_plus", "x_minus"]


@pytest.fixture
def glass():
    return qmep.Glass(size=12, seed=4)


def test_fields_are_read_only_arrays_of_shape_n_by_n(glass):
    for name in FIELDS:
        a = getattr(glass, name)
        assert isinstance(a, np.ndarray)
        assert a.shape == (12, 12), name
        assert a.dtype == (np.int32 if name == "ell" else np.float64), name
        assert not a.flags.writeable, name
        with pytest.raises(ValueError):
            a[0, 0] = 1
        with pytest.raises(ValueError):
            a.setflags(write=True)


def test_scalars_and_fields_agree(glass):
    glass.drive_to(0.02)
    assert isinstance(glass.strain, float) and abs(glass.strain - 0.02) < 1e-6
    assert isinstance(glass.slips, int) and isinstance(glass.state_hash, int)
    assert glass.macro_stress == pytest.approx(glass.stress.mean(), abs=1e-12)
    assert np.allclose(glass.x_plus, glass.sigma_plus - glass.stress)
    assert np.allclose(glass.x_minus, glass.sigma_minus + glass.stress)
    assert (glass.x_plus >= 0).all() and (glass.x_minus >= 0).all(), "a driven glass is stable"
    lo, hi = glass.stability_interval
    assert lo <= glass.strain <= hi
    assert glass.params["size"] == 12


def test_fields_are_snapshots(glass):
    ell = glass.ell
    glass.cycle(0.06)
    assert not np.array_equal(ell, glass.ell), "a 0.06 cycle moves cells"
    assert ell.shape == (12, 12)


def test_a_copy_is_independent(glass):
    glass.cycle(0.04)
    c = glass.copy()
    before = (glass.state_hash, glass.slips, glass.ell.copy(), glass.strain)
    c.cycle(0.07)
    c.drive_to(0.01)
    assert (glass.state_hash, glass.slips, glass.strain) == (before[0], before[1], before[3])
    assert np.array_equal(glass.ell, before[2])
    assert c.state_hash != glass.state_hash
    # The same steps on the original give the same state as on the copy.
    glass.cycle(0.07)
    glass.drive_to(0.01)
    assert glass.state_hash == c.state_hash and np.array_equal(glass.stress, c.stress)
    import copy

    assert copy.deepcopy(glass).state_hash == glass.state_hash


def test_events_account_for_every_slip(glass):
    e = glass.cycle(0.06)
    assert e.slips == glass.slips > 0
    assert e.avalanches.sum() == e.slips == len(e.cells) == len(e.directions)
    assert e.avalanches.dtype == np.int64 and e.cells.dtype == np.int64
    assert ((e.cells >= 0) & (e.cells < 144)).all()
    assert set(np.unique(e.directions)) <= {-1, 1}
    assert e.settled and e.trigger is None and e.strain == 0.0
    d = glass.drive_to(0.05)
    assert d.avalanches.sum() == d.slips == len(d.cells)


def test_avalanche_by_avalanche_is_slip_by_slip_is_drive_to():
    """Three granularities of the same drive give the same states and the same slips."""
    a, b, c = (qmep.Glass(size=12, seed=5) for _ in range(3))
    sizes, cells_a = [], []
    while True:
        e = a.avalanche(+1, limit=0.04)
        if e.slips == 0:
            break
        assert e.settled and e.trigger == e.cells[0]
        sizes.append(e.slips)
        cells_a.extend(e.cells)
    assert a.strain == pytest.approx(0.04)
    cells_b = []
    while b.slips < a.slips:
        cells_b.extend(b.slip(+1).cells)
    assert b.is_stable and cells_b == cells_a and b.state_hash == a.state_hash
    d = c.drive_to(0.04)
    assert list(d.avalanches) == sizes and list(d.cells) == cells_a
    assert c.state_hash == a.state_hash


def test_a_slip_leaves_an_avalanche_open_and_avalanche_finishes_it():
    g = qmep.Glass(size=16, seed=1)
    while True:
        e = g.slip()
        if not e.settled:
            break
    assert not g.is_stable
    rest = g.avalanche()
    assert rest.settled and g.is_stable and rest.trigger == e.trigger
    assert rest.avalanches[0] == rest.slips + 1


def test_readout_arrays():
    g = qmep.Glass(size=12, seed=2)
    for _ in range(20):
        g.cycle(0.03)
    amps = [0.01, 0.02, 0.03, 0.04]
    s = qmep.readout(g, amps)
    p = qmep.readout(g, amps, kind="parallel", phase="in")
    o = qmep.readout(g, amps, kind="sequential", phase="out")
    for r in (s, p, o):
        assert set(r) == {"amps", "d_st", "d_m", "slips"}
        assert all(len(v) == 4 for v in r.values())
        assert r["d_st"].dtype == np.float64 and r["slips"].dtype == np.int64
        assert ((0 <= r["d_st"]) & (r["d_st"] <= 1)).all()
        assert np.allclose(r["amps"], amps, atol=1e-6)
    assert s["d_st"][0] == p["d_st"][0] and s["d_m"][0] == p["d_m"][0]
    h = g.state_hash
    qmep.readout(g, amps)
    assert g.state_hash == h, "a read-out leaves the glass alone"


def test_glass_train_is_qmep_train():
    t = qmep.train(size=12, seed=3, amp=0.04, cycles=800)
    g = qmep.Glass(size=12, seed=3)
    own = g.train(0.04, cycles=800)
    assert {k: t[k] for k in own} == own
    assert g.export_state()["training"] == {"amplitude": 0.04, "cycles": t["cycles_run"]}


def test_readout_minimum_is_the_figures_rule():
    amps = [0.01, 0.02, 0.03, 0.04, 0.05]
    assert qmep.readout_minimum(amps, [0.3, 0.2, 0.1, 0.2, 0.3]) == (0.03, 0.1)
    assert qmep.readout_minimum(amps, [0.1, 0.2, 0.3, 0.4, 0.5]) is None
    assert qmep.readout_minimum(amps, [0.0, 0.0, 0.1, 0.2, 0.3]) == (0.02, 0.0)
    with pytest.raises(ValueError, match="differ in length"):
        qmep.readout_minimum(amps, [0.1])
    # Over glasses, a dip within the noise is no minimum.
    noisy = [[0.3, 0.2, 0.1, 0.2, 0.3], [0.3, 0.1, 0.3, 0.1, 0.3]]
    assert qmep.readout_minimum(amps, noisy) is None
    steady = [[0.3, 0.2, 0.1, 0.2, 0.3], [0.3, 0.25, 0.12, 0.22, 0.3]]
    eps, d = qmep.readout_minimum(amps, steady)
    assert eps == 0.03 and d == pytest.approx(0.11)
