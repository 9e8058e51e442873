"""Shared helpers: the `cdpr` command (the reference the package must equal) and the presets.

The command is CDPR_BIN when set, else target/debug/cdpr (in CARGO_TARGET_DIR when set, else in
the repository's target/), built with `cargo build --bin cdpr` when missing.
"""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import pytest

import cdpr

ROOT = Path(__file__).resolve().parents[2]
PRESETS = [p["id"] for p in cdpr.presets()]


def cdpr_bin() -> str:
    env = os.environ.get("CDPR_BIN")
    if env:
        return env
    path = ROOT / os.environ.get("CARGO_TARGET_DIR", "target") / "debug" / "cdpr"
    if not path.exists():
        subprocess.run(["cargo", "build", "--bin", "cdpr"], cwd=ROOT, check=True)
    return str(path)


class Cli:
    """Runs `cdpr ARGS...`; `design` (a cdpr.Design) goes to standard input for a `-` argument."""

    def __init__(self, exe: str) -> None:
        self.exe = exe

    def run(self, *args: str, design: cdpr.Design | None = None, ok: bool = True):
        text = design.to_json() if design is not None else ""
        r = subprocess.run(
            [self.exe, *args], input=text, capture_output=True, text=True, check=False
        )
        if ok:
            assert r.returncode == 0, r.stderr
        return r

    def json(self, *args: str, design: cdpr.Design | None = None):
        return json.loads(self.run(*args, design=design).stdout)

    def error(self, *args: str, design: cdpr.Design | None = None) -> str:
        """The one line the command prints for bad input (exit status 2), without "cdpr: "."""
        r = self.run(*args, design=design, ok=False)
        assert r.returncode == 2, (r.returncode, r.stdout, r.stderr)
        line = r.stderr.strip()
        assert line.startswith("cdpr: ") and "\n" not in line, line
        return line[len("cdpr: "):]


@pytest.fixture(scope="session")
def cli() -> Cli:
    return Cli(cdpr_bin())
