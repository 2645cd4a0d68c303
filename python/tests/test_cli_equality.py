"""The same numbers as the CLI for the same inputs and seed, bit for bit: plan, simulate,
validate, judge and an experiment (the module and the CLI call the same library functions)."""

import os
from pathlib import Path

import pytest

import trigrasp
from conftest import MPEG7, OBJECTS, run_cli, strip_timings

TINY_SPEC = """name = "tiny"
seed = 5
trials = 4

[[objects]]
name = "ellipse40"
file = "{objects}/ellipse40.csv"

[[objects]]
name = "blob223"
file = "{objects}/blob223.csv"

[matrix]
mu = [0.5]
methods = ["regions", "centres", "random_fc"]
position_error = [0.0, 0.02]
magnitude = [0.05]
engines = ["box2d"]

[protocol]
settle_time = 0.25
hold_time = 0.25
"""


@pytest.mark.parametrize("name,mu,method,extra", [
    ("ellipse40", 0.3, "optimal", {}),
    ("ellipse40", 0.3, "paper", {}),
    ("blob223", 0.5, "optimal", {"min_quality": 0.01}),
    ("kidney180", 0.4, "paper", {"grasps": 2, "cells": 4}),
    ("blob223", 0.5, "optimal", {"grasps": 0}),
    ("ellipse40", 0.5, "optimal", {"friction_margin": 0.2}),
    ("ellipse40", 0.5, "paper", {"friction_margin": 0.2}),
])
def test_plan_json_is_the_cli_bytes(name, mu, method, extra):
    path = str(OBJECTS / f"{name}.csv")
    args = ["plan", "--object", path, "--mu", mu, "--method", method, "--json", "-"]
    names = {"min_quality": "--min-quality", "grasps": "--grasps", "cells": "--cells",
             "friction_margin": "--friction-margin"}
    for k, v in extra.items():
        args += [names[k], v]
    cli = run_cli(*args).stdout.decode()
    plan = trigrasp.plan(trigrasp.Object.from_csv(path), mu, method=method, threads=1, **extra)
    assert '"timings_us"' in cli and '"timings_us"' in plan.to_json()
    assert strip_timings(plan.to_json()) == strip_timings(cli)


@pytest.mark.skipif(not MPEG7.is_dir(), reason="no ../shared/datasets/mpeg7")
def test_plan_of_a_silhouette_png_is_the_cli_bytes():
    png = str(MPEG7 / "horseshoe-2.png")
    cli = run_cli("plan", "--object", png, "--points", 120, "--allow-border", "--mu", 0.5, "--json", "-")
    obj = trigrasp.Object.from_png(png, points=120, allow_border=True)
    assert strip_timings(trigrasp.plan(obj, 0.5).to_json()) == strip_timings(cli.stdout.decode())


@pytest.mark.parametrize("engine,sweep", [("box2d", False), ("box2d,bullet", False), ("box2d", True)])
def test_simulate_json_is_the_cli_bytes(engine, sweep):
    if "bullet" in engine and "bullet" not in [e["name"] for e in trigrasp.engines()]:
        pytest.skip("built without Bullet")
    path = str(OBJECTS / "ellipse40.csv")
    args = ["simulate", "--object", path, "--mu", 0.5, "--contacts", "3.25,16,29.5", "--engine", engine,
            "--json", "-"]
    directions = 26
    if sweep:
        args += ["--sweep", "--magnitude", 0.1]
    cli = run_cli(*args).stdout.decode()
    report = trigrasp.simulate(trigrasp.Object.from_csv(path), 0.5, [3.25, 16, 29.5], engine=engine,
                               magnitude=0.1 if sweep else 0.05, directions=directions, sweep=sweep)
    assert report.json == cli


def test_validate_json_and_csv_are_the_cli_bytes(tmp_path):
    path = str(OBJECTS / "blob223.csv")
    json_path, csv_path = tmp_path / "v.json", tmp_path / "v.csv"
    # Different thread counts: the bytes do not depend on them.
    run_cli("validate", "--object", path, "--mu", 0.5, "--trials", 12, "--seed", 9, "--threads", 2,
            "--json", json_path, "--csv", csv_path)
    report = trigrasp.validate(trigrasp.Object.from_csv(path), 0.5, trials=12, seed=9, threads=1)
    assert report.json == json_path.read_text()
    assert report.csv == csv_path.read_text()
    # Every CSV column as an array, one value per trial row.
    header = csv_path.read_text().splitlines()[0].split(",")
    assert list(report.trials) == header
    assert all(len(v) == 24 for v in report.trials.values())


def test_judge_json_is_the_cli_bytes(tmp_path):
    run_cli("judge", "--out", tmp_path / "cli", "--objects-dir", tmp_path / "none", "--triples", 3,
            "--threshold-triples", 2, "--vertex-triples", 2, "--seed", 4, "--threads", 2)
    report = trigrasp.judge(out=str(tmp_path / "py"), triples=3, threshold_triples=2, vertex_triples=2, seed=4,
                            threads=1)
    assert report.json == (tmp_path / "cli" / "judge.json").read_text()
    assert (tmp_path / "py" / "judge.json").read_text() == report.json


def test_experiment_folder_is_the_cli_bytes(tmp_path):
    spec = tmp_path / "tiny.toml"
    spec.write_text(TINY_SPEC.format(objects=OBJECTS))
    run_cli("experiment", spec, "--out", tmp_path / "cli", "--threads", 2, "--quiet")
    exp = trigrasp.run_experiment(str(spec), out=str(tmp_path / "py"), threads=1)
    for name in ("trials.csv", "summary.csv", "analysis.json", "experiment.json", "planning.json"):
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    loaded = trigrasp.load_experiment(str(tmp_path / "cli"))
    for column, values in exp.trials.items():
        assert (values == loaded.trials[column]).all(), column
    assert exp.stats["cells"] == 12 and exp.stats["trials_run"] == 48
