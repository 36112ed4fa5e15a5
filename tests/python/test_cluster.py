"""The Dask example (examples/cluster/study.py): a study of the FMU as tasks on a LocalCluster
of two worker processes gives the serial run's table bit for bit, also when a worker is closed
in the middle of it (Dask runs its tasks again elsewhere).
"""

import logging
import pathlib
import sys

import pytest
from dask.distributed import Client, LocalCluster, get_task_stream, wait

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "examples" / "cluster"))

import study  # noqa: E402


@pytest.fixture(scope="module")
def cases():
    return study.grid_cases()


@pytest.fixture(scope="module")
def serial(fmu2, cases):
    return study.run_serial(fmu2, cases)


@pytest.fixture
def client():
    # Loopback only, no dashboard: other builds on this machine may hold the usual ports.
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address=None, silence_logs=logging.ERROR) as cluster, \
            Client(cluster) as client:
        yield client


def bits(rows):
    """Every value of every row as its exact bits (float.hex), so == means bit for bit."""
    return [{k: float(v).hex() for k, v in row.items()} for row in rows]


def test_the_serial_study_varies_the_vibration_as_the_physics_says(cases, serial):
    # A sanity check of the table the cluster runs are held to: a lower carrier frequency
    # leaves the valves open longer per period, so the piston travels further.
    by = {(c["x.carrier_frequency"], c["x.mass"], c["x.orifice_area"]): r["x_peak_to_peak"]
          for c, r in zip(cases, serial)}
    for mass in study.GRID["x.mass"]:
        for area in study.GRID["x.orifice_area"]:
            assert by[(10.0, mass, area)] > by[(18.0, mass, area)], (mass, area)
    assert all(r["x_peak_to_peak"] > 0.1e-3 for r in serial)


def test_the_study_on_two_workers_equals_the_serial_run(client, fmu2, cases, serial):
    assert len(client.scheduler_info()["workers"]) == 2
    with get_task_stream(client) as stream:
        rows = study.run_dask(client, fmu2, cases)
    assert bits(rows) == bits(serial)
    workers = {t["worker"] for t in stream.data if str(t["key"]).startswith("run_case")}
    assert len(workers) == 2, workers


def test_a_worker_closed_mid_study_loses_no_result(client, fmu2, cases, serial):
    with get_task_stream(client) as stream:
        futures = study.submit(client, fmu2, cases)
        wait(futures, return_when="FIRST_COMPLETED")
        # The worker running or holding the most of the study's tasks goes.
        keys = {f.key for f in futures}
        on = {w: set() for w in client.scheduler_info()["workers"]}
        for worker, processing in client.processing().items():
            on[worker] |= keys & set(processing)
        for key, holders in client.who_has(futures).items():
            for worker in holders:
                on[worker].add(key)
        victim = max(on, key=lambda w: len(on[w]))
        lost = on[victim]
        assert lost
        (nanny,) = [n for n in client.cluster.workers.values() if n.worker_address == victim]
        done_before = sum(f.done() for f in futures)
        client.sync(nanny.close)
        assert victim not in client.scheduler_info()["workers"]
        rows = client.gather(futures)
    print(f"closed {victim} with {len(lost)} of the study's tasks after {done_before} of {len(cases)} were done")
    assert done_before < len(cases), "the study had finished before the worker was closed"
    # Every task the closed worker ran or held was run again on the other one...
    rerun = {t["key"] for t in stream.data if t["worker"] != victim and t["status"] == "OK"}
    assert lost <= rerun, lost - rerun
    # ...and the study is the serial one.
    assert bits(rows) == bits(serial)


def test_monte_carlo_cases_are_drawn_once_from_the_seed(calibrated_rig):
    base = study.rig_parameters(calibrated_rig)
    first, again = study.monte_carlo_cases(base, 16, seed=7), study.monte_carlo_cases(base, 16, seed=7)
    assert first == again and first != study.monte_carlo_cases(base, 16, seed=8)
    for case in first:
        for name in study.MONTE_CARLO:
            assert abs(case[name] / base[name] - 1) <= study.SPREAD
        assert {k: v for k, v in case.items() if k not in study.MONTE_CARLO} == \
            {k: v for k, v in base.items() if k not in study.MONTE_CARLO}
