"""Where pose tasks run: this process, a pool of local processes, or a Ray cluster.

Each backend takes a task factory (a picklable callable returning a task: pose_index -> result, made
once per worker because a task holds a GL context and an HPE model) and yields the results IN THE
ORDER of the indices, so the caller writes the same shards whichever backend ran them.
"""

import multiprocessing
import os
import shutil
import tempfile
from pathlib import Path

BACKENDS = ("local", "ray")

_worker_task = None


def _start_worker(task_factory):
    global _worker_task
    _worker_task = task_factory()


def _run_in_worker(pose_index):
    return _worker_task(pose_index)


def _close(task):
    close = getattr(task, "close", None)
    if close is not None:
        close()


def local_map(task_factory, indices, workers):
    """Results of indices in order; workers <= 1 runs in this process."""
    indices = list(indices)
    if not indices:
        return
    if workers <= 1:
        task = task_factory()
        try:
            for index in indices:
                yield task(index)
        finally:
            _close(task)
        return
    # spawn, not fork: a forked child would share the parent's GL and mediapipe state.
    context = multiprocessing.get_context("spawn")
    with context.Pool(workers, initializer=_start_worker, initargs=(task_factory,)) as pool:
        yield from pool.imap(_run_in_worker, indices, chunksize=1)


class _TaskActor:
    def __init__(self, task_factory):
        self.task = task_factory()

    def run(self, pose_index):
        return self.task(pose_index)


def ray_map(task_factory, indices, workers, address=None, data_files=None):
    """Results of indices in order from Ray actors (one per worker; each holds one task).

    address: a running cluster ("auto", "ray://host:10001", "host:6379"); None starts a local Ray with
    `workers` CPUs. The active_hpe package and the data files travel to the cluster's workers in the
    runtime environment; data_files {environment variable: path} tells each worker where its copy is.
    """
    import ray
    from ray.util import ActorPool

    indices = list(indices)
    if not indices:
        return
    package = str(Path(__file__).resolve().parents[1])
    with tempfile.TemporaryDirectory(prefix="active_hpe_ray_") as staging:
        env_vars = {"LP_NUM_THREADS": os.environ.get("LP_NUM_THREADS", "1")}
        for variable, path in (data_files or {}).items():
            shutil.copy(path, staging)
            env_vars[variable] = Path(path).name   # workers run in their copy of the staging folder
        runtime_env = {"py_modules": [package], "working_dir": staging, "env_vars": env_vars}
        started_here = not ray.is_initialized()
        if started_here:
            options = dict(address=address) if address else dict(num_cpus=workers, include_dashboard=False)
            ray.init(runtime_env=runtime_env, log_to_driver=False, **options)
        try:
            actor_class = ray.remote(num_cpus=1)(_TaskActor)
            actors = [actor_class.remote(task_factory) for _ in range(max(workers, 1))]
            pool = ActorPool(actors)
            yield from pool.map(lambda actor, index: actor.run.remote(index), indices)
        finally:
            if started_here:
                ray.shutdown()


def run_tasks(task_factory, indices, workers=1, backend="local", address=None, data_files=None):
    """data_files: {environment variable: path} of files the tasks read (local workers see them in place)."""
    if backend == "local":
        if address:
            raise ValueError("--address is for the ray backend only")
        return local_map(task_factory, indices, workers)
    if backend == "ray":
        return ray_map(task_factory, indices, workers, address, data_files)
    raise ValueError(f"unknown backend {backend!r} (known: {BACKENDS})")
