"""Bad input raises ValueError or TypeError with the command line's words."""

import pytest

import qmep


@pytest.mark.parametrize(
    "kw, exc, words",
    [
        (dict(size=3), ValueError, "invalid --size 3: expected an integer from 4 to 1024"),
        (dict(size=-5), ValueError, "invalid --size -5"),
        (dict(kappa=-1.0), ValueError, "invalid --kappa -1"),
        (dict(lambda_=0.0), ValueError, "invalid --lambda 0"),
        (dict(strength="strong"), ValueError, "invalid --strength strong"),
        (dict(rule="async"), ValueError, "invalid --rule async: expected sequential"),
        (dict(prep="frsh"), ValueError, "did you mean `fresh`"),
        (dict(prep="aged:x"), ValueError, "the number of sweeps `x` must be a number"),
        (dict(preset="papr"), ValueError, "did you mean `paper`"),
        (dict(seed=-1), ValueError, "invalid seed -1"),
        (dict(kapa=2.0), TypeError, "unexpected keyword argument 'kapa'; did you mean `kappa`"),
        (dict(size=16.5), TypeError, "integer"),
        (dict(eta="one"), TypeError, "eta: expected a number, not str"),
        (dict(seed="x"), TypeError, "expected an integer"),
    ],
)
def test_bad_glass(kw, exc, words):
    with pytest.raises(exc) as e:
        qmep.Glass(**kw)
    assert words in str(e.value)


def test_bad_training():
    with pytest.raises(ValueError, match=r"invalid --amp 0: expected a positive strain"):
        qmep.train(amp=0.0)
    with pytest.raises(ValueError, match=r"invalid --amp 1000000: the largest strain"):
        qmep.train(amp=1e6)
    with pytest.raises(ValueError, match=r"invalid --cycles 0: expected at least 1 cycle"):
        qmep.train(amp=0.05, cycles=0)
    with pytest.raises(TypeError, match="amp"):
        qmep.train(size=8)


def test_bad_steps():
    g = qmep.Glass(size=8, seed=1)
    with pytest.raises(ValueError, match="invalid direction 0"):
        g.slip(0)
    with pytest.raises(ValueError, match="invalid limit -0.1"):
        g.avalanche(+1, limit=-0.1)
    with pytest.raises(ValueError, match="limit"):
        g.avalanche(+1, limit=1e9)
    with pytest.raises(ValueError, match="target strain"):
        g.drive_to(float("nan"))
    with pytest.raises(ValueError, match="invalid amp -0.05"):
        g.cycle(-0.05)
    with pytest.raises(ValueError, match='invalid phase "up"'):
        g.cycle(0.05, phase="up")
    with pytest.raises(ValueError, match="unknown format `xml`"):
        g.export_state(format="xml")


def test_bad_readout():
    g = qmep.Glass(size=8, seed=1)
    with pytest.raises(ValueError, match='invalid kind "sequental".*did you mean `sequential`'):
        qmep.readout(g, [0.01], kind="sequental")
    with pytest.raises(ValueError, match="at least one"):
        qmep.readout(g, [])
    with pytest.raises(ValueError, match="invalid read-out amplitude 0"):
        qmep.readout(g, [0.01, 0.0])
    g.drive_to(0.01)
    with pytest.raises(ValueError, match=r"drive_to\(0\) first"):
        qmep.readout(g, [0.01])


def test_bad_figure(tmp_path):
    with pytest.raises(ValueError, match='unknown figure "fig9"'):
        qmep.figure("fig9", out=tmp_path, progress=False)
    with pytest.raises(ValueError, match="--realizations must be at least 1"):
        qmep.figure("fig2", realizations=0, out=tmp_path, progress=False)
    with pytest.raises(ValueError, match="shard"):
        qmep.figure("fig2", shard="3/2", out=tmp_path, progress=False)
    with pytest.raises(ValueError, match="amplitudes must be increasing"):
        qmep.figure("fig2", amps=[0.05, 0.03], out=tmp_path, progress=False)
    with pytest.raises(ValueError, match="--alternate applies to `qmep figure memories` only"):
        qmep.figure("fig2", alternate=0.03, out=tmp_path, progress=False)
    with pytest.raises(TypeError, match="did you mean `realizations`"):
        qmep.figure("fig2", realisations=3, out=tmp_path, progress=False)
    with pytest.raises(TypeError, match="progress"):
        qmep.figure("fig2", out=tmp_path, progress=3)
