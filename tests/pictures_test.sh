#!/usr/bin/env bash
# The fields of a living bridge's solution files and the pictures drawn from
# them (postprocess/pictures.py), on a short coarse run of small_bridge.prm
# (growth, films, Darcy flow):
#  - the solution VTU holds phi, mu, nutrient_c in [0, 1], growth_rate_per_h
#    in [0, 1/t_d], darcy_pressure_kPa, the vector
#    darcy_velocity_um_per_h (finite, not all zero) and film_sink_per_h
#    (>= 0, nonzero only within a film thickness of a plate);
#  - film_bottom.pvd and film_top.pvd list one file per output with a film,
#    whose density lies in [0, 1], is 1 on the axis (the foot) and reaches
#    R_film of timeseries.csv (rho = 0.05) within one film cell;
#  - the side view is not blank, its dark bridge is centred on the axis and
#    its edge at the equator lies within eps of R1 of timeseries.csv, inside
#    the plates drawn at +-b/2;
#  - the bottom view's bottom film (blue) ends at R_film_bottom within two
#    pixels; the kymograph and the movie (with ffmpeg) exist.
# Usage: pictures_test.sh LIVEBRIDGE SOURCE_DIR WORK_DIR
set -u
exe=$1
src=$2
work=$3
rm -rf "$work"
mkdir -p "$work"
cd "$work" || exit 1
eps=8
timeout 200 "$exe" --quiet --output run \
  --set "Phase field/Interface width=$eps" --set "Mesh/Cells per interface=2" \
  --set "Time/End time=1" --set "Output/Interval=0.5" \
  --set "Output/Checkpoint interval=0" \
  "$src/prm/small_bridge.prm" >run.log 2>&1 ||
  { echo "FAIL: the run failed"; tail run.log; exit 1; }
timeout 200 /usr/bin/python3 "$src/postprocess/pictures.py" run \
  --views side,bottom,kymograph,movie >pictures.log 2>&1 ||
  { echo "FAIL: pictures.py failed"; cat pictures.log; exit 1; }
/usr/bin/python3 - "$src/postprocess" run $eps <<'PY'
import json, math, os, shutil, sys
import numpy as np
import meshio
sys.path.insert(0, sys.argv[1])
sys.path.insert(0, os.path.join(os.path.dirname(sys.argv[1]), "tests"))
import livebridge_io as lio
import pictures
import picture_checks
run, eps = sys.argv[2], float(sys.argv[3])
checks = picture_checks.Checks()
expect = checks.expect

series = lio.read_timeseries(run)
prm = lio.read_parameters(run + "/parameters.prm")
b = lio.read_summary(run)["b_um"]
h = prm.float("Biology/Film thickness")
alpha = 1 / prm.float("Biology/Doubling time")  # the code's alpha = 1/t_d

# the fields of the last solution file
last = pictures.read_pvd(run + "/solution.pvd")[-1][1]
points, cells, data = pictures.read_vtu_pieces(os.path.join(run, last))
for name in ("phi", "mu", "nutrient_c", "growth_rate_per_h",
             "darcy_pressure_kPa", "darcy_velocity_um_per_h",
             "film_sink_per_h"):
    expect(name in data, "field %s in %s" % (name, last))
if not checks.failures:
    c, g = data["nutrient_c"], data["growth_rate_per_h"]
    expect(c.min() >= -1e-6 and c.max() <= 1 + 1e-6, "nutrient in [0, 1]")
    expect(g.min() >= -1e-9 and g.max() <= alpha * (1 + 1e-6) and
           g.max() > 0, "growth rate in [0, 1/t_d] and positive somewhere")
    u = data["darcy_velocity_um_per_h"]
    expect(u.ndim == 2 and u.shape[1] == 3 and np.all(np.isfinite(u)) and
           np.abs(u).max() > 0, "velocity: a finite vector, not all zero")
    s = data["film_sink_per_h"].ravel()
    expect(s.min() >= -1e-9 and s.max() > 0,
           "film sink >= 0 and positive somewhere (max %.3g 1/h)" % s.max())
    # a cell field: zero on every cell that lies wholly farther than h
    # from both plates
    conn = np.vstack([c for kind, c in cells if kind == "quad"])
    z = points[conn, 1]
    away = np.abs(z).max(axis=1) < b / 2 - h - 1e-6
    expect(np.all(s[conn[away]] <= 1e-9 * s.max()),
           "film sink zero on the %d cells farther than h = %g um from the "
           "plates" % (away.sum(), h))

# the film series
out_times = [t for t, _ in pictures.read_pvd(run + "/solution.pvd")]
for plate, column in (("film_bottom", "R_film_bottom_um"),
                      ("film_top", "R_film_top_um")):
    entries = pictures.read_pvd(run + "/%s.pvd" % plate)
    with_film = [t for t in out_times if t > 0]
    expect([t for t, _ in entries] == with_film,
           "%s.pvd lists the outputs after t = 0" % plate)
    fp, _, fd = pictures.read_vtu_pieces(os.path.join(run, entries[-1][1]))
    rho = fd["film_density"].ravel()
    order = np.argsort(fp[:, 0])
    r, rho = fp[order, 0], rho[order]
    expect(rho.min() >= 0 and rho.max() <= 1 + 1e-12 and rho[0] == 1,
           "%s: rho in [0, 1], 1 on the axis" % plate)
    expect(np.allclose(fp[:, 1], -b / 2 if plate == "film_bottom" else b / 2),
           "%s: the line lies on its plate" % plate)
    front = r[np.where(rho >= 0.05)[0][-1]]
    R_film = series[column][-1]
    dr = prm.float("Film/Mesh spacing")
    expect(abs(front - R_film) <= dr,
           "%s: front %.2f um vs R_film %.2f um (one cell %.1f um)"
           % (plate, front, R_film, dr))

# the pictures
picture_checks.side_view(checks, run, series["R1_um"][-1], eps, b)
info = json.load(open(run + "/pictures/pictures.json"))
bottom = info["bottom"]
rgb = np.load(os.path.join(run, "pictures", bottom["array"]))
ext = bottom["extent_um"]
pb = bottom["pixel_um"]
xb = ext[0] + pb * (np.arange(rgb.shape[1]) + 0.5)
blue = np.where(rgb[rgb.shape[0] // 2, :, 2] >= 0.05)[0]
R_film = series["R_film_bottom_um"][-1]
expect(abs(xb[blue[-1]] - R_film) <= 2 * pb + prm.float("Film/Mesh spacing"),
       "bottom view: blue film ends at %.2f um, R_film_bottom %.2f um"
       % (xb[blue[-1]], R_film))
expect(os.path.getsize(run + "/pictures/kymograph.png") > 10000,
       "kymograph.png written")
if shutil.which("ffmpeg"):
    expect(os.path.getsize(run + "/pictures/movie.mp4") > 1000,
           "movie.mp4 written")
sys.exit(checks.exit_code())
PY
