#!/usr/bin/env python3
"""How good is a benchmark log's odometry? (services/slam/README.md, round 7)

For each CARMEN log of the SLAM benchmark: the raw odometry's relation error over the relations at
most --max-span-s apart, and, given a SLAM trajectory of that log (TUM, e.g. bench-slam --tum-out),
the per-scan disagreement between the odometry's rotation and the trajectory's.

  tools/eval/slam/odometry_quality.py --data ../shared/data/slam-benchmark intel fr-clinic \
      --tum intel=/tmp/on/intel-odom.tum --tum fr-clinic=/tmp/on/fr-clinic-odom.tum
"""
import argparse
import bisect
import gzip
import math
import os
import statistics
import sys


def compose(a, b):
    c, s = math.cos(a[2]), math.sin(a[2])
    return (a[0] + c * b[0] - s * b[1], a[1] + s * b[0] + c * b[1], a[2] + b[2])


def inverse(a):
    c, s = math.cos(a[2]), math.sin(a[2])
    return (-c * a[0] - s * a[1], s * a[0] - c * a[1], -a[2])


def wrap(t):
    return (t + math.pi) % (2 * math.pi) - math.pi


def read_odometry(path):
    """(stamp, laser pose from odometry) of every ROBOTLASER1 line, sorted by stamp."""
    rows = []
    with gzip.open(path, "rt") as f:
        for line in f:
            v = line.split()
            if not v or v[0] != "ROBOTLASER1":
                continue
            n = int(v[8])
            k = 9 + n
            k += 1 + int(v[k])
            rows.append((float(v[k + 11]), (float(v[k]), float(v[k + 1]), float(v[k + 2]))))
    rows.sort()
    return [r[0] for r in rows], [r[1] for r in rows]


def nearest(stamps, poses, t):
    i = bisect.bisect_left(stamps, t)
    j = min((j for j in (i - 1, i) if 0 <= j < len(stamps)), key=lambda j: abs(stamps[j] - t))
    return poses[j]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("datasets", nargs="+", help="log names (intel, aces, mit-csail, fr079, fr-clinic)")
    ap.add_argument("--data", default=os.environ.get("FLYDAR_DATA", "../shared/data/slam-benchmark"))
    ap.add_argument("--max-span-s", type=float, default=5.0, help="relations at most this far apart in time")
    ap.add_argument("--tum", action="append", default=[], metavar="NAME=FILE", help="a SLAM trajectory of a log")
    a = ap.parse_args()
    tums = dict(x.split("=", 1) for x in a.tum)
    for name in a.datasets:
        log, rel = os.path.join(a.data, name + ".clf.gz"), os.path.join(a.data, name + ".relations")
        if not os.path.exists(log) or not os.path.exists(rel):
            print(f"{name}: {log} or {rel} missing", file=sys.stderr)
            return 2
        stamps, poses = read_odometry(log)
        et, er = [], []
        with open(rel) as f:
            for line in f:
                v = line.split()
                if len(v) < 8 or v[0].startswith("#"):
                    continue
                t1, t2 = float(v[0]), float(v[1])
                if abs(t2 - t1) > a.max_span_s:
                    continue
                ref = (float(v[2]), float(v[3]), float(v[7]))
                e = compose(inverse(ref), compose(inverse(nearest(stamps, poses, t1)), nearest(stamps, poses, t2)))
                et.append(math.hypot(e[0], e[1]))
                er.append(abs(math.degrees(wrap(e[2]))))
        line = f"{name}: odometry relation error ({len(et)} relations <= {a.max_span_s:g} s apart) " \
               f"{statistics.fmean(et):.4f} m / {statistics.fmean(er):.3f} deg"
        if name in tums:
            traj = []
            with open(tums[name]) as f:
                for row in f:
                    v = row.split()
                    if len(v) >= 8 and not v[0].startswith("#"):
                        traj.append((float(v[0]), 2 * math.atan2(float(v[6]), float(v[7]))))
            d = sorted(abs(math.degrees(wrap((b[1] - a_[1]) - (nearest(stamps, poses, b[0])[2] -
                                                                 nearest(stamps, poses, a_[0])[2]))))
                       for a_, b in zip(traj, traj[1:]))
            line += f"; rotation disagreement per scan (deg) median {statistics.median(d):.3f} " \
                    f"p90 {d[int(0.9 * len(d))]:.3f} rms {math.sqrt(statistics.fmean(x * x for x in d)):.3f}"
        print(line)
    return 0


if __name__ == "__main__":
    sys.exit(main())
