"""Where tools/experiment's runs fly: on this machine, a few at a time, or as tasks on a
Dask distributed cluster (`--cluster tcp://SCHEDULER:PORT`) whose workers each have a
Canopy checkout at the same commit, built. A run is data (Run): a worker makes its graph
in its own checkout, flies it in a scratch folder and sends the folder back, which lands
where a local run would have written it, so the tables are made the same way.

README.md ("Experiments on more machines") says how to start the scheduler and workers.
"""
import concurrent.futures
import dataclasses
import hashlib
import io
import json
import os
import subprocess
import sys
import tarfile
import tempfile

from canopy_tools import BIN, ROOT

WORKER_WAIT_S = 60  # for the first worker to join


@dataclasses.dataclass(frozen=True)
class Run:
    """One flight of an experiment: launch/<graph>.yaml, with the stages `swaps` names
    swapped (experiment.variant's keywords; none: the graph as it is), the run's seed and
    its --set lines."""
    name: str  # its folder in the experiment's results
    graph: str
    swaps: tuple = ()  # (keyword, value) pairs
    seed: int = 1
    sets: tuple = ()
    mesh: bool = True
    seed_estimator: bool = True


def read_metrics(run_dir):
    try:
        with open(os.path.join(run_dir, "metrics.json")) as f:
            return json.load(f)
    except (FileNotFoundError, json.JSONDecodeError):
        return None


def run_all(runs, out, fly_run, jobs=1, cluster=None):
    """Flies every run into out/<run.name> with fly_run(run, run_dir); returns
    [(run, metrics or None)] in the order of `runs`."""
    if cluster:
        return on_cluster(runs, out, fly_run, cluster)

    def local(run):
        run_dir = os.path.join(out, run.name)
        os.makedirs(run_dir, exist_ok=True)
        fly_run(run, run_dir)
        return run, read_metrics(run_dir)

    with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
        return list(pool.map(local, runs))


def checkout_identity():
    """This checkout's commit and a digest of its uncommitted changes, and whether it is built."""
    def git(*args):
        result = subprocess.run(["git", "-C", ROOT, *args], capture_output=True)
        return result.stdout if result.returncode == 0 else b""
    commit = git("rev-parse", "HEAD").decode().strip() or "unknown"
    changes = hashlib.sha1(git("diff", "HEAD")).hexdigest()[:12]
    return {"root": ROOT, "commit": commit, "changes": changes,
            "built": os.path.isfile(os.path.join(BIN, "canopy"))}


def fly_in_scratch(fly_run, run):
    """On a worker: flies `run` in a scratch folder; the folder as a gzipped tar."""
    with tempfile.TemporaryDirectory(prefix="canopy-run-") as scratch:
        run_dir = os.path.join(scratch, run.name)
        os.makedirs(run_dir)
        fly_run(run, run_dir)
        archive = io.BytesIO()
        with tarfile.open(fileobj=archive, mode="w:gz", compresslevel=1) as tar:
            tar.add(run_dir, arcname=".")
        return archive.getvalue()


def connect(address):
    try:
        from distributed import Client
    except ImportError:
        sys.exit("tools/experiment: --cluster needs Dask distributed (Debian: apt-get install python3-distributed)")
    try:
        client = Client(address, timeout="10s")
    except OSError as e:
        sys.exit(f"tools/experiment: no Dask scheduler answers at {address}: {e}")
    try:
        client.wait_for_workers(1, timeout=WORKER_WAIT_S)
    except TimeoutError:
        client.close()
        sys.exit(f"tools/experiment: no worker joined the scheduler at {address} within {WORKER_WAIT_S} s")
    return client


def check_workers(client, address):
    """Every worker must fly the same Canopy as this checkout, built; else the tables would
    mix versions."""
    mine = checkout_identity()
    try:
        theirs = client.run(checkout_identity)
    except Exception as e:  # a worker that cannot import canopy_tools fails here
        sys.exit(f"tools/experiment: the workers of {address} cannot run Canopy's tools ({type(e).__name__}: {e}); "
                 "start each with PYTHONPATH=<its Canopy checkout>/tools")
    for worker, identity in sorted(theirs.items()):
        if not identity["built"]:
            sys.exit(f"tools/experiment: worker {worker} has no build in {identity['root']} (run tools/build there)")
        if (identity["commit"], identity["changes"]) != (mine["commit"], mine["changes"]):
            sys.exit(f"tools/experiment: worker {worker} has Canopy {identity['commit'][:12]} (changes "
                     f"{identity['changes']}) in {identity['root']}, this checkout {mine['commit'][:12]} (changes "
                     f"{mine['changes']}): check out and build the same on every worker")
    return sorted(theirs)


def unpack(archive, run_dir, name):
    """A worker's gzipped run folder into run_dir; refused when an entry is not a plain
    file or folder inside it."""
    inside = os.path.realpath(run_dir)
    with tarfile.open(fileobj=io.BytesIO(archive), mode="r:gz") as tar:
        bad = [m.name for m in tar.getmembers() if not (m.isfile() or m.isdir()) or
               os.path.commonpath([inside, os.path.realpath(os.path.join(inside, m.name))]) != inside]
        if bad:
            sys.exit(f"tools/experiment: the cluster's result for {name} has entries outside its folder or "
                     f"not files: {', '.join(bad[:5])}")
        tar.extractall(run_dir)


def on_cluster(runs, out, fly_run, address):
    client = connect(address)
    try:
        workers = check_workers(client, address)
        print(f"tools/experiment: {len(runs)} runs on {len(workers)} workers of {address}", file=sys.stderr)
        futures = client.map(fly_in_scratch, [fly_run] * len(runs), runs, pure=False,
                             key=[f"canopy-run-{run.name}" for run in runs])
        results = []
        for run, future in zip(runs, futures):
            run_dir = os.path.join(out, run.name)
            os.makedirs(run_dir, exist_ok=True)
            try:
                archive = future.result()
            except Exception as e:  # the run fails, the experiment goes on
                with open(os.path.join(run_dir, "fly.log"), "a") as log:
                    log.write(f"tools/experiment: the run failed on the cluster: {type(e).__name__}: {e}\n")
                results.append((run, None))
                continue
            unpack(archive, run_dir, run.name)
            results.append((run, read_metrics(run_dir)))
        return results
    finally:
        client.close()
