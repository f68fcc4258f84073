#!/usr/bin/env bash
# Checkpoint/restart of the living bridge (prm/bridge.prm: growth, films,
# Darcy flow, remeshing), short variant:
#  1. a run to End time/2 extended by --resume to End time gives the rows of
#     an uninterrupted run (direct solves, no kept factorisation) to 1e-9
#     (measured 6e-11 in dt, the rest to every printed digit: the reloaded
#     mesh lists its cells in p4est's order, not in the order the run made
#     them, so sums are taken in another order);
#  2. runs killed by SIGKILL at several points (np = 1 and np = 2), each
#     time resumed, finish with the rows of the uninterrupted run on as
#     many ranks (to 1e-7: a checkpoint also drops the kept factorisation;
#     measured 1e-10);
#  3. SIGTERM: exit 143, status "interrupted", a checkpoint; resumed it
#     finishes; resumed on 2 ranks from what 1 rank wrote, it finishes with
#     the observables of 1 rank to 1e-5 (as np2_living_bridge: partitions
#     differ in round-off, and dt by up to 1 %);
#  4. a resume that changes the physics is refused (exit 2, one line,
#     nothing written); one without a checkpoint too;
#  5. a reduced level resumes by running again: the same rows;
#  6. an exception on one rank only aborts the job (exit 1), no hang;
#  7. one run at a time: a resume, a run or an --overwrite into the directory
#     of a running run exits 2 and leaves its files;
#  8. a run on a relative Mesh/File resumes from another working directory
#     (parameters.prm records the mesh's absolute path); one whose record
#     holds the relative path resumes from the directory it ran in;
#  9. a stale, taken MPI-IO semaphore of a checkpoint file hangs nothing.
# Usage: checkpoint_test.sh MPIEXEC LIVEBRIDGE SOURCE_DIR WORK_DIR
set -u
mpiexec=$1
exe=$2
src=$3
work=$4
rm -rf "$work"
mkdir -p "$work"
# mpiexec as root (CI) and 2 ranks on any machine
if [ "$(id -u)" = 0 ]; then
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
fi
export OMPI_MCA_rmaps_base_oversubscribe=1
cd "$work" || exit 1
prm=$src/prm/bridge.prm
t_end=0.008
# the step tolerance of 1e-3: short steps, so that the np = 2 runs stay on
# the mesh path of np = 1 (at the scene's 2e-2 the mesh of t = 0.004 h
# differs by a few cells)
base=(--quiet --set "Output/Interval=0.001"
  --set "Phase field/Time stepping/Tolerance=1e-3"
  --set "Phase field/Reuse factorisation=false")
fail=0
say_fail() {
  echo "FAIL: $*"
  fail=1
}

# The rows of two runs: identical text (but wall_s), or within a relative
# tolerance; the summaries' observables too.
compare() { # DIR_A DIR_B TOL [COLUMNS TO SKIP]
  /usr/bin/python3 - "$1" "$2" "$3" "${4:-}" <<'EOF'
import csv, json, sys
a, b, tol = sys.argv[1], sys.argv[2], float(sys.argv[3])
skip = ["wall_s"] + sys.argv[4].split()
def rows(d):
    with open(d + "/timeseries.csv") as f:
        return list(csv.DictReader(f))
ra, rb = rows(a), rows(b)
if len(ra) != len(rb):
    sys.exit(f"{b}: {len(rb)} rows, {a}: {len(ra)}")
worst, where = 0.0, None
for x, y in zip(ra, rb):
    for k in x:
        if k in skip or x[k] == y[k]:
            continue
        if tol == 0 or not x[k] or not y[k]:
            sys.exit(f"{b}: {k} at t = {x['t_h']} h is {y[k]}, {a}: {x[k]}")
        u, v = float(x[k]), float(y[k])
        d = abs(u - v) / max(abs(u), abs(v), 1e-300)
        if d > worst:
            worst, where = d, (k, x["t_h"])
if worst > tol:
    sys.exit(f"{b}: {where[0]} at t = {where[1]} h differs by {worst:.2g} "
             f"relative (tolerance {tol:g})")
sa = json.load(open(a + "/summary.json"))
sb = json.load(open(b + "/summary.json"))
# k is the least-squares slope of R1 over the rows: rows that agree to tol
# (|dR1| <= tol max R1) bound its difference by tol max R1 sum|t - tm| /
# sum (t - tm)^2, far more than tol |k| over a short run
ts = [float(x["t_h"]) for x in ra if x["R1_um"]]
tm = sum(ts) / max(len(ts), 1)
spread = sum((t - tm) ** 2 for t in ts)
slope_bound = (tol * max(abs(float(x["R1_um"])) for x in ra if x["R1_um"])
               * sum(abs(t - tm) for t in ts) / spread) if spread > 0 else 0
for k in ("status", "ruptured", "t_rupture_h", "k_um_per_h", "steps"):
    if k == "steps" and tol > 0:
        continue
    numeric = isinstance(sa.get(k), float) and isinstance(sb.get(k), float)
    allowed = (slope_bound if k == "k_um_per_h" else tol * abs(sa[k])
               ) if numeric else 0
    if sa.get(k) != sb.get(k) and not (
        tol > 0 and numeric and abs(sa[k] - sb[k]) <= allowed):
        sys.exit(f"{b}: summary {k} = {sb.get(k)}, {a}: {sa.get(k)}"
                 f" (allowed difference {allowed:.2g})")
if abs(sa["max_mass_balance_error"] - sb["max_mass_balance_error"]) > 1e-12:
    sys.exit(f"{b}: max_mass_balance_error {sb['max_mass_balance_error']}, "
             f"{a}: {sa['max_mass_balance_error']}")
print(f"{b}: {len(rb)} rows as {a}" +
      (" (text identical)" if worst == 0 else f" (max rel diff {worst:.2g})"))
EOF
}

# 0. the uninterrupted run; its wall time sets when the others are killed
start=$(date +%s.%N)
"$exe" "${base[@]}" --set "Time/End time=$t_end" --output ref "$prm" \
  >ref.log 2>&1 || { echo "FAIL: the reference run failed"; tail ref.log; exit 1; }
wall=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { print b - a }')
at() { awk -v w="$wall" -v f="$1" 'BEGIN { print w * f }'; } # a share of it

# 1. half, then extended by --resume
half=$(awk -v t=$t_end 'BEGIN { print t / 2 }')
"$exe" "${base[@]}" --set "Time/End time=$half" --output extend "$prm" \
  >extend.log 2>&1 || say_fail "the first half failed"
[ -f extend/checkpoint/slot_0/complete ] ||
  say_fail "a finished run kept no checkpoint"
"$exe" --resume extend --set "Time/End time=$t_end" >>extend.log 2>&1 ||
  say_fail "the extending resume failed"
grep -q "resuming from" extend.log || say_fail "the extension did not resume"
compare ref extend 1e-9 || fail=1

# 2. killed by SIGKILL and resumed, np = 1 and np = 2
timeout 300 "$mpiexec" -np 2 "$exe" "${base[@]}" --set "Time/End time=$t_end" \
  --output ref_np2 "$prm" >ref_np2.log 2>&1 ||
  { echo "FAIL: the reference run on 2 ranks failed"; tail ref_np2.log; exit 1; }
kill_and_resume() { # NAME NP REFERENCE DELAY...
  local name=$1 np=$2 reference=$3
  shift 3
  local launch=("$exe")
  [ "$np" -gt 1 ] && launch=("$mpiexec" -np "$np" "$exe")
  local kills=0
  for delay in "$@" ""; do
    # resume if a checkpoint exists (a kill may come before the first)
    local args=(--resume "$name")
    if [ -z "$(ls "$name"/checkpoint/*/complete 2>/dev/null)" ]; then
      args=("${base[@]}" --set "Time/End time=$t_end" --overwrite
        --set "Output/Checkpoint interval=0.001" --output "$name" "$prm")
    fi
    if [ -z "$delay" ]; then
      timeout 300 "${launch[@]}" "${args[@]}" >>"$name.log" 2>&1 ||
        { say_fail "$name: the last resume failed"; tail -5 "$name.log"; return; }
      break
    fi
    # a process group of its own: SIGKILL reaches mpiexec and its ranks
    setsid "${launch[@]}" "${args[@]}" >>"$name.log" 2>&1 &
    local pid=$!
    sleep "$delay"
    if kill -0 $pid 2>/dev/null; then
      kill -KILL -- -$pid 2>/dev/null
      [ -n "$(ls "$name"/checkpoint/*/complete 2>/dev/null)" ] &&
        kills=$((kills + 1))
    fi
    wait $pid 2>/dev/null
    sleep 0.2
  done
  local resumed
  resumed=$(grep -c "resuming from" "$name.log")
  [ "$kills" -ge 1 ] && [ "$resumed" -ge "$kills" ] ||
    say_fail "$name: $kills kills after a checkpoint, $resumed resumes" \
      "(want >= 1 and as many)"
  echo "$name: killed $kills times, resumed $resumed times"
  compare "$reference" "$name" 1e-7 || fail=1
}
kill_and_resume kill_np1 1 ref "$(at 0.35)" "$(at 0.55)"
kill_and_resume kill_np2 2 ref_np2 "$(at 0.45)" "$(at 0.65)"

# 3. SIGTERM: a checkpoint and status interrupted; resumed on 2 ranks
setsid "$exe" "${base[@]}" --set "Time/End time=$t_end" \
  --set "Output/Checkpoint interval=0" --output term "$prm" >term.log 2>&1 &
pid=$!
sleep "$(at 0.4)"
kill -TERM $pid
wait $pid
rc=$?
[ $rc = 143 ] || say_fail "SIGTERM: exit $rc (want 143)"
grep -q '"status": "interrupted"' term/summary.json ||
  say_fail "SIGTERM: summary.json does not say interrupted"
[ -n "$(ls term/checkpoint/*/complete 2>/dev/null)" ] ||
  say_fail "SIGTERM: no checkpoint"
cp -r term term_np2
timeout 300 "$exe" --resume term >>term.log 2>&1 ||
  say_fail "SIGTERM: the resume failed"
compare ref term 1e-7 || fail=1
timeout 300 "$mpiexec" -np 2 "$exe" --resume term_np2 >term_np2.log 2>&1 ||
  say_fail "SIGTERM: the resume on 2 ranks failed"
grep -q "written on 1 rank(s), resumed on 2" term_np2.log ||
  say_fail "SIGTERM: the rank change was not reported"
compare ref term_np2 1e-5 "dt_h n_dofs" || fail=1

# 4. refused resumes: changed physics, no checkpoint
before=$(md5sum extend/timeseries.csv)
"$exe" --resume extend --set "Biology/Doubling time=20" >bad.out 2>bad.err
rc=$?
[ $rc = 2 ] || say_fail "changed physics: exit $rc (want 2)"
[ "$(wc -l <bad.err)" = 1 ] && grep -q "Biology/Doubling time" bad.err ||
  { say_fail "changed physics: not one line naming the parameter"; cat bad.err; }
[ "$(md5sum extend/timeseries.csv)" = "$before" ] ||
  say_fail "changed physics: the run's files changed"
"$exe" "${base[@]}" --set "Time/End time=0.001" \
  --set "Output/Checkpoint interval=0" --output none "$prm" >none.log 2>&1
"$exe" --resume none >bad.out 2>bad.err
rc=$?
[ $rc = 2 ] && grep -q "no complete checkpoint" bad.err ||
  say_fail "no checkpoint: exit $rc, $(cat bad.err)"

# 5. a reduced level: resumed = run again, the same rows
"$exe" --quiet --set "Model/Level=quasistatic" --output qs "$prm" >qs.log 2>&1 &&
  cp -r qs qs_first &&
  "$exe" --resume qs >>qs.log 2>&1 ||
  say_fail "quasistatic resume failed"
compare qs_first qs 0 || fail=1

# 6. an exception on one rank only (rank 0 cannot write timeseries.csv, a
#    directory) ends the job with exit 1 instead of leaving rank 1 waiting
mkdir -p lone/timeseries.csv
timeout 120 "$mpiexec" -np 2 "$exe" "${base[@]}" --set "Time/End time=0.003" \
  --output lone "$prm" >lone.log 2>&1
rc=$?
[ $rc = 1 ] || say_fail "an exception on rank 0 only: exit $rc (want 1; 124: hung)"
grep -q "on rank 0 only" lone.log ||
  say_fail "an exception on rank 0 only: not reported as such"

# 7. one run at a time: while a run writes into a directory, a resume of it,
#    a run into it and an --overwrite of it exit 2 and leave it alone
"$exe" "${base[@]}" --set "Time/End time=1" --output busy "$prm" \
  >busy.log 2>&1 &
busy=$!
for i in $(seq 50); do [ -f busy/parameters.prm ] && break; sleep 0.2; done
for attempt in "--resume busy" "--output busy $prm" "--output busy --overwrite $prm"; do
  # shellcheck disable=SC2086
  "$exe" --quiet $attempt >lock.out 2>lock.err
  rc=$?
  [ $rc = 2 ] && grep -q "another livebridge run is using it" lock.err ||
    say_fail "a second run ($attempt) beside a running one: exit $rc, $(cat lock.err)"
done
kill $busy 2>/dev/null
wait $busy 2>/dev/null
[ -f busy/parameters.prm ] || say_fail "the busy run's files were removed"

# 8. a relative Mesh/File, resumed from another working directory: one quad
#    [0, 250] x [-48, 48] um (small_bridge.prm's gap and domain), boundary ids
#    1 bottom, 2 top, 3 outer wall, 4 axis
mkdir -p meshrun
printf '%s\n' '$MeshFormat' '2.2 0 8' '$EndMeshFormat' '$Nodes' 4 \
  '1 0 -48 0' '2 250 -48 0' '3 250 48 0' '4 0 48 0' '$EndNodes' '$Elements' 5 \
  '1 1 2 1 1 1 2' '2 1 2 3 3 2 3' '3 1 2 2 2 3 4' '4 1 2 4 4 4 1' \
  '5 3 2 5 5 1 2 3 4' '$EndElements' >meshrun/slab.msh
(cd meshrun && "$exe" "${base[@]}" --set "Mesh/File=slab.msh" \
  --set "Time/End time=0.002" --output ../relmesh "$src/prm/small_bridge.prm") \
  >relmesh.log 2>&1 || say_fail "the run on a relative Mesh/File failed"
grep -q "set File *= $work/meshrun/slab.msh" relmesh/parameters.prm ||
  say_fail "parameters.prm does not record the mesh's absolute path"
"$exe" --quiet --resume relmesh --set "Time/End time=0.004" >>relmesh.log 2>&1 ||
  { say_fail "the resume from another working directory failed"; tail -3 relmesh.log; }
# a run directory that records the relative path resumes from where it ran
sed -i "s|^\( *set File *= \).*slab.msh|\1slab.msh|" relmesh/parameters.prm
(cd meshrun && "$exe" --quiet --resume ../relmesh --set "Time/End time=0.006") \
  >>relmesh.log 2>&1 ||
  { say_fail "a recorded relative Mesh/File: the resume from its directory failed"; tail -3 relmesh.log; }

# 9. a run killed while Open MPI's ompio holds the named semaphore of a
#    checkpoint file (/dev/shm/sem.OMPIO_mesh_fixed.data, one per file name
#    and machine) leaves it taken, and a later checkpoint that waits for it
#    waits for ever: with such a taken semaphore in place a run and its
#    resume must still finish
made=$(/usr/bin/python3 - /OMPIO_mesh_fixed.data <<'EOF'
import _multiprocessing, sys
try:
    _multiprocessing.SemLock(1, 0, 1, sys.argv[1], False)  # value 0: taken
    print("made")
except FileExistsError:
    print("there")
EOF
)
timeout -s KILL 120 "$exe" "${base[@]}" --set "Time/End time=0.002" \
  --output semrun "$prm" >semrun.log 2>&1 ||
  say_fail "a run beside a taken checkpoint semaphore did not finish (exit $?)"
timeout -s KILL 120 "$exe" --quiet --resume semrun \
  --set "Time/End time=0.004" >>semrun.log 2>&1 ||
  say_fail "its resume beside a taken checkpoint semaphore did not finish"
[ "$made" = made ] && rm -f /dev/shm/sem.OMPIO_mesh_fixed.data

[ $fail = 0 ] && echo "checkpoint test passed"
exit $fail
