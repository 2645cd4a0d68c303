"""The GIL is released in long calls (two threads' validate runs overlap in time) and Ctrl-C
raises KeyboardInterrupt promptly, keeping an experiment's finished cells as the CLI does."""

import os
import signal
import subprocess
import sys
import textwrap
import threading
import time

import trigrasp
from conftest import OBJECTS

ELLIPSE = str(OBJECTS / "ellipse40.csv")


def test_two_threads_calling_validate_run_at_once(ellipse):
    spans = {}

    def run(name):
        times = []
        trigrasp.validate(ellipse, 0.5, trials=30, threads=1, seed={"a": 1, "b": 2}[name],
                          progress=lambda phase, done, total: times.append(time.monotonic()))
        spans[name] = (times[0], times[-1], len(times))

    threads = [threading.Thread(target=run, args=(n,)) for n in ("a", "b")]
    start = time.monotonic()
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    wall = time.monotonic() - start
    (a0, a1, na), (b0, b1, nb) = spans["a"], spans["b"]
    # Both calls were running at once: each started before the other finished, and each
    # reported progress several times while the other was running.
    assert a0 < b1 and b0 < a1, spans
    assert na > 2 and nb > 2
    print(f"two threads: {wall:.2f} s wall; spans {a1 - a0:.2f} s and {b1 - b0:.2f} s, overlap "
          f"{min(a1, b1) - max(a0, b0):.2f} s")


def run_child(script, signal_after_line):
    """Starts a Python child, sends SIGINT once it printed the line, returns (output, seconds to exit)."""
    env = dict(os.environ)
    proc = subprocess.Popen([sys.executable, "-c", textwrap.dedent(script)], stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True, env=env)
    lines = []
    for line in proc.stdout:
        lines.append(line)
        if line.startswith(signal_after_line):
            break
    sent = time.monotonic()
    proc.send_signal(signal.SIGINT)
    try:
        rest, _ = proc.communicate(timeout=120)
    except subprocess.TimeoutExpired:
        proc.kill()
        raise AssertionError("the child did not end within 120 s of Ctrl-C: " + "".join(lines))
    return "".join(lines) + rest, time.monotonic() - sent, proc.returncode


def test_ctrl_c_raises_keyboard_interrupt_in_validate():
    out, seconds, code = run_child(f"""
        import signal, sys, time, trigrasp
        signal.signal(signal.SIGINT, signal.default_int_handler)  # also when started with SIGINT ignored
        obj = trigrasp.Object.from_csv({ELLIPSE!r})
        def progress(phase, done, total):
            if done >= 2:
                print("running", flush=True)
        try:
            trigrasp.validate(obj, 0.5, trials=100000, threads=1, progress=progress)
        except KeyboardInterrupt:
            print("KeyboardInterrupt caught", flush=True)
            sys.exit(7)
        print("finished", flush=True)
    """, "running")
    assert "KeyboardInterrupt caught" in out and code == 7, out
    print(f"validate: exit {seconds:.2f} s after SIGINT")


def test_ctrl_c_in_an_experiment_keeps_the_finished_cells(tmp_path):
    spec = tmp_path / "s.toml"
    spec.write_text(f'name = "s"\nseed = 3\ntrials = 6\n[[objects]]\nname = "e"\nfile = "{ELLIPSE}"\n'
                    '[matrix]\nmu = [0.5]\nmethods = ["regions", "centres"]\n'
                    'position_error = [0.0, 0.01, 0.02, 0.03, 0.04, 0.05, 0.06, 0.07]\nmagnitude = [0.05]\n'
                    'engines = ["box2d"]\n')
    out_dir = tmp_path / "out"
    out, seconds, code = run_child(f"""
        import signal, sys, trigrasp
        signal.signal(signal.SIGINT, signal.default_int_handler)
        def progress(phase, done, total):
            if done >= 20:
                print("running", flush=True)
        try:
            trigrasp.run_experiment({str(spec)!r}, out={str(out_dir)!r}, threads=1, progress=progress)
        except KeyboardInterrupt:
            print("KeyboardInterrupt caught", flush=True)
            sys.exit(7)
    """, "running")
    assert "KeyboardInterrupt caught" in out and code == 7, out
    cells = sorted((out_dir / "cells").glob("*.csv"))
    assert 0 < len(cells) < 16
    assert (out_dir / "trials.csv").is_file()
    # A rerun resumes the finished cells and gives the bytes of an uninterrupted run.
    resumed = trigrasp.run_experiment(spec, out=out_dir, threads=1)
    assert resumed.stats["cells_resumed"] == len(cells)
    whole = trigrasp.run_experiment(spec, out=tmp_path / "whole", threads=2)
    assert (out_dir / "trials.csv").read_bytes() == (tmp_path / "whole" / "trials.csv").read_bytes()
    assert whole.stats["cells_resumed"] == 0
    print(f"experiment: exit {seconds:.2f} s after SIGINT, {len(cells)} of 16 cells kept")
