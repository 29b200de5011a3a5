"""Memory of the training amplitude, from Python: 32 glasses trained over a grid of ε_T.

For every training amplitude ε_T of the grid, 32 glasses (16 × 16, the paper preset) are
trained until their T-state repeats (at most --cycles cycles), and each trained glass is read
out sequentially at increasing amplitudes ε_R. Plotted against ε_T:

* the fraction of glasses that reached a limit cycle;
* d_st^min, the memory minimum of the mean read-out curve d_st(ε_R) (the rule of the figures,
  ``qmep.readout_minimum``: a dip at least 3 standard errors over the glasses deep), with the
  ε_R where it lies.

Run it as a script (``python examples/notebook.py``, a couple of minutes on two cores: the
glasses are trained on a thread pool, and qmep releases the GIL while it trains), or cell by
cell in a notebook (the ``# %%`` markers are cells in Jupyter, VS Code and Spyder). Needs
``pip install ./python matplotlib``.
"""

# %%
import argparse
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np

import qmep

parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
parser.add_argument("--glasses", type=int, default=32, help="glasses per ε_T (32)")
parser.add_argument("--size", type=int, default=16, help="lattice side N (16)")
parser.add_argument("--cycles", type=int, default=2000, help="training budget 𝒩_T (2000)")
parser.add_argument("--threads", type=int, default=2, help="training threads (2)")
parser.add_argument("--out", default="notebook.png", help="the figure (notebook.png)")
args, _ = parser.parse_known_args()  # known only: a notebook kernel passes its own

eps_T = np.round(np.arange(0.01, 0.1201, 0.01), 4)  # training amplitudes
eps_R = np.round(np.arange(0.005, 0.1501, 0.005), 4)  # read-out amplitudes


# %%
def one_glass(job):
    """Trains glass `seed` at `amp` and reads it out: (reached a limit cycle?, d_st curve)."""
    amp, seed = job
    g = qmep.Glass(size=args.size, seed=seed)
    t = g.train(amp, cycles=args.cycles)
    return t["class"] != "none", qmep.readout(g, eps_R)["d_st"]


t0 = time.perf_counter()
jobs = [(amp, seed) for amp in eps_T for seed in range(1, args.glasses + 1)]
with ThreadPoolExecutor(args.threads) as pool:
    results = list(pool.map(one_glass, jobs))
print(f"{len(jobs)} glasses trained and read out in {time.perf_counter() - t0:.1f} s")

# %%
fraction, d_min, eps_min = [], [], []
for k, amp in enumerate(eps_T):
    mine = results[k * args.glasses : (k + 1) * args.glasses]
    fraction.append(np.mean([cyclic for cyclic, _ in mine]))
    m = qmep.readout_minimum(eps_R, [d for _, d in mine])
    eps_min.append(m[0] if m else np.nan)
    d_min.append(m[1] if m else np.nan)
    print(f"ε_T = {amp:.3f}: limit cycles {fraction[-1]:.2f}, d_st^min = {d_min[-1]:.3f} "
          f"at ε_R = {eps_min[-1]:.3f}")

# %%
import matplotlib  # noqa: E402

if __name__ == "__main__":
    matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

fig, (a, b) = plt.subplots(1, 2, figsize=(9, 3.6), constrained_layout=True)
a.plot(eps_T, fraction, "o-")
a.set(xlabel=r"training amplitude $\epsilon_T$", ylabel="fraction with a limit cycle",
      ylim=(-0.05, 1.05))
b.plot(eps_T, d_min, "o-", label=r"$d_\mathrm{st}^\mathrm{min}$")
b.plot(eps_T, eps_min, "s--", label=r"$\epsilon_R^\mathrm{min}$, where it lies")
b.plot(eps_T, eps_T, ":", color="grey", label=r"$\epsilon_R = \epsilon_T$")
b.set(xlabel=r"training amplitude $\epsilon_T$",
      ylabel=r"$d_\mathrm{st}^\mathrm{min}$, $\epsilon_R^\mathrm{min}$")
b.legend()
fig.suptitle(f"{args.glasses} glasses {args.size}×{args.size} per $\\epsilon_T$, "
             f"$\\mathcal{{N}}_T$ = {args.cycles}, sequential read-out")
fig.savefig(args.out, dpi=120)
print(f"wrote {args.out}")
