#!/usr/bin/python3
"""Speed-up of trackdyn.run_batch from 1 to 2 threads: a batch of brake turns (the issue's target: >= 1.8x).

    PYTHONPATH=build/python /usr/bin/python3 bench/python_batch_speedup.py [--cases 1000] [--repeat 3]

Each case is the bundled Gerbert & Olsson brake turn (stationary-circle calibration + 10 s run) with its
own brake factor kb in [1.1, 1.6]; only the yaw rate is kept. Prints the best wall time of --repeat
batches per thread count, the speed-up and the parallel efficiency, how long a core stood idle in the
2-thread batch (2 x wall - process CPU time: the serial parts, which load on the host does not hide),
and checks the results of both thread counts are bit-identical. Run it on a quiet machine: other load
on the cores lowers the speed-up.
"""
import argparse
import os
import pathlib
import time

import numpy as np

import trackdyn

HERE = pathlib.Path(__file__).resolve().parent
SCENARIO = HERE.parent / "examples" / "scenarios" / "brake_turn_kb1.3.yaml"


def batch(n, threads):
    kb = np.linspace(1.1, 1.6, n)
    t0, c0 = time.perf_counter(), time.process_time()
    rs = trackdyn.run_batch([SCENARIO] * n, [{"drive.cletrac.brake_factor": float(k)} for k in kb], threads=threads,
                            columns=["yaw_rate_radps"])
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    return wall, max(0.0, threads * wall - cpu), rs


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", type=int, default=1000)
    ap.add_argument("--repeat", type=int, default=3)
    a = ap.parse_args()
    print(f"trackdyn {trackdyn.__version__}, {a.cases} brake turns per batch, {os.cpu_count()} cores, "
          f"best of {a.repeat}")
    best, idle, results = {}, {}, {}
    for _ in range(a.repeat):
        for threads in (1, 2):
            dt, idle_s, rs = batch(a.cases, threads)
            if dt < best.get(threads, float("inf")):
                best[threads], idle[threads] = dt, idle_s
            results[threads] = rs
    same = all(np.array_equal(x["series"]["yaw_rate_radps"], y["series"]["yaw_rate_radps"]) and x["events"] == y["events"]
               for x, y in zip(results[1], results[2]))
    status = {}
    for r in results[1]:
        status[r["status"]] = status.get(r["status"], 0) + 1
    speedup = best[1] / best[2]
    print(f"  1 thread : {best[1]:.3f} s  ({1e3 * best[1] / a.cases:.2f} ms per case)")
    print(f"  2 threads: {best[2]:.3f} s  ({1e3 * best[2] / a.cases:.2f} ms per case); a core stood idle for "
          f"{idle[2]:.3f} s of it (serial parts and the wait for the last case; host noise does not count here)")
    print(f"  speed-up {speedup:.2f}x, parallel efficiency {100 * speedup / 2:.0f} %; results identical: {same}; "
          f"status {status}")
    return 0 if same else 1


if __name__ == "__main__":
    raise SystemExit(main())
