#!/usr/bin/env python3
"""Python-side timings of the module `pullbounds` (make bench): prints one JSON
line with python_overhead_us (one call of Curves.upper on a Python float,
median of 7 runs of 100000 calls) and python_curve_ms_exact (Object.bounds
on 201 rho of the bench's ~600-point square, including the array round trip).

usage: PYTHONPATH=build/python python_bench.py TABLE.h5
"""
import json
import sys
import time

import numpy as np
import pullbounds as pb


def median_of(f, runs=7):
    t = []
    for _ in range(runs):
        t0 = time.perf_counter()
        f()
        t.append(time.perf_counter() - t0)
    return sorted(t)[len(t) // 2]


def main(argv):
    if len(argv) != 2 or argv[1] in ("-h", "--help"):
        print(__doc__)
        return 2 if len(argv) != 2 else 0
    table = pb.Table.open(argv[1])
    curves = table.curves(table.objects()[0], 0, table.class_keys[0])
    upper = curves.upper
    calls = 100000

    def many():
        for _ in range(calls):
            upper(0.3)

    overhead_us = median_of(many) / calls * 1e6
    square = np.array([[-0.045, -0.045], [0.045, -0.045], [0.045, 0.045], [-0.045, 0.045]])
    obj = pb.Object(square, grid_spacing=0.0039, cop=("press_pull", 1 / 3))
    rho = np.linspace(-np.pi, np.pi, 201)
    curve_ms = median_of(lambda: obj.bounds((0.045, -0.009), rho, "exact")) * 1e3
    print(f"python: Curves.upper(float) {overhead_us:.2f} us per call; Object.bounds 201 rho {curve_ms:.1f} ms")
    print(json.dumps({"python_overhead_us": round(overhead_us, 3), "python_curve_ms_exact": round(curve_ms, 2)}))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
