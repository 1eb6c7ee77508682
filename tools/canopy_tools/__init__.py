"""Canopy's flight tools, one Python package: fly a mission graph and evaluate it (fly,
report), say why a flight failed (diagnosis), run the paper's experiments (experiment),
the demo and the benchmarks (demo, bench). The commands in tools/ are symlinks to cli.py.
"""
import os

# The repository's root: graphs' relative paths (rig files, configs/) start here.
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.realpath(__file__))))
BIN = os.path.join(ROOT, "build", "bin")
