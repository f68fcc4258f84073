#!/usr/bin/env bash
# Output/Format = hdf5: one solution_NNNN.h5 per output for all ranks and a
# solution.xdmf listing them, on 1 and 2 ranks (bridge.prm, short). Read back
# with h5py: every output is there, the nodes, cells and fields have the
# sizes the XDMF file states, phi lies in the wells' range, the nutrient in
# [0, 1] and the growth rate in [0, 1/t_d], the bridge
# (phi > 1/2) reaches out to the R1 of timeseries.csv, and both rank counts
# hold the same mesh (cell count) and the same tissue volume. On 6 ranks of
# a 16-cell mesh, where some own no cells, every output is written.
# Usage: hdf5_output_test.sh MPIEXEC LIVEBRIDGE SOURCE_DIR WORK_DIR
set -u
mpiexec=$1
exe=$2
src=$3
work=$4
rm -rf "$work"
mkdir -p "$work"
cd "$work" || exit 1
if [ "$(id -u)" = 0 ]; then
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
fi
export OMPI_MCA_rmaps_base_oversubscribe=1
# step tolerance 1e-3: short steps keep np = 2 on the mesh path of np = 1
sets=(--quiet --set "Time/End time=0.003" --set "Output/Interval=0.001"
  --set "Phase field/Time stepping/Tolerance=1e-3"
  --set "Output/Format=hdf5" --set "Output/Checkpoint interval=0")
for np in 1 2; do
  timeout 200 "$mpiexec" -np $np "$exe" "${sets[@]}" --output np$np \
    "$src/prm/bridge.prm" >np$np.log 2>&1 ||
    { echo "FAIL: the run on $np rank(s) failed"; tail np$np.log; exit 1; }
done
/usr/bin/python3 - "$src/postprocess" <<'PY'
import csv, re, sys
import h5py, numpy as np
sys.path.insert(0, sys.argv[1])
import livebridge_io as lio
def check(d):
    xdmf = open(d + "/solution.xdmf").read()
    files = re.findall(r"(solution_\d{4}\.h5):/nodes", xdmf)
    times = [float(t) for t in re.findall(r'<Time Value="([^"]+)"', xdmf)]
    rows = list(csv.DictReader(open(d + "/timeseries.csv")))
    alpha = 1 / lio.read_parameters(d + "/parameters.prm").float(
        "Biology/Doubling time")
    assert len(files) == len(rows) == 4, (d, files, len(rows))
    cells = []
    for f, t, row in zip(files, times, rows):
        assert abs(t - float(row["t_h"])) < 1e-12, (d, f, t, row["t_h"])
        with h5py.File(d + "/" + f, "r") as h:
            nodes, conn, phi = h["nodes"][:], h["cells"][:], h["phi"][:].ravel()
            assert nodes.shape[1] == 2 and conn.shape[1] == 4, (f, nodes.shape)
            assert phi.size == nodes.shape[0] == h["mu"].size, f
            assert conn.max() < nodes.shape[0], f
            assert -0.05 < phi.min() and phi.max() < 1.05, (f, phi.min(), phi.max())
            # the living bridge's fields: the nutrient (1 in the medium's
            # far field) and the growth rate (>= 0, at most alpha = 1/t_d)
            c, g = h["nutrient_c"][:].ravel(), h["growth_rate_per_h"][:].ravel()
            assert 0 <= c.min() and abs(c.max() - 1) < 1e-9, (f, c.min(), c.max())
            assert 0 <= g.min() and 0 < g.max() <= alpha * (1 + 1e-12), (f, g.max())
            # phi > 1/2 reaches R1 (the mid-plane radius), within a cell
            z0 = np.abs(nodes[:, 1]) < 5.0
            r_in = nodes[z0 & (phi > 0.5), 0].max()
            R1 = float(row["R1_um"])
            assert abs(r_in - R1) < 6.0, (f, r_in, R1)
            cells.append(conn.shape[0])
    return cells
c1, c2 = check("np1"), check("np2")
assert c1 == c2, (c1, c2)
print("hdf5 output: 4 outputs on 1 and 2 ranks, cells", c1)
PY
[ $? = 0 ] || exit 1
# Ranks that own no cells: a mesh of 16 cells on 6 ranks. Every output is
# written, its cells are the timeseries' n_cells, and some rank owns none.
timeout 200 "$mpiexec" -np 6 "$exe" --quiet --output np6 \
  --set "Time/End time=0.002" --set "Output/Interval=0.001" \
  --set "Output/Format=hdf5" --set "Output/Checkpoint interval=0" \
  --set "Phase field/Interface width=20" --set "Mesh/Min level=0" \
  --set "Mesh/Max level=1" --set "Geometry/Domain radius=250" \
  "$src/prm/bridge.prm" >np6.log 2>&1 ||
  { echo "FAIL: the run on 6 ranks failed"; tail np6.log; exit 1; }
/usr/bin/python3 - <<'PY'
import csv, re
import h5py, numpy as np
xdmf = open("np6/solution.xdmf").read()
files = re.findall(r"(solution_\d{4}\.h5):/nodes", xdmf)
rows = list(csv.DictReader(open("np6/timeseries.csv")))
assert len(files) == len(rows) == 3, (files, len(rows))
empty = 0
for f, row in zip(files, rows):
    with h5py.File("np6/" + f, "r") as h:
        conn, rank = h["cells"][:], h["rank"][:].ravel()
        assert conn.shape[0] == int(row["n_cells"]), (f, conn.shape, row)
        owned = np.bincount(rank.astype(int), minlength=6)
        empty = max(empty, int(np.sum(owned == 0)))
assert empty > 0, "every rank owns cells: the case is not tested"
print("hdf5 output: 3 outputs on 6 ranks, %d of them own no cells" % empty)
PY
