"""Checks shared by the picture tests (pictures_test.sh, pictures_3d_test.sh):
each prints "ok" or "FAIL" and a line, and counts its failures."""
import json
import os

import numpy as np


class Checks:
    def __init__(self):
        self.failures = []

    def expect(self, ok, what):
        print(("ok   " if ok else "FAIL ") + what)
        if not ok:
            self.failures.append(what)

    def exit_code(self):
        return 1 if self.failures else 0


def side_view(checks, run, R1, eps, b):
    """The side view of RUN/pictures is not blank, its dark bridge is centred
    on the axis, its edge at the equator lies within eps of R1 and the
    plates are drawn within a pixel of +-b/2."""
    info = json.load(open(run + "/pictures/pictures.json"))
    side = info["side"]
    img = np.load(os.path.join(run, "pictures", side["array"]))
    px = side["pixel_um"]
    x0, x1, z0, z1 = side["extent_um"]
    zs = z0 + px * (np.arange(img.shape[0]) + 0.5)
    xs = x0 + px * (np.arange(img.shape[1]) + 0.5)
    checks.expect(img.std() > 0.1,
                  "side view is not blank (std %.3f)" % img.std())
    row = img[np.argmin(np.abs(zs))]
    dark = np.where(row < 0.5 * (row[0] + row.min()))[0]
    left, right = xs[dark[0]], xs[dark[-1]]
    checks.expect(abs(left + right) <= 2 * px,
                  "side view: the bridge is centred (%.2f, %.2f um)"
                  % (left, right))
    checks.expect(R1 - eps <= right <= R1 + px,
                  "side view: equator edge %.2f um within eps of R1 = %.2f um"
                  % (right, R1))
    plates = np.where(np.all(img == img[0, 0], axis=1) & (img[:, 0] < 0.3))[0]
    inner = zs[plates[plates < img.shape[0] // 2][-1]] + px / 2, \
        zs[plates[plates > img.shape[0] // 2][0]] - px / 2
    checks.expect(abs(inner[0] + b / 2) <= px and abs(inner[1] - b / 2) <= px,
                  "side view: plates at (%.2f, %.2f) um, b/2 = %.2f um"
                  % (inner[0], inner[1], b / 2))
