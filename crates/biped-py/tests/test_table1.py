"""`biped.table1` against `biped table1`'s table1.json: the same rows."""

from __future__ import annotations

import json
import subprocess

import pytest

import biped

from conftest import REPO


def test_table1_equals_cli(cli, tmp_path):
    out = tmp_path / "study"
    subprocess.run(
        [
            str(cli), "table1", "--sims", "3", "--steps", "25", "--seed", "11",
            "--subjects", "slow,fast", "--out", str(out),
        ],
        check=True,
        capture_output=True,
        cwd=REPO,
    )
    ref = json.loads((out / "table1.json").read_text())
    t = biped.table1(sims=3, steps=25, seed=11, subjects=["slow", "fast"])
    assert list(t) == ref["rows"]
    assert t.spec == ref["spec"]
    lines = [json.loads(x) for x in (out / "walks.jsonl").read_text().splitlines()]
    assert t.walks == lines
    assert len(t) == 6 and [r["version"] for r in t] == [1, 1, 2, 2, 3, 3]


def test_threads_do_not_change_results():
    a = biped.table1(sims=2, steps=15, versions=[3], subjects=["average"], threads=1)
    b = biped.table1(sims=2, steps=15, versions=[3], subjects=["average"], threads=2)
    assert list(a) == list(b) and a.walks == b.walks


def test_to_pandas():
    pd = pytest.importorskip("pandas")
    t = biped.table1(sims=1, steps=5, versions=[3], subjects=["slow"])
    df = t.to_pandas()
    assert isinstance(df, pd.DataFrame)
    assert list(df["completed"]) == [t[0]["completed"]]
    assert "falls_forward" in df.columns


def test_gil_is_released_while_the_study_runs():
    import threading
    import time

    done = threading.Event()
    gaps = []

    def study():
        biped.table1(sims=10, steps=100, versions=[3], subjects=["average"], threads=1)
        done.set()

    t = threading.Thread(target=study)
    start = time.perf_counter()
    t.start()
    last = time.perf_counter()
    while not done.is_set():
        now = time.perf_counter()
        gaps.append(now - last)
        last = now
        time.sleep(0.001)
    t.join()
    took = time.perf_counter() - start
    # Held, the GIL would stop this loop for the whole study; released, it keeps turning.
    assert took > 0.05 and max(gaps) < took / 2, (took, max(gaps))


def test_ctrl_c_stops_a_study():
    import _thread
    import signal
    import threading
    import time

    # A process started in the background by a non-interactive shell ignores SIGINT, and then
    # interrupt_main() does nothing: install Python's own handler for the test.
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        threading.Timer(0.3, _thread.interrupt_main).start()
        start = time.perf_counter()
        with pytest.raises(KeyboardInterrupt):
            # About 17 s of walks on one core if it were not stopped.
            biped.table1(sims=300, steps=100, threads=1)
        assert time.perf_counter() - start < 10
    finally:
        signal.signal(signal.SIGINT, previous)
