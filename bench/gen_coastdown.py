#!/usr/bin/env python3
"""Resample a coast-down trace (time_s, speed_mps, ...) to N rows for scaling tests of
`ptsim coastdown --fit`.  Usage: gen_coastdown.py TRACE.csv N OUT.csv
The trace is linearly interpolated in time, so the fit of the resampled data gives the same
coefficients as the trace up to the interpolation error."""
import sys


def main():
    src, n, dst = sys.argv[1], int(sys.argv[2]), sys.argv[3]
    t, v = [], []
    with open(src) as f:
        head = f.readline().strip().split(",")
        it, iv = head.index("time_s"), head.index("speed_mps")
        for line in f:
            cells = line.strip().split(",")
            t.append(float(cells[it]))
            v.append(float(cells[iv]))
    t0, t1 = t[0], t[-1]
    j = 0
    with open(dst, "w") as out:
        out.write("time_s,speed_mps\n")
        for i in range(n):
            ti = t0 + (t1 - t0) * i / (n - 1)
            while j + 2 < len(t) and t[j + 1] < ti:
                j += 1
            w = (ti - t[j]) / (t[j + 1] - t[j])
            out.write("%.9f,%.9f\n" % (ti, v[j] + w * (v[j + 1] - v[j])))


if __name__ == "__main__":
    main()
