"""Bad input raises InputError (a ValueError) with the CLI's message, never a crash: bad array
shapes, NaN, mu <= 0, too few points, a self-intersecting outline, an unknown engine, bad
options, hostile files and random arrays. .ci/run runs this file under ASan + UBSan."""

import math

import numpy as np
import pytest

import trigrasp
from conftest import OBJECTS, cli_message

ELLIPSE = str(OBJECTS / "ellipse40.csv")

BAD_CSV = {
    "nan": "x,y\n0,0\n1,0\nnan,1\n1,2\n0,2\n-1,1\n",
    "too_few": "x,y\n0,0\n1,0\n1,1\n0,1\n",
    "self_intersecting": "x,y\n0,0\n1,0\n2,0\n1,1\n2,1\n0,1\n",
    "repeated": "x,y\n0,0\n1,0\n1,0\n1,1\n0,1\n-1,1\n",
    "garbage": "x,y\n0,0\n\x01\xff,2\n",
    "header": "a,b\n0,0\n",
    "fields": "x,y\n0,0,1,2\n",
}


@pytest.mark.parametrize("case", sorted(BAD_CSV))
def test_a_bad_object_file_gives_the_cli_message(case, tmp_path):
    path = tmp_path / f"{case}.csv"
    path.write_bytes(BAD_CSV[case].encode("latin-1"))
    expected = cli_message("plan", "--object", path, "--mu", 0.5)
    with pytest.raises(trigrasp.InputError) as info:
        trigrasp.Object.from_csv(str(path))
    assert str(info.value) == expected
    assert isinstance(info.value, ValueError)


@pytest.mark.parametrize("content,points", [(b"\x89PNG\r\n\x1a\n garbage", 200), (b"not a png", 200), (None, 3),
                                            (None, 2000000)])
def test_a_bad_png_gives_the_cli_message(content, points, tmp_path):
    png = tmp_path / "bad.png"
    if content is None:
        import matplotlib.pyplot as plt
        plt.imsave(png, np.eye(20), cmap="gray")
    else:
        png.write_bytes(content)
    expected = cli_message("import-silhouette", "--png", png, "--points", points, "--out", tmp_path / "o.csv")
    with pytest.raises(trigrasp.InputError) as info:
        trigrasp.Object.from_png(png, points=points)
    assert str(info.value) == expected


def test_a_missing_file_gives_the_cli_message(tmp_path):
    missing = tmp_path / "none.csv"
    with pytest.raises(ValueError) as info:
        trigrasp.Object.from_csv(missing)
    assert str(info.value) == cli_message("plan", "--object", missing, "--mu", 0.5)
    with pytest.raises(ValueError, match="none.png"):
        trigrasp.Object.from_png(tmp_path / "none.png")
    with pytest.raises(ValueError):
        trigrasp.load_experiment(tmp_path).trials


@pytest.mark.parametrize("mu", [0.0, -0.3, math.nan, math.inf])
def test_bad_mu_gives_the_cli_message(mu, ellipse):
    text = {0.0: "0", -0.3: "-0.3"}.get(mu, "nan" if math.isnan(mu) else "inf")
    expected = cli_message("plan", "--object", ELLIPSE, "--mu", text)
    for call in (lambda: trigrasp.plan(ellipse, mu), lambda: trigrasp.validate(ellipse, mu, trials=1),
                 lambda: trigrasp.simulate(ellipse, mu, [1, 14, 27])):
        with pytest.raises(ValueError) as info:
            call()
        assert str(info.value) == expected


@pytest.mark.parametrize("engine", ["nonsense", "box2d,box2d", "both", "all", ""])
def test_an_unknown_engine_gives_the_cli_message(engine, ellipse):
    expected = cli_message("simulate", "--object", ELLIPSE, "--mu", 0.5, "--contacts", "1,14,27", "--engine", engine)
    with pytest.raises(ValueError) as info:
        trigrasp.simulate(ellipse, 0.5, [1, 14, 27], engine=engine)
    assert str(info.value) == expected
    with pytest.raises(ValueError) as info:
        trigrasp.validate(ellipse, 0.5, trials=1, engine=engine)
    assert str(info.value) == cli_message("validate", "--object", ELLIPSE, "--mu", 0.5, "--engine", engine)


def test_bad_options_give_the_cli_message(ellipse):
    cases = [
        (lambda: trigrasp.simulate(ellipse, 0.5, [1, 14]), ["simulate", "--contacts", "1,14"]),
        (lambda: trigrasp.simulate(ellipse, 0.5, [1, 14, 27], magnitude=0), ["simulate", "--contacts", "1,14,27",
                                                                            "--magnitude", "0"]),
        (lambda: trigrasp.simulate(ellipse, 0.5, [1, 14, 27], directions=3), ["simulate", "--contacts", "1,14,27",
                                                                             "--directions", "3"]),
        (lambda: trigrasp.simulate(ellipse, 0.5, [1, 14, math.nan]), ["simulate", "--contacts", "1,14,nan"]),
        (lambda: trigrasp.validate(ellipse, 0.5, trials=0), ["validate", "--trials", "0"]),
        (lambda: trigrasp.validate(ellipse, 0.5, threads=-1), ["validate", "--threads", "-1"]),
        (lambda: trigrasp.validate(ellipse, 0.5, engine="box2d,bullet,box2d"), ["validate", "--engine",
                                                                               "box2d,bullet,box2d"]),
        (lambda: trigrasp.judge(engine="box2d,bullet"), ["judge", "--engine", "box2d,bullet"]),
        (lambda: trigrasp.judge(triples=-1), ["judge", "--triples", "-1"]),
    ]
    for call, args in cases:
        full = [args[0]] + (["--object", ELLIPSE, "--mu", "0.5"] if args[0] != "judge" else []) + args[1:]
        expected = cli_message(*full)
        with pytest.raises(ValueError) as info:
            call()
        assert str(info.value) == expected, args


def test_unknown_method_and_bad_planner_options(ellipse):
    with pytest.raises(ValueError, match="nonsense"):
        trigrasp.plan(ellipse, 0.5, method="nonsense")
    with pytest.raises(ValueError, match="nonsense"):
        trigrasp.validate(ellipse, 0.5, method="nonsense", trials=1)
    with pytest.raises(ValueError, match="-1"):
        trigrasp.plan(ellipse, 0.5, grasps=-1)
    with pytest.raises(ValueError, match="quality"):
        trigrasp.plan(ellipse, 0.5, min_quality=math.nan)


@pytest.mark.parametrize("shape", [(10,), (10, 4), (10, 1), (2, 5, 2), (5, 0)])
def test_a_bad_array_shape_is_named(shape):
    with pytest.raises(ValueError, match=r"points: expected an \(N, 2\) array .* got shape \("):
        trigrasp.Object(np.ones(shape))


def test_bad_arrays_give_the_library_message():
    square = np.array([[0, 0], [1, 0], [2, 0], [2, 1], [1, 1], [0, 1]], float)
    bad = square.copy()
    bad[2, 1] = np.nan
    with pytest.raises(ValueError, match="finite"):
        trigrasp.Object(bad)
    for few in (square[:5], np.zeros((0, 2))):
        with pytest.raises(ValueError, match="at least 6"):
            trigrasp.Object(few)
    with pytest.raises(ValueError, match="crosses itself"):
        trigrasp.Object(square[[0, 1, 2, 4, 3, 5]])
    with pytest.raises(ValueError, match="repeated|equal|same"):
        trigrasp.Object(square[[0, 1, 1, 2, 3, 4]])
    with pytest.raises(TypeError):
        trigrasp.Object([["a", "b"]] * 6)


def test_a_bad_spec_gives_the_cli_message(tmp_path):
    spec = tmp_path / "bad.toml"
    spec.write_text('name = "bad"\nseed = 1\ntrials = 0\n')
    with pytest.raises(ValueError) as info:
        trigrasp.run_experiment(spec, out=tmp_path / "out")
    assert str(info.value) == cli_message("experiment", spec, "--out", tmp_path / "out")
    with pytest.raises(ValueError) as info:
        trigrasp.run_experiment(spec, shard="3/2")
    assert str(info.value) == cli_message("experiment", spec, "--shard", "3/2")
    assert not (tmp_path / "out").exists()


def test_random_arrays_never_crash():
    rng = np.random.default_rng(20261224)
    made = 0
    for trial in range(150):
        n = int(rng.integers(0, 40))
        pts = rng.normal(size=(n, 2 + int(rng.integers(0, 2))))
        if trial % 5 == 0 and n:
            pts[rng.integers(0, n)] = rng.choice([np.nan, np.inf, -np.inf, 1e308, 0.0])
        if trial % 7 == 0:
            t = np.linspace(0, 2 * np.pi, max(n, 6), endpoint=False)
            pts = np.column_stack([np.cos(t), np.sin(t)]) * rng.uniform(1e-9, 1e9)
        try:
            obj = trigrasp.Object(pts)
        except ValueError:
            continue
        made += 1
        mu = float(rng.choice([0.1, 0.5, 1.5]))
        try:
            plan = trigrasp.plan(obj, mu, grasps=1, threads=1)
            if plan.grasps and plan.grasps[0].arcs is not None:
                trigrasp.simulate(obj, mu, list(plan.grasps[0].arcs[:, 0]), directions=26)
        except ValueError:
            pass
    assert made > 0
