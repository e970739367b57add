"""Shared helpers: the source tree, the CLI (the reference) and mission variants."""
import json
import os
import pathlib
import re
import subprocess

import pytest

SOURCE = pathlib.Path(os.environ.get("AUVPLAN_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
EXAMPLES = SOURCE / "examples"
DATA = EXAMPLES / "data"
# Wall and CPU times differ from run to run; everything else must be identical.
TIMINGS = ("search_seconds", "refine_seconds", "total_seconds", "cpu_seconds")


def cli_path():
    path = os.environ.get("AUVPLAN_CLI")
    if not path:
        pytest.skip("AUVPLAN_CLI not set (run through ctest)")
    return path


def run_cli(*args, check=True):
    out = subprocess.run([cli_path(), *map(str, args)], capture_output=True, text=True)
    if check and out.returncode not in (0, 3):
        raise AssertionError(f"auvplan {' '.join(map(str, args))}: exit {out.returncode}: {out.stderr}")
    return out


def without_timings(doc):
    doc = json.loads(json.dumps(doc))
    for key in TIMINGS:
        doc["stats"].pop(key, None)
    return doc


def mission_variant(tmp_path, name, **grid):
    """A copy of examples/NAME.xml with its forecast paths absolute and <grid> attributes replaced."""
    text = (EXAMPLES / f"{name}.xml").read_text()
    text = re.sub(r'path="(data/[^"]+)"', lambda m: f'path="{EXAMPLES / m.group(1)}"', text)
    for key, value in grid.items():
        text = re.sub(rf'(<grid[^>]*\b{key}=")[^"]*"', rf'\g<1>{value}"', text)
    path = tmp_path / f"{name}.xml"
    path.write_text(text)
    return path
