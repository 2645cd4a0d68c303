"""Run a small experiment and plot the held rate against the positioning error.

    PYTHONPATH=build/python python3 python/examples/experiment_error_sweep.py \
        scenarios/objects/ellipse40.csv --out sweep.png

The spec (docs/experiments.md) is written beside the results; every number of the plot comes
from the arrays the experiment returns (one row per cell of summary.csv).
"""

import argparse
import os
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import trigrasp

SPEC = """name = "error_sweep"
seed = 7
trials = {trials}

[[objects]]
name = "object"
file = "{object}"

[matrix]
mu = [{mu}]
methods = ["regions", "centres"]
position_error = [0.0, 0.02, 0.05, 0.1]
magnitude = [0.05]
engines = ["box2d"]
"""


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("object", help="object CSV")
    parser.add_argument("--mu", type=float, default=0.5)
    parser.add_argument("--trials", type=int, default=20, help="trials per cell")
    parser.add_argument("--work", help="folder of the spec and results (default: a temporary one)")
    parser.add_argument("--out", default="sweep.png", help="picture to write")
    args = parser.parse_args()

    work = args.work or tempfile.mkdtemp(prefix="trigrasp-sweep-")
    os.makedirs(work, exist_ok=True)
    spec = os.path.join(work, "sweep.toml")
    with open(spec, "w") as f:
        f.write(SPEC.format(trials=args.trials, object=os.path.abspath(args.object), mu=args.mu))
    exp = trigrasp.run_experiment(spec, out=os.path.join(work, "results"))

    cells = exp.cells
    fig, ax = plt.subplots(figsize=(6, 4))
    for method in np.unique(cells["method"]):
        rows = cells["method"] == method
        order = np.argsort(cells["position_error"][rows])
        error = cells["position_error"][rows][order]
        rate = cells["held_rate"][rows][order]
        low = rate - cells["ci95_low"][rows][order]
        high = cells["ci95_high"][rows][order] - rate
        ax.errorbar(error, rate, yerr=[low, high], marker="o", capsize=3, label=method)
        print(method, " ".join(f"{e:g}:{r:.3f}" for e, r in zip(error, rate)))
    ax.set_xlabel("positioning error (fraction of the perimeter)")
    ax.set_ylabel("held rate (Wilson 95%)")
    ax.set_ylim(0, 1.05)
    ax.legend()
    fig.tight_layout()
    fig.savefig(args.out, dpi=100)
    print(f"{args.out}: {len(exp.trials['trial'])} trials in {len(cells['method'])} cells, results in {work}")


if __name__ == "__main__":
    main()
