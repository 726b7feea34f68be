#!/usr/bin/python3
"""The Python binding's offline run against the CLI's, on the same drive (docs/python.md, target:
within 10 % of the CLI's time). Median of N times each, alternating, on one machine: wall-clock and CPU time (user + system: of
the CLI's process, of this process for Python), the latter the fair figure on a loaded machine:

    scripts/python-vs-cli.py [--build build] [--runs 5] [--algorithm mpc] [--input LOG]

The CLI: `mpcue run --quiet --algorithm A --input LOG --out TMP` (its process, reading the log,
the run, writing trajectory.csv and metrics.json; --no-plots, since Python draws none either). Python: mpcue.run(input=LOG, algorithm=A) with .metrics and .trajectory (the numpy
arrays), in this process.
"""

import argparse
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--build", default=str(ROOT / "build"), help="build directory (default build)")
    p.add_argument("--runs", type=int, default=5)
    p.add_argument("--algorithm", default="mpc")
    p.add_argument("--input", default=str(ROOT / "data" / "torcs_forza_berniw_100hz.csv"))
    a = p.parse_args()
    build = Path(a.build).resolve()
    sys.path.insert(0, str(build / "python"))
    import mpcue  # noqa: PLC0415 (from the build tree)

    cli = [str(build / "mpcue"), "run", "--quiet", "--no-plots", "--algorithm", a.algorithm,
           "--input", a.input]
    env = dict(os.environ, MPCUE_PROGRESS="0")
    def children_cpu():
        u = resource.getrusage(resource.RUSAGE_CHILDREN)
        return u.ru_utime + u.ru_stime

    cli_wall, cli_cpu, py_wall, py_cpu = [], [], [], []
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(a.runs):
            start, cpu = time.perf_counter(), children_cpu()
            subprocess.run(cli + ["--out", f"{tmp}/run{i}"], check=True, env=env)
            cli_wall.append(time.perf_counter() - start)
            cli_cpu.append(children_cpu() - cpu)
            start, cpu = time.perf_counter(), time.process_time()
            r = mpcue.run(input=a.input, algorithm=a.algorithm)
            _ = r.metrics, r.trajectory
            py_wall.append(time.perf_counter() - start)
            py_cpu.append(time.process_time() - cpu)

    def line(label, wall, cpu, what):
        w, c = statistics.median(wall), statistics.median(cpu)
        print(f"  {label:<7} wall {w:6.3f} s  cpu {c:6.3f} s  (cpu: {' '.join(f'{s:.3f}' for s in cpu)})"
              f"  {what}")
        return w, c

    print(f"drive {Path(a.input).name}, {a.algorithm}, {len(r)} ticks, median of {a.runs}:")
    cw, cc = line("CLI", cli_wall, cli_cpu, " ".join(cli[1:]))
    pw, pc = line("Python", py_wall, py_cpu, "mpcue.run() + .metrics + .trajectory")
    print(f"  Python / CLI: wall {pw / cw:.3f}, cpu {pc / cc:.3f} (target <= 1.10)")
    return 0 if pc <= 1.10 * cc else 1


if __name__ == "__main__":
    sys.exit(main())
