#!/usr/bin/python3
"""Writes a synthetic 11-label thorax of the paper's size (512 x 512 x 111 voxels, 0.7 x 0.7 x
2.5 mm, uint8 NRRD): 0 air, 1 fat/skin, 2 muscle, 3 bone (spine and sternum), 4 right lung,
5 left lung, 6 heart muscle, 7 blood pool, 8 liver, 9 aorta, 10 spinal cord.

usage: make_thorax11.py OUT.nrrd [NX NY NZ]
"""
import sys

import numpy as np


def main():
    out = sys.argv[1]
    nx, ny, nz = (int(a) for a in sys.argv[2:5]) if len(sys.argv) >= 5 else (512, 512, 111)
    sx, sy, sz = 0.7 * 512 / nx, 0.7 * 512 / ny, 2.5 * 111 / nz
    x = (np.arange(nx) - nx / 2 + 0.5) * sx
    y = (np.arange(ny) - ny / 2 + 0.5) * sy
    z = (np.arange(nz) + 0.5) * sz
    Z, Y, X = np.meshgrid(z, y, x, indexing="ij")  # (nz, ny, nx): x fastest in memory
    L = np.zeros(Z.shape, dtype=np.uint8)

    def ell(cx, cy, cz, rx, ry, rz):
        return ((X - cx) / rx) ** 2 + ((Y - cy) / ry) ** 2 + ((Z - cz) / rz) ** 2 <= 1.0

    def cyl(cx, cy, rx, ry, z0, z1):
        return (((X - cx) / rx) ** 2 + ((Y - cy) / ry) ** 2 <= 1.0) & (Z >= z0) & (Z <= z1)

    H = nz * sz
    body = cyl(0, 0, 165, 120, -1, H + 1)
    L[body] = 1
    L[cyl(0, 0, 155, 110, -1, H + 1)] = 2
    L[ell(-70, -5, 0.6 * H, 55, 75, 0.55 * H) & body] = 4
    L[ell(70, -5, 0.6 * H, 55, 75, 0.55 * H) & body] = 5
    L[ell(10, -40, 0.45 * H, 50, 45, 0.3 * H)] = 6
    L[ell(12, -40, 0.45 * H, 30, 26, 0.2 * H)] = 7
    L[ell(-60, -20, 0.05 * H, 80, 60, 0.25 * H) & body] = 8
    L[cyl(15, 25, 12, 12, 0.1 * H, H + 1)] = 9
    L[cyl(0, 75, 22, 20, -1, H + 1)] = 3
    L[cyl(0, -100, 10, 6, 0.3 * H, 0.9 * H)] = 3
    L[cyl(0, 75, 7, 7, -1, H + 1)] = 10
    with open(out, "wb") as f:
        f.write(("NRRD0004\ntype: uint8\ndimension: 3\nsizes: %d %d %d\n"
                 "spacings: %g %g %g\nencoding: raw\n\n" % (nx, ny, nz, sx, sy, sz)).encode())
        f.write(L.tobytes(order="C"))
    counts = np.bincount(L.ravel(), minlength=11)
    print("wrote %s: %dx%dx%d, labels %s" % (out, nx, ny, nz, " ".join(str(int(c)) for c in counts)))


if __name__ == "__main__":
    main()
