#!/usr/bin/env python3
"""The reference side of `cargo xtask bench-io`: numpy.loadtxt on the same CSV file fdi reads,
and the file written as .npy, .npz and .mat for fdi's binary readers.

    python3 io_reference.py FILE.csv OUT_DIR REPEATS

Prints `loadtxt MEDIAN_SECONDS MB_PER_S` and writes OUT_DIR/test.npy (samples x channels,
time column dropped), test.npz (u, y, dt; stored, not compressed) and test.mat (u, y, dt;
level 5, uncompressed), with the first 3 channels as inputs.
"""
import os
import statistics
import sys
import time

import numpy as np
import scipy.io


def main():
    path, out, repeats = sys.argv[1], sys.argv[2], int(sys.argv[3])
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        data = np.loadtxt(path, delimiter=",", skiprows=1)
        times.append(time.perf_counter() - start)
    median = statistics.median(times)
    size = os.path.getsize(path) / 1e6
    print(f"loadtxt {median:.6f} {size / median:.1f}")
    dt = float(np.median(np.diff(data[:, 0])))
    channels = data[:, 1:]
    u, y = channels[:, :3], channels[:, 3:]
    os.makedirs(out, exist_ok=True)
    np.save(os.path.join(out, "test.npy"), channels)
    np.savez(os.path.join(out, "test.npz"), u=u, y=y, dt=dt)
    scipy.io.savemat(os.path.join(out, "test.mat"), {"u": u, "y": y, "dt": dt})


if __name__ == "__main__":
    main()
