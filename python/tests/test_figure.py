"""figure(): the summary of `qmep figure`, the GIL released, Ctrl-C kept in the journal.

One small fig2 run (the `run` fixture) serves several tests: its summary is compared with the
command line's, its progress reports are checked, a second Python thread counts while it runs,
and the interrupted-then-resumed run must end with the same summary.
"""

import _thread
import json
import signal
import threading
import time

import pytest

import qmep

# A small fig2: 8×8 glasses, 300 training cycles, two amplitudes (about 0.5 s for N of them on
# a loaded 2-core machine, half of it writing the panels).
SMALL = dict(size=8, quick=True, cycles=300, amps=[0.03, 0.06], readout_amps=[0.01, 0.02])
SMALL_FLAGS = ["--size", 8, "--quick", "--cycles", 300, "--amps", "0.03,0.06",
               "--readout-amps", "0.01,0.02"]
# Enough realizations that an interrupt after the second lands well before the last (progress
# is reported every 20 ms; a realization takes a few ms per core).
N = 60
TICK = 0.01


def without_timings(summary):
    return {k: v for k, v in summary.items() if k != "wall_seconds"}


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    """The shared run: its summary, its progress reports, its wall time, and how often a second
    Python thread (sleeping TICK between counts) counted while it ran."""
    out = tmp_path_factory.mktemp("fig2")
    seen, ticks, stop = [], [0], threading.Event()

    def count():
        while not stop.is_set():
            time.sleep(TICK)
            ticks[0] += 1

    t = threading.Thread(target=count)
    t.start()
    try:
        t0, n0 = time.perf_counter(), ticks[0]
        summary = qmep.figure("fig2", realizations=N, out=out,
                              progress=lambda d, total: seen.append((d, total)), **SMALL)
        elapsed, counted = time.perf_counter() - t0, ticks[0] - n0
    finally:
        stop.set()
        t.join()
    return dict(summary=summary, out=out, seen=seen, elapsed=elapsed, counted=counted)


def test_summary_is_what_qmep_figure_writes(cli, run, tmp_path):
    cli("figure", "fig2", "--realizations", N, "--out", tmp_path, *SMALL_FLAGS, "--no-progress")
    want = json.loads((tmp_path / "summary.json").read_text())
    assert without_timings(run["summary"]) == without_timings(want)
    on_disk = json.loads((run["out"] / "summary.json").read_text())
    assert without_timings(on_disk) == without_timings(run["summary"])
    assert not list(run["out"].glob("partial-*.jsonl")), "a finished run drops its journal"


def test_progress_callback_sees_every_realization(run):
    seen = run["seen"]
    assert seen[-1] == (N, N)
    assert [d for d, _ in seen] == sorted(d for d, _ in seen)
    assert all(total == N for _, total in seen)


def test_the_gil_is_released(run):
    """A Python thread keeps counting while figure runs. With the GIL held, it would count only
    when the waiting thread calls the progress callback (at most once per report); released, it
    counts every TICK."""
    elapsed, counted = run["elapsed"], run["counted"]
    assert elapsed > 0.1, f"the run ({elapsed:.3f} s) is long enough to tell"
    assert counted >= 5 and counted > 0.4 * elapsed / TICK, (counted, elapsed)


def test_keyboard_interrupt_keeps_the_journal_and_the_next_call_resumes(run, tmp_path):
    calls = []

    def interrupt_after_two(done, total):
        calls.append(done)
        if done >= 2:
            _thread.interrupt_main()

    # interrupt_main() acts only where Python handles SIGINT. A Python started with SIGINT
    # ignored (a background job of a non-interactive shell, as CI scripts often run) never
    # installs its handler, and the interrupt would silently do nothing: install it here.
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        qmep.figure("fig2", realizations=N, out=tmp_path, progress=interrupt_after_two, **SMALL)
    except KeyboardInterrupt as e:
        message = str(e)
    else:
        # Said with the reports seen, so that a failure tells which side lost the interrupt.
        pytest.fail(f"no KeyboardInterrupt; the progress callback saw done = {calls}")
    finally:
        signal.signal(signal.SIGINT, previous)
    assert "realizations are saved in" in message, (message, calls)
    assert "call figure() again with the same arguments to resume" in message
    journals = list(tmp_path.glob("partial-fig2-*.jsonl"))
    assert len(journals) == 1
    kept = len(journals[0].read_text().splitlines()) - 1  # less the header
    assert 2 <= kept < N
    first = []
    resumed = qmep.figure("fig2", realizations=N, out=tmp_path,
                          progress=lambda d, t: first.append(d), **SMALL)
    assert first[0] >= kept, "the second call starts from the journal"
    assert not list(tmp_path.glob("partial-*.jsonl"))
    assert without_timings(resumed) == without_timings(run["summary"])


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
    qmep.figure("fig2", realizations=2, out=tmp_path, **SMALL)
    assert calls[-2:] == [(2, 2), "closed"]
