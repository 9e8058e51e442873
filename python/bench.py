"""Times Design.evaluate on an n x n grid against the `cdpr` command on the same grid.

    python python/bench.py [--n 1024] [--preset fig3a] [--repeat 5] [--cdpr target/release/cdpr]

Like for like, three pairs, each the same single-threaded core functions on the same design
and grid (the global indices, the interference-free map, and with a phi range the orientation
workspaces), each figure the best of --repeat runs:

1. `cdpr eval DESIGN.json --nx N --ny N` (no maps; timed from process start to exit) against
   evaluate(maps=False): the same work, the same answer. The issue's bound (<= 1.2x) is this
   ratio.
2. `cdpr eval ... --maps` (the maps printed as JSON, to /dev/null) against evaluate() (the maps
   returned as (ny, nx) float64 arrays): the same work, each in its own output format.
3. For scale, the core's own time for the four maps alone, `cdpr bench --n N --preset ID`
   (no interference map, no output), against evaluate(): what the interference map, the
   float64 arrays and the call cost on top.

(That evaluate lets go of the GIL while the core computes is a test:
tests/test_parallel.py::test_evaluate_releases_the_gil.)
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import cdpr

ROOT = Path(__file__).resolve().parents[1]


def best_of(repeat: int, f) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return min(times)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=1024)
    ap.add_argument("--preset", default="fig3a", help="a preset id, or 'all'")
    ap.add_argument("--repeat", type=int, default=5)
    target = ROOT / os.environ.get("CARGO_TARGET_DIR", "target")  # ROOT / an absolute path = it
    ap.add_argument("--cdpr", default=os.environ.get("CDPR_BIN", str(target / "release/cdpr")))
    a = ap.parse_args()
    if not Path(a.cdpr).exists():
        print(f"bench: no command at {a.cdpr}: run `cargo build --release --bin cdpr` "
              "(or give --cdpr PATH)", file=sys.stderr)
        return 2
    ids = [p["id"] for p in cdpr.presets()] if a.preset == "all" else [a.preset]
    n = a.n
    print(f"evaluate on {n} x {n} = {n * n} poses, best of {a.repeat}; command {a.cdpr}")
    worst = 0.0
    for pid in ids:
        d = cdpr.preset(pid)
        try:
            d.evaluate(nx=n, ny=n, maps=False)  # also a warm-up
        except cdpr.DesignError as e:
            print(f"{pid}: skipped: {e}")
            continue
        with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as f:
            f.write(d.to_json())
            path = f.name
        try:
            cmd = [a.cdpr, "eval", path, "--nx", str(n), "--ny", str(n)]
            t_cli = best_of(a.repeat, lambda: subprocess.run(cmd, check=True,
                                                             stdout=subprocess.DEVNULL))
            t_start = best_of(a.repeat, lambda: subprocess.run(
                [a.cdpr, "eval", path, "--nx", "1", "--ny", "1"], check=True,
                stdout=subprocess.DEVNULL))
            t_cli_maps = best_of(min(a.repeat, 2), lambda: subprocess.run(
                [*cmd, "--maps"], check=True, stdout=subprocess.DEVNULL))
            bench = subprocess.run([a.cdpr, "bench", "--n", str(n), "--preset", pid,
                                    "--repeat", str(a.repeat), "--json"], check=True,
                                   capture_output=True, text=True).stdout
            t_core = n * n / json.loads(bench)[0]["best_poses_per_second"]
        finally:
            os.unlink(path)
        t_glob = best_of(a.repeat, lambda: d.evaluate(nx=n, ny=n, maps=False))
        t_maps = best_of(a.repeat, lambda: d.evaluate(nx=n, ny=n))
        worst = max(worst, t_glob / t_cli)
        maps = len(d.evaluate(nx=2, ny=2).maps)
        print(f"{pid}:\n"
              f"  1. cdpr eval {t_cli:.3f} s (process start and a 1x1 grid: {t_start:.3f} s)"
              f" | evaluate(maps=False) {t_glob:.3f} s = {t_glob / t_cli:.2f}x\n"
              f"  2. cdpr eval --maps {t_cli_maps:.3f} s | evaluate() ({maps} float64 maps) "
              f"{t_maps:.3f} s = {t_maps / t_cli_maps:.2f}x\n"
              f"  3. cdpr bench (the four maps alone) {t_core:.3f} s | evaluate() "
              f"{t_maps:.3f} s = {t_maps / t_core:.2f}x")
    print(f"worst ratio evaluate(maps=False) / cdpr eval (1.): {worst:.2f} "
          "(the issue asks for <= 1.2)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
