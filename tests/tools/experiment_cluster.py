#!/usr/bin/python3
"""Flies a small tools/experiment twice, here (--jobs 2) and on a Dask distributed
cluster of two workers it starts on loopback (--cluster), and compares the two tables.

    experiment_cluster.py CANOPY_ROOT OUT_DIR

Prints the verdict; exit 0 when table.json of both is byte-identical, 1 when not, 2
when the cluster did not come up. Every socket is on 127.0.0.1."""
import os
import socket
import subprocess
import sys
import time

EXPERIMENT = ["anchoring", "--seeds", "2", "--strategies", "anchor.elastic", "--distance", "10"]
START_TIMEOUT_S = 60


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_for_port(port, timeout_s):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        with socket.socket() as s:
            if s.connect_ex(("127.0.0.1", port)) == 0:
                return True
        time.sleep(0.2)
    return False


def main(root, out):
    port = free_port()
    address = f"tcp://127.0.0.1:{port}"
    loopback = ["--host", "127.0.0.1", "--dashboard-address", "127.0.0.1:0"]
    env = dict(os.environ, PYTHONPATH=os.path.join(root, "tools"))
    os.makedirs(out, exist_ok=True)
    logs = open(os.path.join(out, "cluster.log"), "w")
    cluster = [subprocess.Popen(["dask", "scheduler", "--port", str(port)] + loopback, stdout=logs,
                                stderr=subprocess.STDOUT)]
    try:
        if not wait_for_port(port, START_TIMEOUT_S):
            print(f"experiment_cluster: the scheduler did not listen on {address} within {START_TIMEOUT_S} s; "
                  f"see {out}/cluster.log")
            return 2
        for k in range(2):
            cluster.append(subprocess.Popen(
                ["dask", "worker", address, "--nworkers", "1", "--nthreads", "1",
                 "--local-directory", os.path.join(out, f"worker{k}")] + loopback,
                stdout=logs, stderr=subprocess.STDOUT, env=env, cwd=out))
        tables = {}
        for name, where in (("local", ["--jobs", "2"]), ("cluster", ["--cluster", address])):
            run = subprocess.run([os.path.join(root, "tools", "experiment")] + EXPERIMENT + where +
                                 ["--out", os.path.join(out, name)], capture_output=True, text=True)
            print(f"--- {name}: exit {run.returncode}\n{run.stdout}{run.stderr[-2000:]}")
            try:
                with open(os.path.join(out, name, "table.json"), "rb") as f:
                    tables[name] = f.read()
            except OSError as e:
                print(f"experiment_cluster: the {name} experiment wrote no table: {e}")
                return 1
        same = tables["local"] == tables["cluster"]
        print("experiment_cluster: the tables are " + ("identical" if same else "different"))
        return 0 if same else 1
    finally:
        for process in reversed(cluster):
            process.terminate()
        for process in cluster:
            try:
                process.wait(timeout=30)
            except subprocess.TimeoutExpired:
                process.kill()


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    sys.exit(main(sys.argv[1], sys.argv[2]))
