"""Map sigma t_p of the nonlinear (finite-Delta) model over (lambda, Delta) in parallel.

Every call releases the GIL, so threads run in parallel; a process pool works the same way.
The same map with Dask: `dask.bag.from_sequence(grid).map(run).compute()`; on a cluster with
Slurm, a job array runs one shard each of the CLI's sweep (`fluttering sweep stability ...
--shard $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT`), or this script with the grid cut by the
task id. Usage: `python scale_out.py [workers]` (a coarse resolution keeps it short)."""

import concurrent.futures
import itertools
import sys

import fluttering


def run(point):
    lam, delta = point
    r = fluttering.simulate(lam=lam, delta=delta, finite=True, modes=8, panels=48, grid=48)
    return lam, delta, r["sigma_t_peak"]


if __name__ == "__main__":
    workers = int(sys.argv[1]) if len(sys.argv) > 1 else 2
    grid = list(itertools.product([0.1, 1.0, 10.0], [0.01, 0.03]))
    with concurrent.futures.ThreadPoolExecutor(max_workers=workers) as pool:
        for lam, delta, stp in pool.map(run, grid):
            print(f"lambda = {lam:6.2f}  Delta = {delta:.2f}  sigma t_p = {stp:.4f}")
