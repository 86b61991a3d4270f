"""Shared helpers of the Python module's tests: the CLI as a second front end to compare with.

ctest sets IMPLAB_CLI (the impedance-lab-cli binary) and PYTHONPATH (the build tree's package).
"""

import csv
import os
import subprocess

import pytest


@pytest.fixture(scope="session")
def cli():
    """Runs impedance-lab-cli with the given arguments; returns the CompletedProcess."""
    path = os.environ.get("IMPLAB_CLI")
    if not path or not os.path.exists(path):
        pytest.skip("IMPLAB_CLI is not set to the impedance-lab-cli binary")

    def run(*args, check=True):
        done = subprocess.run([path, *map(str, args)], capture_output=True, text=True)
        if check and done.returncode != 0:
            raise AssertionError(f"impedance-lab-cli {' '.join(map(str, args))} exited "
                                 f"{done.returncode}: {done.stderr}")
        return done

    return run


def read_csv(path):
    """A CSV file as (header, {column: [float(cell), ...]}); empty cells become None."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header = rows[0]
    columns = {name: [] for name in header}
    for row in rows[1:]:
        assert len(row) == len(header), row
        for name, cell in zip(header, row):
            columns[name].append(cell)
    return header, columns


def cli_error(done):
    """The message of a CLI refusal, without the program's name (what ScenarioError carries)."""
    prefix = "impedance-lab-cli: "
    text = done.stderr.strip()
    assert text.startswith(prefix), text
    return text[len(prefix):]
