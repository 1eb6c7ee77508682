#!/usr/bin/python3
"""The commands of tools/ (symlinks to this file): the name it is called by picks the module."""
import importlib
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.realpath(__file__))))

# command → module of canopy_tools
COMMANDS = {"fly": "fly", "report": "report", "diagnose": "diagnosis", "experiment": "experiment", "demo": "demo",
            "bench": "bench"}

if __name__ == "__main__":
    name = os.path.basename(sys.argv[0])
    if name not in COMMANDS:
        sys.exit(f"canopy_tools: called as '{name}'; the commands are tools/{', tools/'.join(COMMANDS)}")
    sys.exit(importlib.import_module(f"canopy_tools.{COMMANDS[name]}").main(sys.argv[1:]))
