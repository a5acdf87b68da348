"""What runs on a Dask worker: the FMU plugin and the task function.

This module imports nothing of this package at module level, so that it can be pickled by
value (``cloudpickle.register_pickle_by_value``) for a remote cluster: a worker can then
unpickle the plugin before the uploaded package is importable there.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import tempfile
import threading

try:
    from distributed.diagnostics.plugin import WorkerPlugin
except ImportError:  # serial use works without dask
    WorkerPlugin = object


class FmuPlugin(WorkerPlugin):
    """Per-worker FMU: the bytes written and extracted once into the worker's local
    directory, one FMU instance per worker thread (created on first use, reused through
    fmi2Reset), all freed and deleted at teardown."""

    def __init__(self, fmu_bytes: bytes, fmu_name: str):
        self.fmu_bytes = fmu_bytes
        self.fmu_name = fmu_name
        self.digest = hashlib.sha256(fmu_bytes).hexdigest()[:16]
        self.name = f"trilayer-fmu-{self.digest}"

    def setup(self, worker=None):
        from fmpy import extract

        base = getattr(worker, "local_directory", None) or tempfile.gettempdir()
        self.dir = tempfile.mkdtemp(prefix="trilayer_", dir=base)
        self.path = os.path.join(self.dir, self.fmu_name)
        with open(self.path, "wb") as f:
            f.write(self.fmu_bytes)
        self.unzip_dir = os.path.join(self.dir, "unzipped")
        extract(self.path, unzipdir=self.unzip_dir)
        self.runners = {}
        self.lock = threading.Lock()

    def runner(self):
        from trilayer_sweep.fmu import FmuRunner

        tid = threading.get_ident()
        with self.lock:
            r = self.runners.get(tid)
            if r is None:
                # the extracted tree is shared, read-only, by this worker's instances
                r = FmuRunner(self.path, unzip_dir=self.unzip_dir, instance_name=f"trilayer-{tid}")
                self.runners[tid] = r
            return r

    def teardown(self, worker=None):
        for r in getattr(self, "runners", {}).values():
            r.close()
        self.runners = {}
        shutil.rmtree(getattr(self, "dir", ""), ignore_errors=True)


def run_batch_on_worker(specs, plugin_name: str) -> list:
    """Some runs, one after another, on this worker's FMU instance; a failed run is a
    result (status 'failed'), never an exception."""
    from distributed import get_worker

    runner = get_worker().plugins[plugin_name].runner()
    return [runner.run_safe(spec) for spec in specs]
