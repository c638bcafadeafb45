#!/usr/bin/env python3
"""Inputs of the near-parallel conformance cases (test/data/rvo2_3d_extra_cases.csv, rows np*).

Agent 0 flies almost straight at a static neighbour: v_ij is at an angle theta, sin(theta) in
[1e-4, 3e-2] (log-uniform), from p_rel and beyond the cut-off cap, so the neighbour's plane
comes from the cone branch, where RVO2-3D's single precision loses accuracy. 0-6 random
neighbours besides, half of them static. Seeded; numbers printed with 6 decimals in the
orca_conformance input format (the reference columns are added by running RVO2-3D outside
this repository, see test/data/README.md).

usage: near_parallel_cases.py ATTEMPTS > cases.csv   (the data set used 60)
"""
import csv
import math
import random
import sys

NEIGHBOUR_COLUMNS = ['px', 'py', 'pz', 'vx', 'vy', 'vz', 'radius']
HEADER = ('case_id,time_step,px,py,pz,vx,vy,vz,pref_vx,pref_vy,pref_vz,radius,max_speed,'
          'time_horizon,neighbor_dist,max_neighbors,n_neighbors').split(',')
HEADER += ['n%d_%s' % (j, k) for j in range(1, 11) for k in NEIGHBOUR_COLUMNS]


def main():
    rng = random.Random(20261313)

    def unit():
        while True:
            v = [rng.uniform(-1, 1) for _ in range(3)]
            n = math.sqrt(sum(x * x for x in v))
            if 0.1 < n <= 1:
                return [x / n for x in v]

    out = csv.writer(sys.stdout, lineterminator='\n')
    out.writerow(HEADER)
    for k in range(int(sys.argv[1])):
        radius = rng.uniform(0.3, 1.0)
        max_speed = rng.uniform(1.5, 3.0)
        tau = rng.uniform(1.0, 3.0)
        pos = [rng.uniform(-5, 5) for _ in range(3)]
        axis = unit()
        rj = rng.uniform(0.3, 1.5)
        dist = rng.uniform(1.5, 3.0) * (radius + rj)
        if dist / tau * 1.1 > 0.95 * max_speed:
            continue  # the cone branch needs v_ij·axis > dist / tau inside the speed ball
        speed = rng.uniform(max(dist / tau * 1.1, 0.5), 0.95 * max_speed)
        sin_t = 10 ** rng.uniform(-4, -1.5)
        perp = unit()
        d = sum(a * b for a, b in zip(perp, axis))
        perp = [p - d * a for p, a in zip(perp, axis)]
        pn = math.sqrt(sum(x * x for x in perp))
        perp = [x / pn for x in perp]
        vel = [speed * (math.sqrt(1 - sin_t ** 2) * a + sin_t * p) for a, p in zip(axis, perp)]
        others = [([pos[i] + dist * axis[i] for i in range(3)], [0.0, 0.0, 0.0], rj)]
        for _ in range(rng.randint(0, 6)):
            u = unit()
            r2 = rng.uniform(0.3, 1.5)
            dd = rng.uniform(1.3 * (radius + r2), 9.0)
            vj = [0.0] * 3 if rng.random() < 0.5 else [x * rng.uniform(0, max_speed) for x in unit()]
            others.append(([pos[i] + dd * u[i] for i in range(3)], vj, r2))
        pref = [x * rng.uniform(0, 1.2 * max_speed) for x in unit()]
        f = lambda x: '%.6f' % x
        row = ['np%d' % k, f(0.125)] + [f(x) for x in pos + vel + pref]
        row += [f(radius), f(max_speed), f(tau), f(10.0), '10', str(len(others))]
        for j in range(10):
            if j < len(others):
                p, v, r = others[j]
                row += [f(x) for x in p + v] + [f(r)]
            else:
                row += [''] * 7
        out.writerow(row)


if __name__ == '__main__':
    main()
