"""Plan an MPEG-7 silhouette and draw its outline, its regions and their certified arcs.

    PYTHONPATH=build/python python3 python/examples/plan_silhouette.py \
        ../shared/datasets/mpeg7/apple-1.png --out apple-1.png

The regions I, J, K are runs of samples (1-based, as every output of trigrasp); the certified
arcs are the stretches of the polygon where each finger may land, as 1-based positions
(12.5 is halfway from sample 12 to sample 13).
"""

import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import trigrasp


def point_at(points, s):
    """The point at 1-based boundary position s of the closed polygon."""
    n = len(points)
    k = int(np.floor(s)) - 1
    f = s - np.floor(s)
    return (1 - f) * points[k % n] + f * points[(k + 1) % n]


def arc_points(points, begin, end, steps=50):
    """Points along the polygon from position begin to end (wrapping past N + 1)."""
    n = len(points)
    length = end - begin if end >= begin else end + n - begin
    return np.array([point_at(points, begin + length * t) for t in np.linspace(0.0, 1.0, steps)])


def run_samples(first, last, n):
    """0-based sample indices of the 1-based run first..last (wrapping)."""
    count = (last - first) % n + 1
    return (first - 1 + np.arange(count)) % n


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("png", help="silhouette PNG (light object on dark)")
    parser.add_argument("--points", type=int, default=200, help="samples of the outline")
    parser.add_argument("--mu", type=float, default=0.5, help="friction coefficient")
    parser.add_argument("--out", default="plan.png", help="picture to write")
    args = parser.parse_args()

    obj = trigrasp.Object.from_png(args.png, points=args.points)
    plan = trigrasp.plan(obj, mu=args.mu)
    grasp = plan.grasps[0]
    pts = obj.points

    fig, ax = plt.subplots(figsize=(6, 6))
    closed = np.vstack([pts, pts[:1]])
    ax.plot(closed[:, 0], closed[:, 1], color="0.6", lw=1, label="outline")
    for name, run, colour in zip("IJK", (grasp.I, grasp.J, grasp.K), ("C0", "C1", "C2")):
        idx = run_samples(*run, len(obj))
        ax.plot(pts[idx, 0], pts[idx, 1], "o", ms=3, color=colour, label=f"region {name} {run}")
    if grasp.arcs is not None:
        # Drawn a little inside the outline (along the inward normals) so both show.
        inset = 0.03 * np.ptp(pts, axis=0).max()
        for (begin, end), colour in zip(grasp.arcs, ("C0", "C1", "C2")):
            a = arc_points(pts, begin, end) + inset * arc_points(obj.normals, begin, end)
            ax.plot(a[:, 0], a[:, 1], color=colour, lw=3, label=f"certified arc {begin:.2f} to {end:.2f}")
    gap = "" if plan.gap is None else f", gap {plan.gap}"
    ax.set_title(f"{obj.name}: shortest region {grasp.min_region} samples{gap}, mu = {args.mu}")
    ax.set_aspect("equal")
    ax.legend(loc="best", fontsize=8)
    fig.savefig(args.out, dpi=100)
    print(f"{args.out}: {obj.name}, {len(obj)} points, I {grasp.I}, J {grasp.J}, K {grasp.K}, "
          f"shortest region {grasp.min_region}")


if __name__ == "__main__":
    main()
