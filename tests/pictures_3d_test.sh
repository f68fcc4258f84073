#!/usr/bin/env bash
# The planar film series and the pictures of a 3D living bridge: a few steps
# of small_bridge.prm in 3D on a coarse mesh (eps = 12 um, 2 cells per 2 eps):
#  - the solution VTU holds the fields of the coupled physics;
#  - film_bottom.pvd and film_top.pvd list one file per output after t = 0,
#    each a surface of quads on its plate (z = -+b/2) whose density lies in
#    [0, 1], is 1 on the axis (the foot) and covers the area of R_film of
#    timeseries.csv (the film's covered area pi R_film^2) within one film cell;
#  - the side view, sampled through the volume, is not blank, its bridge is
#    centred and its equator edge lies within eps of R1, inside the plates at
#    +-b/2; the bottom view's foot is centred on the axis.
# Usage: pictures_3d_test.sh LIVEBRIDGE SOURCE_DIR WORK_DIR
set -u
exe=$1
src=$2
work=$3
rm -rf "$work"
mkdir -p "$work"
cd "$work" || exit 1
eps=12
timeout 300 "$exe" --quiet --output run \
  --set "Geometry/Dimension=3" --set "Phase field/Linear solver=amg" \
  --set "Phase field/Interface width=$eps" --set "Mesh/Cells per interface=2" \
  --set "Time/End time=0.004" --set "Output/Interval=0.002" \
  --set "Output/Checkpoint interval=0" \
  "$src/prm/small_bridge.prm" >run.log 2>&1 ||
  { echo "FAIL: the run failed"; tail run.log; exit 1; }
timeout 300 /usr/bin/python3 "$src/postprocess/pictures.py" run \
  --views side,bottom >pictures.log 2>&1 ||
  { echo "FAIL: pictures.py failed"; cat pictures.log; exit 1; }
/usr/bin/python3 - "$src/postprocess" run $eps <<'PY'
import json, os, sys
import numpy as np
sys.path.insert(0, sys.argv[1])
sys.path.insert(0, os.path.join(os.path.dirname(sys.argv[1]), "tests"))
import livebridge_io as lio
import pictures
import picture_checks
run, eps = sys.argv[2], float(sys.argv[3])
checks = picture_checks.Checks()
expect = checks.expect

series = lio.read_timeseries(run)
b = lio.read_summary(run)["b_um"]

last = pictures.read_pvd(run + "/solution.pvd")[-1][1]
_, _, data = pictures.read_vtu_pieces(os.path.join(run, last))
for name in ("phi", "nutrient_c", "growth_rate_per_h", "darcy_pressure_kPa",
             "darcy_velocity_um_per_h", "film_sink_per_h"):
    expect(name in data, "field %s in %s" % (name, last))

# the planar film series
out_times = [t for t, _ in pictures.read_pvd(run + "/solution.pvd")]
for plate, column, z in (("film_bottom", "R_film_bottom_um", -b / 2),
                         ("film_top", "R_film_top_um", b / 2)):
    entries = pictures.read_pvd(run + "/%s.pvd" % plate)
    expect([t for t, _ in entries] == [t for t in out_times if t > 0],
           "%s.pvd lists the outputs after t = 0" % plate)
    for t, name in entries:
        fp, cells, fd = pictures.read_vtu_pieces(os.path.join(run, name))
        rho = fd["film_density"].ravel()
        x, y = fp[:, 0], fp[:, 1]
        dx = np.min(np.diff(np.unique(x)))
        expect([k for k, _ in cells] == ["quad"] * len(cells) and
               np.allclose(fp[:, 2], z), "%s: quads on z = %g um" % (name, z))
        expect(rho.min() >= 0 and rho.max() <= 1 + 1e-12 and
               rho[np.argmin(np.hypot(x, y))] == 1,
               "%s: rho in [0, 1], 1 on the axis" % name)
        R_area = np.sqrt((rho >= 0.05).sum() * dx * dx / np.pi)
        R_film = float(np.interp(t, series["t_h"], series[column]))
        expect(abs(R_area - R_film) <= dx,
               "%s: covered radius %.2f um vs R_film %.2f um (one cell %.1f "
               "um)" % (name, R_area, R_film, dx))

# the pictures
picture_checks.side_view(checks, run, series["R1_um"][-1], eps, b)
info = json.load(open(run + "/pictures/pictures.json"))
bottom = info["bottom"]
rgb = np.load(os.path.join(run, "pictures", bottom["array"]))
pb = bottom["pixel_um"]
ext = bottom["extent_um"]
xb = ext[0] + pb * (np.arange(rgb.shape[1]) + 0.5)
lit = np.where(rgb[rgb.shape[0] // 2].max(axis=1) >= 0.5)[0]
expect(len(lit) > 0 and abs(xb[lit[0]] + xb[lit[-1]]) <= 2 * pb,
       "bottom view: the foot is centred (%.2f, %.2f um)"
       % (xb[lit[0]], xb[lit[-1]]) if len(lit) else "bottom view: a foot")
sys.exit(checks.exit_code())
PY
