"""figure(): the summary of `qmep figure`, the GIL released, Ctrl-C kept in the journal."""

import _thread
import json
import threading
import time

import pytest

import qmep

# A small fig2: a few seconds on two cores.
SMALL = dict(size=8, quick=True, cycles=300, amps=[0.03, 0.06], readout_amps=[0.01, 0.02])


def without_timings(summary):
    return {k: v for k, v in summary.items() if k != "wall_seconds"}


def test_summary_is_what_qmep_figure_writes(cli, tmp_path):
    py = qmep.figure("fig2", realizations=6, out=tmp_path / "py", progress=False, **SMALL)
    cli("figure", "fig2", "--realizations", 6, "--out", tmp_path / "cli", "--size", 8,
        "--quick", "--cycles", 300, "--amps", "0.03,0.06", "--readout-amps", "0.01,0.02",
        "--no-progress")
    want = json.loads((tmp_path / "cli" / "summary.json").read_text())
    assert without_timings(py) == without_timings(want)
    on_disk = json.loads((tmp_path / "py" / "summary.json").read_text())
    assert without_timings(on_disk) == without_timings(py)
    assert not list((tmp_path / "py").glob("partial-*.jsonl")), "a finished run drops its journal"


def test_progress_callback_sees_every_realization(tmp_path):
    seen = []
    qmep.figure("fig2", realizations=5, out=tmp_path, progress=lambda d, t: seen.append((d, t)),
                **SMALL)
    assert seen[-1] == (5, 5)
    assert [d for d, _ in seen] == sorted(d for d, _ in seen)


def test_the_gil_is_released(tmp_path):
    """A Python thread keeps counting while figure runs."""
    ticks = [0]
    stop = threading.Event()

    def count():
        while not stop.is_set():
            ticks[0] += 1

    t = threading.Thread(target=count)
    t.start()
    try:
        time.sleep(0.05)
        t0, n0 = time.perf_counter(), ticks[0]
        qmep.figure("fig2", realizations=24, out=tmp_path, progress=False,
                    **dict(SMALL, size=16, cycles=1000))
        elapsed, counted = time.perf_counter() - t0, ticks[0] - n0
    finally:
        stop.set()
        t.join()
    assert elapsed > 0.2, "the run is long enough to tell"
    # Holding the GIL, the counter would stand still; released, it runs ~10⁶ times a second.
    assert counted > 10_000 * elapsed, (counted, elapsed)


def test_keyboard_interrupt_keeps_the_journal_and_the_next_call_resumes(tmp_path):
    kw = dict(SMALL, size=16, cycles=1000)
    n = 30

    def interrupt_after_two(done, total):
        if done >= 2:
            _thread.interrupt_main()

    with pytest.raises(KeyboardInterrupt) as e:
        qmep.figure("fig2", realizations=n, out=tmp_path, progress=interrupt_after_two, **kw)
    assert "realizations are saved in" in str(e.value)
    assert "call figure() again with the same arguments to resume" in str(e.value)
    journals = list(tmp_path.glob("partial-fig2-*.jsonl"))
    assert len(journals) == 1
    kept = len(journals[0].read_text().splitlines()) - 1  # less the header
    assert 2 <= kept < n
    first = []
    resumed = qmep.figure("fig2", realizations=n, out=tmp_path,
                          progress=lambda d, t: first.append(d), **kw)
    assert first[0] >= kept, "the second call starts from the journal"
    assert not list(tmp_path.glob("partial-*.jsonl"))
    whole = qmep.figure("fig2", realizations=n, out=tmp_path / "whole", progress=False, **kw)
    assert without_timings(resumed) == without_timings(whole)


def test_shard_writes_the_shard_file(tmp_path):
    r = qmep.figure("fig2", realizations=6, shard="2/3", out=tmp_path, progress=False, **SMALL)
    assert r["shard"] == "2/3" and r["path"].endswith("shard-2-of-3.json")
    doc = json.loads(open(r["path"]).read())
    assert [rec["index"] for rec in doc["outcome"]["records"]] == [2, 3]


def test_a_tqdm_bar_where_tqdm_is_installed(tmp_path, monkeypatch):
    """progress=None draws a tqdm bar when tqdm imports (here a stand-in that records)."""
    import sys
    import types

    calls = []

    class Bar:
        def __init__(self, **kw):
            self.total, self.n = None, 0

        def reset(self, total):
            self.total = total

        def refresh(self):
            calls.append((self.n, self.total))

        def close(self):
            calls.append("closed")

    auto = types.ModuleType("tqdm.auto")
    auto.tqdm = Bar
    pkg = types.ModuleType("tqdm")
    pkg.auto = auto
    monkeypatch.setitem(sys.modules, "tqdm", pkg)
    monkeypatch.setitem(sys.modules, "tqdm.auto", auto)
    qmep.figure("fig2", realizations=3, out=tmp_path, **SMALL)
    assert calls[-2:] == [(3, 3), "closed"]
