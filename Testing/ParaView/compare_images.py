"""How two images of the same size (RGB, 8 bits) differ, for the pvbatch tests; run it with pvbatch or pvpython.

  pvbatch compare_images.py A.png B.png [--min-psnr DB] [--max-psnr DB] [--tolerance T]
      [--max-pixels N] [--min-pixels N]

Prints the PSNR, the largest difference and the number of pixels off by more than T (any channel, 0-255;
default 16); exit 1 when a bound is not met, 2 on bad input. The PSNR is the overall match; the pixel count
catches a thin seam that the PSNR averages away.
"""
import argparse
import math
import os
import sys

from vtkmodules.vtkIOImage import vtkPNGReader


def pixels(path):
    if not os.path.isfile(path):
        sys.stderr.write("compare_images.py: %s: no such file\n" % path)
        sys.exit(2)
    r = vtkPNGReader()
    r.SetFileName(path)
    r.Update()
    image = r.GetOutput()
    a = image.GetPointData().GetScalars()
    if a is None or a.GetNumberOfComponents() < 3:
        sys.stderr.write("compare_images.py: %s: expected an RGB PNG\n" % path)
        sys.exit(2)
    return image.GetDimensions()[:2], a


def difference(a, b, tolerance):
    n = a.GetNumberOfTuples()
    sse, largest, off = 0.0, 0.0, 0
    for i in range(n):
        worst = 0.0
        for c in range(3):
            d = abs(a.GetComponent(i, c) - b.GetComponent(i, c))
            sse += d * d
            worst = max(worst, d)
        largest = max(largest, worst)
        off += worst > tolerance
    mse = sse / (3.0 * n)
    return (float("inf") if mse == 0.0 else 10.0 * math.log10(255.0 * 255.0 / mse)), largest, off


def main(argv):
    p = argparse.ArgumentParser(prog="compare_images.py")
    p.add_argument("a")
    p.add_argument("b")
    p.add_argument("--min-psnr", type=float)
    p.add_argument("--max-psnr", type=float)
    p.add_argument("--tolerance", type=float, default=16.0)
    p.add_argument("--max-pixels", type=int)
    p.add_argument("--min-pixels", type=int)
    args = p.parse_args(argv)
    (size_a, a), (size_b, b) = pixels(args.a), pixels(args.b)
    if size_a != size_b:
        sys.stderr.write("compare_images.py: %s is %dx%d, %s is %dx%d: expected the same size\n"
                         % (args.a, size_a[0], size_a[1], args.b, size_b[0], size_b[1]))
        sys.exit(2)
    value, largest, off = difference(a, b, args.tolerance)
    over = "pixels off by more than %g" % args.tolerance
    checks = [("PSNR", value, ">=", args.min_psnr), ("PSNR", value, "<=", args.max_psnr),
              (over, off, "<=", args.max_pixels), (over, off, ">=", args.min_pixels)]
    failed = [c for c in checks if c[3] is not None and not (c[1] >= c[3] if c[2] == ">=" else c[1] <= c[3])]
    needs = ", ".join("%s %s %g" % (c[0], c[2], c[3]) for c in checks if c[3] is not None)
    print("%s: %s vs %s: PSNR %.1f dB, largest difference %d, %d %s (need %s)"
          % ("FAIL" if failed else "ok", args.a, args.b, value, largest, off, over, needs or "nothing"))
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main(sys.argv[1:])
