"""The Python API against the command line: same arguments, same documents, bit for bit."""

import pytest

import qmep

# Keywords of qmep.train, the same as the flags of qmep train.
TRAIN_SAMPLES = [
    dict(size=16, seed=1, amp=0.03, cycles=1000),
    dict(size=16, seed=7, amp=0.06, cycles=300),
    dict(size=8, seed=3, amp=0.045, cycles=2000, preset="physical"),
    dict(size=12, seed=2, amp=0.02, cycles=200, prep="fresh"),
    dict(size=10, seed=5, amp=0.08, cycles=100, strength=1.3, rule="sequential"),
    dict(size=8, seed=11, amp=0.05, cycles=500, prep="aged:2:0.25", lambda_=0.12),
    # The model's words, as the command line spells them.
    dict(size=8, seed=2, amp=0.05, cycles=200, rule="synchronous", strength="full-release",
         bulk="incompressible", discretization="sin"),
    dict(size=8, seed=6, amp=0.05, cycles=200, rule="hybrid", bulk=3.0, prep="cut:0.5:0.5"),
]


def flags(kw):
    """Keywords as command-line flags."""
    out = []
    for k, v in kw.items():
        k = "lambda" if k == "lambda_" else k
        out += ["--" + k.replace("_", "-"), str(v)]
    return out


@pytest.mark.parametrize("kw", TRAIN_SAMPLES, ids=lambda kw: f"n{kw['size']}s{kw['seed']}")
def test_train_equals_qmep_train_json(cli, kw):
    py = qmep.train(**kw)
    want = cli.json("train", *flags(kw), "--json")
    del want["seconds"]
    assert py == want
    assert list(py) == list(want), "same keys in the same order"


@pytest.mark.parametrize(
    "kw", [dict(size=8, seed=3), dict(size=16, seed=1), dict(size=8, seed=4, prep="fresh")]
)
def test_export_state_equals_qmep_state(cli, kw):
    g = qmep.Glass(**kw)
    text = cli("state", *flags(kw), "--format", "json")
    assert g.export_state(format="json") == text.rstrip("\n")
    assert g.export_state() == cli.json("state", *flags(kw))


def test_state_after_cycles_equals_qmep_state_with_amp(cli):
    g = qmep.Glass(size=12, seed=9)
    for k in (1, 2, 3):
        g.cycle(0.05)
        want = cli.json("state", "--size", 12, "--seed", 9, "--amp", 0.05, "--cycles", k)
        assert g.state_hash == want["hash"]
        assert g.export_state() == want
    ron = cli(
        "state", "--size", 12, "--seed", 9, "--amp", 0.05, "--cycles", 3,
        "--format", "ron", "--pretty",
    )
    assert g.export_state(format="ron", pretty=True) == ron.rstrip("\n")


def test_glass_trained_by_cycles_reaches_the_train_hash():
    """qmep.train's T-state is the state after its cycles_run cycles of the same glass."""
    t = qmep.train(size=16, seed=1, amp=0.03, cycles=1000)
    g = qmep.Glass(size=16, seed=1)
    for _ in range(t["cycles_run"]):
        g.cycle(0.03)
    assert f"{g.state_hash:016x}" == t["hash"]


# Words the command line refuses, refused by Python with the command line's message: the words
# of before the one vocabulary (sync, full, inf), a float infinity, a kernel whose self term is
# above 2.
REFUSED = [
    (dict(rule="sync"), ["--rule", "sync"]),
    (dict(strength="full"), ["--strength", "full"]),
    (dict(bulk="inf"), ["--bulk", "inf"]),
    (dict(bulk=float("inf")), ["--bulk", "inf"]),
    (dict(strength=3.0), ["--strength", "3"]),
    (dict(discretization="sine"), ["--discretization", "sine"]),
]


@pytest.mark.parametrize("kw, args", REFUSED, ids=lambda v: str(v))
def test_refused_as_the_command_line_refuses(cli, kw, args):
    with pytest.raises(ValueError) as e:
        qmep.train(size=8, seed=1, amp=0.05, cycles=10, **kw)
    code, stderr = cli.fails("train", "--size", 8, "--amp", 0.05, "--cycles", 10, *args)
    assert code == 2
    assert str(e.value) in stderr, (str(e.value), stderr)


def test_choices_are_the_command_line_words(cli):
    """qmep.CHOICES lists what `qmep train --help` lists for each worded flag."""
    help_text = " ".join(cli("train", "--help").split())  # as one line, however it wraps
    for key in ("preset", "prep", "strength", "discretization", "bulk", "rule"):
        words = [w for w, _ in qmep.CHOICES[key]]
        assert words, key
        for w, means in qmep.CHOICES[key]:
            assert f"{w}: {' '.join(means.split())}" in help_text, (key, w)
    assert [w for w, _ in qmep.CHOICES["rule"]] == ["sequential", "synchronous", "hybrid"]


def test_figures_are_the_command_lines(cli):
    """qmep.FIGURES: the paper's figures, then those beyond it, as `qmep figure --help` names
    them; "all" runs the paper's."""
    help_text = " ".join(cli("figure", "--help").split())
    assert qmep.FIGURES[:9] == ["fig2", "fig3", "fig4", "fig5", "fig6", "s1", "s2", "s3", "s4"]
    assert "memories" in qmep.FIGURES and "all" not in qmep.FIGURES
    for name in qmep.FIGURES:
        assert name in help_text, name
