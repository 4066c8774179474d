"""The Dask path on a LocalCluster started here: same results as a serial run,
also when a worker is killed in the middle of the study."""

from __future__ import annotations

import os
import signal

import pandas as pd
import pytest

distributed = pytest.importorskip("distributed")

from sabotsep.case import load_case  # noqa: E402
from sabotsep.study import CasePatcher, Perturbation  # noqa: E402
from sabotsep.study.executors import DaskExecutor, ThreadExecutor  # noqa: E402
from sabotsep.study.montecarlo import sample_rows  # noqa: E402
from sabotsep.study.run import Study, run_study  # noqa: E402

pytestmark = pytest.mark.filterwarnings("ignore::sabotsep.case.CaseWarning")


def _study() -> Study:
    patcher = CasePatcher(load_case("hvp_009"))
    perturb = [
        Perturbation("freestream.pressure", "normal", {"std": "20 torr"}),
        Perturbation("initial.pitch_rate", "uniform", {"low": "0 rad/s", "high": "100 rad/s"}),
    ]
    return Study("montecarlo", patcher, sample_rows(perturb, patcher, 21, 24), chunk_size=2)


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    )
    with distributed.Client(cluster) as c:
        yield c
    cluster.close()


@pytest.fixture(scope="module")
def serial(tmp_path_factory):
    return run_study(_study(), tmp_path_factory.mktemp("serial"), ThreadExecutor(1))


def test_dask_equals_serial(client, serial, tmp_path):
    frame = run_study(_study(), tmp_path, DaskExecutor(client))
    pd.testing.assert_frame_equal(serial, frame)


class KillOneWorker:
    """Runs the Dask executor and kills a worker process after the first chunk."""

    def __init__(self, client) -> None:
        self.inner = DaskExecutor(client)
        self.client = client
        self.killed = False

    def run(self, chunks, stations, on_done):
        def done(cid, columns):
            on_done(cid, columns)
            if not self.killed:
                pids = self.client.run(os.getpid)
                os.kill(next(iter(pids.values())), signal.SIGKILL)
                self.killed = True

        self.inner.run(chunks, stations, done)

    def close(self) -> None:
        pass


def test_a_killed_worker_loses_nothing(client, serial, tmp_path):
    executor = KillOneWorker(client)
    frame = run_study(_study(), tmp_path, executor)
    assert executor.killed
    pd.testing.assert_frame_equal(serial, frame)
    assert len(list((tmp_path / "chunks").glob("*.arrow"))) == 12


def test_montecarlo_from_python_on_a_client_equals_the_thread_pool(client):
    import sabotsep

    perturb = [{"path": "freestream.pressure", "distribution": "normal", "std": "20 torr"}]
    args = {"samples": 6, "seed": 5, "discard": "symmetric", "chunk": 2, "progress": False}
    on_cluster = sabotsep.montecarlo("hvp_009", perturb, client=client, **args)
    here = sabotsep.montecarlo("hvp_009", perturb, **args)
    pd.testing.assert_frame_equal(here.table, on_cluster.table)
    assert client.status == "running"  # the caller's client is left open
