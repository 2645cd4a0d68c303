"""Validate a plan in two engines, paired trial by trial, and print the held rates.

    PYTHONPATH=build/python python3 python/examples/validate_two_engines.py \
        scenarios/objects/ellipse40.csv --trials 50
"""

import argparse

import trigrasp


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("object", help="object CSV (x,y or x,y,theta)")
    parser.add_argument("--mu", type=float, default=0.5)
    parser.add_argument("--trials", type=int, default=50, help="trials per arm")
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()

    names = [e["name"] for e in trigrasp.engines()][:2]
    obj = trigrasp.Object.from_csv(args.object)
    report = trigrasp.validate(obj, args.mu, trials=args.trials, seed=args.seed, engine=names)
    for r in report.results:
        for arm in ("regions", "baseline"):
            a = r[arm]
            print(f"{r['engine']['name']:>7} {arm:>8}: held {a['held']}/{a['trials']} = {a['held_rate']:.3f} "
                  f"[{a['ci95'][0]:.3f}, {a['ci95'][1]:.3f}]")
    if report.agreement is not None:
        a = report.agreement
        print(f"paired trials: {a['agree']}/{a['trials']} agree ({a['rate']:.3f})")


if __name__ == "__main__":
    main()
