"""Reproduce the paper's figure sigma-2nd-mode (growth rate about the second mode against lambda,
L_y = 2) with Matplotlib: N = 2 (eq. growth-rate-2nd-app) and N = 8, 1000 lambdas each in one
call. Headless: `python figure_sigma.py out.png`."""

import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import fluttering

lam = np.logspace(-3, 3, 1000)
fig, ax = plt.subplots(figsize=(5, 3.6), dpi=150)
for n, style in [(2, "-"), (8, "--")]:
    ax.loglog(lam, fluttering.sweep(lam=lam, n=n, ly=2.0), style, label=f"N = {n}")
ax.set_xlabel(r"$\lambda$")
ax.set_ylabel(r"$\sigma$ (nondimensional)")
ax.set_title(r"growth rate about the second mode, $L_y = 2$")
ax.legend(loc="lower right")
fig.tight_layout()
fig.savefig(sys.argv[1] if len(sys.argv) > 1 else "sigma-2nd-mode.png")
