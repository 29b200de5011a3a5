"""qmep from Python: the quenched mesoscopic elasto-plastic (QMEP) model as a numpy API.

The engine is qmep's own (the Rust library behind the ``qmep`` command, compiled into
``qmep._qmep``), so a call here and the command with the same arguments give the same result,
bit for bit:

* ``Glass(size=16, seed=1, ...)``: one prepared glass, to step slip by slip (``slip``),
  avalanche by avalanche (``avalanche``), drive (``drive_to``) and cycle (``cycle``), with its
  fields as read-only numpy arrays and its state as the document of ``qmep state``.
* ``train(amp=..., size=..., seed=..., cycles=...)``: the summary of ``qmep train --json``.
* ``readout(glass, amps, kind=..., phase=...)``: d_st and d_m of a read-out, as arrays.
* ``figure(name, realizations=..., out=None, shard=None, ...)``: a figure of the paper, run as
  ``qmep figure`` runs it, on every core; its summary as a dict.

Keywords are the command line's flags without dashes (``--avalanche-cap`` is ``avalanche_cap``,
``--lambda`` is ``lambda_``), with the command line's defaults; bad values raise ValueError with
the command line's message, unknown keywords and wrong types TypeError. Worded keywords take
the command line's words, listed in ``CHOICES`` (``rule="synchronous"``,
``strength="full-release"``, ``bulk="incompressible"``; ``bulk=float("inf")`` is refused as
``--bulk inf`` is), and the model is resolved by the library code the command line uses.
"""

import os

from ._qmep import CHOICES, FIGURES, Events, Glass, __version__, readout, readout_minimum, train
from ._qmep import _figure

__all__ = [
    "Glass", "Events", "train", "readout", "readout_minimum", "figure", "FIGURES", "CHOICES",
    "__version__",
]


def default_out(name):
    """Where ``figure(name)`` writes when no ``out`` is given: ``$QMEP_CACHE/figure/NAME``, else
    ``$XDG_CACHE_HOME/qmep/figure/NAME``, else ``~/.cache/qmep/figure/NAME``."""
    base = os.environ.get("QMEP_CACHE")
    if not base:
        xdg = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
        base = os.path.join(xdg, "qmep")
    safe = "".join(c if c.isalnum() else "_" for c in str(name))
    return os.path.join(base, "figure", safe)


def _tqdm_progress(name):
    """A progress callback drawing a tqdm bar, or None where tqdm is not installed."""
    try:
        from tqdm.auto import tqdm
    except ImportError:
        return None, None
    bar = tqdm(desc=f"{name} realizations", unit="realization")

    def report(done, total):
        if bar.total != total:
            bar.reset(total=total)
        bar.n = done
        bar.refresh()

    return report, bar


def figure(name, realizations=None, out=None, shard=None, progress=None, **kwargs):
    """Runs figure ``name`` of the paper as ``qmep figure NAME`` does and returns its summary.

    ``name``: one of ``FIGURES`` (the paper's fig2, fig3, fig4, fig5, fig6, s1, s2, s3, s4, and
    ``memories``, beyond the paper) or ``"all"`` (the paper's).
    ``realizations``: the ensemble size (default 1000, ``quick=True``: 40).
    ``out``: the directory for the panels (CSV + PNG), ``summary.json`` and the journal of
    finished realizations (default: ``default_out(name)``, a per-user cache directory).
    ``shard``: ``"K/N"`` runs only shard K of N and writes ``OUT/shard-K-of-N.json`` (combine
    shards with ``qmep merge``); the result is then ``{"shard": ..., "path": ...}``.
    ``progress``: a callable ``progress(done, total)`` called from this thread as realizations
    finish; None draws a tqdm bar where tqdm is installed; False reports nothing.
    Other keywords are ``qmep figure``'s flags: ``quick``, ``cycles``, ``amps``,
    ``readout_amps``, ``alternate`` (``memories`` only: the second training amplitude),
    ``seed`` (2024), ``fresh`` (discard an earlier run's journal),
    ``t_state`` ("budget" or "entry"), and the
    model's (``size``, ``preset``, ``prep``, ``strength``, ...).

    Returns the summary (``summary.json``) as a dict; for ``"all"``, a dict of them by figure.

    The run uses every core (rayon's pool) and releases the GIL: other Python threads keep
    running. Ctrl-C (KeyboardInterrupt) stops it cleanly: the realizations running finish and
    are kept in the journal in ``out``, and the exception says how many; calling ``figure``
    again with the same arguments resumes from there.
    """
    bar = None
    if progress is None:
        progress, bar = _tqdm_progress(name)
    elif progress is False:
        progress = None
    elif not callable(progress):
        raise TypeError("progress: expected a callable progress(done, total), None or False")
    if out is None:
        out = default_out(name)
    try:
        result = _figure(
            str(name), out=os.fspath(out), realizations=realizations, shard=shard,
            progress=progress, **kwargs
        )
    finally:
        if bar is not None:
            bar.close()
    if str(name) != "all" and shard is None:
        return result[str(name)]
    return result
