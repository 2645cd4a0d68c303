"""Every function of the module: objects, plan, simulate, validate, judge, experiments and
engines, checked against oracles (closed forms, the report's own JSON, counts of the
per-trial arrays), plus docstrings and silence."""

import json
import math
import pydoc
from pathlib import Path

import numpy as np
import pytest

import trigrasp
from conftest import MPEG7, OBJECTS


def regular_polygon(n, radius=1.0, phase=0.0):
    t = phase + 2 * np.pi * np.arange(n) / n
    return radius * np.column_stack([np.cos(t), np.sin(t)])


def test_object_from_arrays_has_the_polygon_measures():
    n, r = 60, 2.0
    obj = trigrasp.Object(regular_polygon(n, r))
    assert len(obj) == n and obj.counter_clockwise
    assert obj.perimeter == pytest.approx(2 * n * r * math.sin(math.pi / n), rel=1e-12)
    assert obj.area == pytest.approx(0.5 * n * r * r * math.sin(2 * math.pi / n), rel=1e-12)
    # Estimated normals of a regular polygon point at its centre, unit length.
    normals = obj.normals
    assert normals.shape == (n, 2)
    np.testing.assert_allclose(np.linalg.norm(normals, axis=1), 1.0, atol=1e-12)
    np.testing.assert_allclose(normals, -obj.points / r, atol=1e-9)
    np.testing.assert_allclose(obj.theta, np.arctan2(normals[:, 1], normals[:, 0]), atol=1e-12)


def test_object_with_theta_keeps_the_given_normals_and_either_orientation():
    pts = regular_polygon(12)[::-1]  # clockwise
    theta = np.arctan2(-pts[:, 1], -pts[:, 0])
    obj = trigrasp.Object(np.column_stack([pts, theta]), name="dodecagon")
    assert not obj.counter_clockwise and obj.name == "dodecagon" and obj.source == ""
    # Kept, wrapped into (-pi, pi].
    assert ((obj.theta > -np.pi) & (obj.theta <= np.pi)).all()
    np.testing.assert_allclose(np.exp(1j * obj.theta), np.exp(1j * theta), atol=1e-15)
    assert obj.area > 0


def test_object_from_csv_matches_the_file_and_round_trips():
    path = OBJECTS / "blob223.csv"
    obj = trigrasp.Object.from_csv(path)  # a pathlib.Path is accepted
    assert obj.source == str(path) and len(obj) == 223
    lines = [line for line in path.read_text().splitlines() if line and not line.startswith("#")]
    rows = np.array([[float(v) for v in line.split(",")] for line in lines[1:]])
    np.testing.assert_array_equal(obj.points, rows[:, :2])
    again = trigrasp.Object(np.column_stack([obj.points, obj.theta]))
    np.testing.assert_array_equal(again.theta, obj.theta)
    assert obj.to_csv().startswith("x,y,theta") or "x,y,theta" in obj.to_csv()


def test_object_from_png_of_a_disc_has_its_area(tmp_path):
    plt = pytest.importorskip("matplotlib.pyplot")
    size, radius = 200, 60.0
    y, x = np.mgrid[0:size, 0:size]
    disc = ((x - 100) ** 2 + (y - 100) ** 2 <= radius ** 2).astype(float)
    png = tmp_path / "disc.png"
    plt.imsave(png, disc, cmap="gray", vmin=0, vmax=1)
    obj = trigrasp.Object.from_png(str(png), points=120)
    assert len(obj) == 120 and obj.name == "disc"
    assert obj.area == pytest.approx(math.pi * radius ** 2, rel=0.02)
    assert obj.perimeter == pytest.approx(2 * math.pi * radius, rel=0.02)


@pytest.mark.skipif(not MPEG7.is_dir(), reason="no ../shared/datasets/mpeg7")
def test_object_from_an_mpeg7_silhouette():
    obj = trigrasp.Object.from_png(MPEG7 / "apple-1.png", points=150)
    assert len(obj) == 150 and obj.area > 0


def test_plan_grasps_are_one_based_with_certified_arcs(ellipse):
    plan = trigrasp.plan(ellipse, 0.3)
    n = len(ellipse)
    doc = json.loads(plan.to_json())
    assert plan.method == "optimal" and plan.mu == 0.3 and len(plan.grasps) == len(doc["grasps"]) > 0
    for g, j in zip(plan.grasps, doc["grasps"]):
        for run, key in ((g.I, "I"), (g.J, "J"), (g.K, "K")):
            assert list(run) == j[key] and all(1 <= v <= n for v in run)
        assert g.min_region == min(g.sizes) == j["min_region"]
        assert g.verified and g.arcs_certified
        assert g.arcs.shape == (3, 2)
        np.testing.assert_array_equal(g.arcs, [[a["begin"], a["end"]] for a in j["arcs"]])
        assert ((g.arcs >= 1) & (g.arcs < n + 1)).all()
        assert g.upper_bound == doc["upper_bound"] and g.gap == g.upper_bound - g.min_region >= 0
    assert plan.gap == doc["upper_bound"] - plan.grasps[0].min_region
    cells = plan.cells
    assert cells["i"].shape == (len(doc["cells"]), 2) and cells["c"].shape == (len(doc["cells"]),)
    assert [[list(i), list(j), int(c)] for i, j, c in zip(cells["i"], cells["j"], cells["c"])] == \
        [[c["i"], c["j"], c["c"]] for c in doc["cells"]]
    assert set(plan.timings) == {"partition", "regions", "arcs", "total"}
    assert all(t >= 0 for t in plan.timings.values())
    assert "timings" not in plan.report() or plan.report()


def test_plan_paper_has_no_bound(ellipse):
    plan = trigrasp.plan(ellipse, 0.3, method="paper", grasps=2)
    assert plan.upper_bound is None and plan.gap is None and len(plan.grasps) <= 2
    assert all(g.gap is None for g in plan.grasps)


def test_plan_is_invariant_under_rotation_scaling_and_cyclic_shift(ellipse):
    base = trigrasp.plan(ellipse, 0.3, grasps=1).grasps[0].min_region
    c, s = math.cos(0.7), math.sin(0.7)
    moved = 3.0 * ellipse.points @ np.array([[c, s], [-s, c]]) + [5.0, -2.0]
    shifted = np.roll(moved, 11, axis=0)
    assert trigrasp.plan(trigrasp.Object(shifted), 0.3, grasps=1).grasps[0].min_region == base


def test_plan_writes_its_figures(ellipse, tmp_path):
    plan = trigrasp.plan(ellipse, 0.3, grasps=1)
    plan.write_figures(tmp_path / "svg")
    assert sorted(p.name for p in (tmp_path / "svg").iterdir()) == ["ppn.svg", "regions-1.svg", "tpn.svg"]


def test_simulate_reports_every_direction(ellipse):
    plan = trigrasp.plan(ellipse, 0.5, grasps=1)
    centre = plan.grasps[0].arcs.mean(axis=1)
    report = trigrasp.simulate(ellipse, 0.5, list(centre), directions=30, sweep=True, magnitude=0.1)
    rows = report.per_direction()
    assert rows["direction"].shape == (30, 3) and rows["held"].shape == (30,)
    assert report.data["held_directions"] == int(rows["held"].sum())
    assert report.held == report.data["held"]
    assert (rows["breaking_magnitude"] >= 0).all()


def test_validate_counts_match_its_per_trial_rows(ellipse):
    report = trigrasp.validate(ellipse, 0.5, trials=10, seed=3, threads=2)
    rows = report.trials
    (result,) = report.results
    assert result["found"] and result["engine"]["name"] == "box2d"
    for arm, baseline in (("regions", 0), ("baseline", 1)):
        mask = rows["arm"] == arm if "arm" in rows else rows["baseline"] == baseline
        a = result[arm]
        assert a["trials"] == mask.sum() == 10
        assert a["held"] == rows["held"][mask].sum()
        assert a["held_rate"] == a["held"] / a["trials"]
        assert a["ci95"][0] <= a["held_rate"] <= a["ci95"][1] + 1e-12
    assert report.agreement is None


def test_validate_pairs_two_engines(ellipse):
    names = [e["name"] for e in trigrasp.engines()]
    if len(names) < 2:
        pytest.skip("one engine compiled")
    report = trigrasp.validate(ellipse, 0.5, trials=5, engine=names[:2])
    assert [r["engine"]["name"] for r in report.results] == names[:2]
    assert report.agreement["trials"] + report.agreement["unpaired"] == 10
    assert set(report.trials["engine"]) == set(names[:2])


def test_judge_returns_its_labelled_trials():
    report = trigrasp.judge(triples=2, threshold_triples=1, vertex_triples=1, seed=2)
    data = report.data
    random = report.trials["random"]
    assert len(random["label"]) == len(data["b_random_triples"]["trials"])
    assert random["s"].shape[1] == 3
    assert set(report.passed) == {"disc_torque", "random_triples", "friction_threshold"}
    assert "judge" in report.markdown.lower()


def test_the_version_is_the_projects():
    cmake = (Path(__file__).resolve().parents[2] / "CMakeLists.txt").read_text()
    assert f"project(trigrasp VERSION {trigrasp.__version__} " in cmake


def test_engines_lists_box2d_first():
    engines = trigrasp.engines()
    assert engines[0]["name"] == "box2d"
    for e in engines:
        assert set(e) == {"name", "version", "planar_native", "polygon_skin"} and e["polygon_skin"] >= 0


def test_progress_callback_follows_the_run(ellipse):
    calls = []
    trigrasp.validate(ellipse, 0.5, trials=8, threads=1, progress=lambda *a: calls.append(a))
    assert calls and all(isinstance(p, str) and 0 <= d <= t or t == 0 for p, d, t in calls)
    # Both arms' trials: 8 region and 8 baseline trials.
    assert calls[-1][1] == calls[-1][2] == 16 and calls[-1][0] == "validate (box2d)"


def test_a_progress_callback_that_raises_stops_the_run(ellipse):
    def fail(phase, done, total):
        if done > 0:
            raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        trigrasp.validate(ellipse, 0.5, trials=2000, threads=1, progress=fail)


def test_every_function_and_class_has_a_readable_docstring():
    names = ["Object", "Plan", "Grasp", "SimulateReport", "ValidateReport", "JudgeReport", "Experiment", "plan",
             "simulate", "validate", "judge", "run_experiment", "load_experiment", "engines", "InputError", "Error",
             "NonFiniteStateError"]
    assert trigrasp.__doc__ and len(trigrasp.__doc__) > 100
    for name in names:
        obj = getattr(trigrasp, name)
        assert obj.__doc__ and len(obj.__doc__.strip()) > 20, name
        assert name in pydoc.render_doc(obj, renderer=pydoc.plaintext)
    for cls in (trigrasp.Object, trigrasp.Plan, trigrasp.Grasp):
        for attr, value in vars(cls).items():
            if not attr.startswith("_"):
                assert value.__doc__, f"{cls.__name__}.{attr}"
    assert issubclass(trigrasp.InputError, ValueError) and issubclass(trigrasp.Error, RuntimeError)
    assert issubclass(trigrasp.NonFiniteStateError, trigrasp.Error)


def test_nothing_is_printed(ellipse, tmp_path, capfd):
    plan = trigrasp.plan(ellipse, 0.5)
    trigrasp.simulate(ellipse, 0.5, list(plan.grasps[0].arcs.mean(axis=1)))
    trigrasp.validate(ellipse, 0.5, trials=3)
    spec = tmp_path / "s.toml"
    spec.write_text(f'name = "s"\nseed = 1\ntrials = 2\n[[objects]]\nname = "e"\nfile = "{OBJECTS}/ellipse40.csv"\n'
                    '[matrix]\nmu = [0.5]\nmethods = ["regions"]\nposition_error = [0.0]\nmagnitude = [0.05]\n'
                    'engines = ["box2d"]\n')
    lines = []
    exp = trigrasp.run_experiment(spec, out=tmp_path / "out", log=lines.append)
    out, err = capfd.readouterr()
    assert out == "" and err == ""
    assert lines and exp.stats["cells"] == 1
    assert len(exp.trials["held"]) == 2 and set(exp.cells) >= {"held_rate", "ci95_low", "ci95_high"}
    assert exp.cells["held"][0] == exp.trials["held"].sum()
    assert "pooled" in exp.thresholds and isinstance(exp.pairwise, dict)
    assert exp.meta["experiment"] == "s"
