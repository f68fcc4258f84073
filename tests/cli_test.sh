#!/usr/bin/env bash
# Bad input must give exit code 2, one line naming the parameter, and write
# nothing. Usage: cli_test.sh LIVEBRIDGE SOURCE_DIR
set -u
exe=$1
src=$2
# outputs in the build tree (ctest's working directory), kept for a look
work=$PWD/output/cli_test
rm -rf "$work" && mkdir -p "$work"
cd "$work"
fail=0
good=$src/prm/bridge.prm

# expect_error "description" "pattern in stderr" args...
expect_error() {
  local what=$1 pattern=$2
  shift 2
  rm -rf out
  "$exe" --output out "$@" >stdout 2>stderr
  local rc=$?
  local lines
  lines=$(wc -l <stderr)
  if [ "$rc" -ne 2 ]; then
    echo "FAIL [$what]: exit code $rc, expected 2"; fail=1
  elif ! grep -q -- "$pattern" stderr; then
    echo "FAIL [$what]: message lacks '$pattern': $(cat stderr)"; fail=1
  elif [ "$lines" -ne 1 ]; then
    echo "FAIL [$what]: $lines lines on stderr, expected 1"; fail=1
  elif [ -e out ]; then
    echo "FAIL [$what]: output directory was created"; fail=1
  else
    echo "ok   [$what]: $(cat stderr)"
  fi
}

printf 'subsection Geometry\n  set Aggregate radius = 100\n  set Bogus entry = 3\nend\n' >unknown.prm
printf 'subsection Geometry\n  set Aggregate radius = abc\nend\n' >unparsable.prm
printf 'subsection Geometry\n  set Compression ratio = 1.5\nend\n' >range.prm
printf 'subsection Nonsense\n  set X = 1\nend\n' >section.prm
printf 'subsection Geometry\n  set Aggregate radius = 100\n  set Plate gap = 250\nend\n' >gap.prm

expect_error "missing file" "no_such.prm" no_such.prm
expect_error "unknown parameter" "Bogus entry" unknown.prm
expect_error "unparsable value" "Aggregate radius" unparsable.prm
expect_error "out of range" "Compression ratio" range.prm
expect_error "unknown section" "Nonsense" section.prm
expect_error "gap above 2 R0" "Plate gap" gap.prm
expect_error "--set unknown" "No entry with name" --set "Geometry/Nope=1" "$good"
expect_error "--set out of range" "Contact angle" --set "Mechanics/Contact angle=200" "$good"
expect_error "--set unparsable" "Doubling time" --set "Biology/Doubling time=fast" "$good"
expect_error "--set bad form" "Section/Name=value" --set "Aggregate radius" "$good"
expect_error "unknown option" "--frobnicate" --frobnicate "$good"
expect_error "no file" "no parameter file" 
expect_error "--resume with --output" "takes no --output" --resume "$work"
# A physics parameter that the level cannot honour, set to a value other than
# its default (include/livebridge/level_check.h).
expect_error "angle at ode" "Contact angle = 60: not available at Model/Level = ode" \
  --set Model/Level=ode --set "Mechanics/Contact angle=60" "$good"
expect_error "Korteweg with double well" "Korteweg mobility = true: not available at Model/Level = phasefield" \
  --set "Phase field/Free energy=double well" "$good"
expect_error "double well at ode" "Free energy = double well: not available at Model/Level = ode" \
  --set Model/Level=ode --set "Phase field/Free energy=double well" \
  --set "Phase field/Korteweg mobility=false" "$good"
expect_error "planar bridge at quasistatic" "Coordinates = cartesian: not available at Model/Level = quasistatic" \
  --set Model/Level=quasistatic --set Geometry/Coordinates=cartesian "$good"
expect_error "contact-line friction at quasistatic" "Contact line mobility = 0.5: not available at Model/Level = quasistatic" \
  --set Model/Level=quasistatic --set "Mechanics/Contact line mobility=0.5" "$good"
expect_error "sessile cap at quasistatic" "Shape = sessile cap: not available at Model/Level = quasistatic" \
  --set Model/Level=quasistatic "$src/prm/single_plate_spreading.prm"
expect_error "angle with double well" "Contact angle = 60: not available at Model/Level = phasefield" \
  --set "Mechanics/Contact angle=60" "$src/prm/verification/pfhub_bm1b.prm"
expect_error "bdf2 with moving plates" "Scheme = bdf2" \
  --set "Phase field/Time stepping/Scheme=bdf2" "$src/prm/forced_rupture.prm"
expect_error "minimum above maximum step" "Minimum time step = 2: must not exceed Maximum time step" \
  --set "Phase field/Time stepping/Minimum time step=2" --set "Phase field/Time stepping/Maximum time step=1" "$src/prm/verification/static_bridge.prm"
expect_error "explicit euler with moving plates" "Scheme = explicit euler" \
  --set "Phase field/Time stepping/Scheme=explicit euler" "$src/prm/forced_rupture.prm"
expect_error "stabilised linear with the obstacle" "Scheme = stabilised linear: not with Free energy = tissue obstacle" \
  --set "Phase field/Time stepping/Scheme=stabilised linear" "$src/prm/verification/static_bridge.prm"
expect_error "far-medium well with amg" "Medium obstacle regularisation = 1e-05: needs Phase field/Linear solver = direct or mumps" \
  --set "Phase field/Linear solver=amg" "$src/prm/verification/static_bridge.prm"
expect_error "far-medium well out of range" "Medium obstacle regularisation = 1e-09: must be 0 (off) or in 1e-8-0.1" \
  --set "Phase field/Medium obstacle regularisation=1e-9" "$src/prm/verification/static_bridge.prm"
expect_error "nested iteration without a steady state" "Coarse levels first = 1: needs a steady-state run" \
  --set "Mesh/Coarse levels first=1" "$src/prm/small_bridge.prm"
expect_error "nested iteration with outputs inside a step" "Coarse levels first = 2: needs Output/Interval >= Phase field/Time stepping/Maximum time step" \
  --set "Output/Interval=100" "$src/prm/verification/static_bridge.prm"
expect_error "nested iteration on a fixed mesh" "Coarse levels first = 1: needs an adaptive mesh" \
  --set "Mesh/Coarse levels first=1" --set "Mesh/Refinement interval=0" "$src/prm/verification/static_bridge.prm"
expect_error "ida with the obstacle" "Scheme = ida: SUNDIALS IDA integrates a fixed mesh of a closed system with a smooth free energy: not with Free energy = tissue obstacle" \
  --set "Phase field/Time stepping/Scheme=ida" "$src/prm/verification/static_bridge.prm"
expect_error "ida with mesh adaptation" "Scheme = ida: SUNDIALS IDA integrates a fixed mesh of a closed system with a smooth free energy: set Mesh/Refinement interval = 0" \
  --set "Phase field/Time stepping/Scheme=ida" "$src/prm/verification/pfhub_bm1b_reference.prm"
expect_error "ida with growth" "Scheme = ida" \
  --set "Phase field/Time stepping/Scheme=ida" "$src/prm/small_bridge.prm"

# And good input works and writes the contract's files.
rm -rf out
if "$exe" --output out --set "Model/Level=ode" "$good" >stdout 2>stderr &&
   [ -s out/timeseries.csv ] && [ -s out/summary.json ] &&
   grep -q '"status": "completed"' out/summary.json &&
   grep -q '"failure_reason": null' out/summary.json; then
  echo "ok   [good input runs]"
else
  echo "FAIL [good input runs]: $(cat stderr)"; fail=1
fi
# The bridge scenes, which set parameters of the phase-field level, run at
# the reduced levels too; pulled apart at the quasi-static level, the bridge
# tears and the summary gives the gap at tearing (last run).
for run in bridge:quasistatic small_bridge:quasistatic forced_rupture:ode \
           forced_rupture:quasistatic; do
  prm=${run%%:*} level=${run##*:}
  rm -rf out
  if ! "$exe" --output out --set "Model/Level=$level" "$src/prm/$prm.prm" \
       >stdout 2>stderr; then
    echo "FAIL [$prm.prm at $level]: $(cat stderr)"; fail=1
  fi
done
if grep -q '"ruptured": true' out/summary.json &&
   grep -Eq '"gap_at_tearing_over_b": 1\.[0-9]+' out/summary.json; then
  echo "ok   [forced_rupture.prm tears at quasistatic]: $(grep gap_at out/summary.json)"
else
  echo "FAIL [forced_rupture.prm tears at quasistatic]: $(cat out/summary.json)"; fail=1
fi
# A run that fails (Newton cannot converge in one iteration and the step may
# not shrink) exits 1 with one line saying why and keeps what it had: the
# initial output, timeseries.csv, summary.json and the reason in
# solver_statistics.json.
rm -rf out
"$exe" --output out \
  --set "Phase field/Time stepping/Maximum Newton iterations=1" \
  --set "Phase field/Time stepping/Minimum time step=1e-3" \
  --set "Phase field/Time stepping/Initial time step=1e-3" \
  "$src/prm/verification/static_bridge.prm" >stdout 2>stderr
rc=$?
if [ "$rc" -eq 1 ] && grep -q "Newton failed" stderr &&
   [ "$(wc -l <stderr)" -eq 1 ] && [ -s out/timeseries.csv ] &&
   [ -s out/summary.json ] && [ -s out/solution_0000.pvtu ] &&
   grep -q '"failure"' out/solver_statistics.json &&
   grep -q '"status": "failed"' out/summary.json &&
   grep -q '"failure_reason": ".*Newton failed' out/summary.json; then
  echo "ok   [failed run keeps its outputs]: $(cat stderr)"
else
  echo "FAIL [failed run keeps its outputs]: exit $rc, $(cat stderr)"; fail=1
fi

# A nested iteration cut short by End time ends on a coarse interface
# level: exit 1 and the reason, not a completed run.
rm -rf out
"$exe" --output out --set "Time/End time=1" \
  "$src/prm/verification/static_bridge.prm" >stdout 2>stderr
rc=$?
if [ "$rc" -eq 1 ] && grep -q "End time reached on the interface level 3 of 5" stderr &&
   grep -q '"status": "failed"' out/summary.json; then
  echo "ok   [nested iteration cut short]: $(cat stderr)"
else
  echo "FAIL [nested iteration cut short]: exit $rc, $(cat stderr)"; fail=1
fi

# Input that used to crash, hang or write: each a one-line error, exit 2,
# nothing written.
printf 'include self.prm\n' >self.prm
printf 'include b.prm\n' >a.prm
printf 'subsection Geometry\n  set Aggregate radius = 100\nend\ninclude a.prm\n' >b.prm
expect_error "file that includes itself" "include cycle: self.prm -> self.prm" self.prm
expect_error "files that include each other" "include cycle: a.prm -> b.prm -> a.prm" a.prm
printf 'include nowhere.prm\n' >dangling.prm
expect_error "include of a missing file" "dangling.prm: include nowhere.prm: cannot open" dangling.prm
expect_error "'#' in a --set value" "a value cannot contain '#'" \
  --set "Output/Directory=run#1" "$good"
expect_error "--set error names the --set" "^livebridge: error: --set 'Mesh/File=/nope.msh': parameter Mesh/File = /nope.msh: no such file" \
  --set "Mesh/File=/nope.msh" "$src/prm/small_bridge.prm"
mkdir -p a_directory
expect_error "directory as Mesh/File" "Mesh/File = a_directory: not a file" \
  --set "Mesh/File=a_directory" "$src/prm/small_bridge.prm"
printf '$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n4\n1 0 -50 0\n' >broken.msh
expect_error "malformed .msh" "Mesh/File = broken.msh: not a readable gmsh mesh" \
  --set "Mesh/File=broken.msh" "$src/prm/small_bridge.prm"
printf '$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n4\n1 0 -50 0\n2 300 -50 0\n3 300 50 0\n4 0 50 0\n$EndNodes\n$Elements\n1\n1 3 2 0 1 1 2 3 4\n$EndElements\n' >gap100.msh
expect_error "mesh whose plates are not the scene's" "Mesh/File = gap100.msh: its plates are at z = -50 and 50" \
  --set "Mesh/File=gap100.msh" "$src/prm/small_bridge.prm"
expect_error "mobility 0 with the double well" "Mobility = 0: must be > 0" \
  --set "Phase field/Mobility=0" "$src/prm/verification/pfhub_bm1b.prm"
expect_error "c_beta below c_alpha" "c_beta" \
  --set "Phase field/c_beta=0.2" "$src/prm/verification/pfhub_bm1b.prm"
expect_error "domain narrower than the aggregate" "Domain radius = 50: must exceed the initial bridge radius" \
  --set "Geometry/Domain radius=50" "$src/prm/small_bridge.prm"
expect_error "3D without a mid-plane" "Mesh/Min level = 0: leaves no mesh plane across the whole cylinder at z = 0" \
  --set "Geometry/Dimension=3" --set "Mesh/Min level=0" "$src/prm/small_bridge.prm"
expect_error "interface wider than the bridge" "Interface width = 40: must be below a quarter of the plate gap" \
  --set "Phase field/Interface width=40" "$src/prm/small_bridge.prm"
expect_error "plate gap of 1e-300" "Plate gap = 1e-300: must be 0" \
  --set Model/Level=ode --set "Geometry/Plate gap=1e-300" "$good"
expect_error "a million outputs" "Output/Interval = 1e-06: .* outputs, more than" \
  --set "Output/Interval=1e-6" "$good"
expect_error "Max level 20" "Mesh/Max level = 20: about .* cells" \
  --set "Mesh/Max level=20" "$good"
expect_error "3D Min level 8" "Mesh/Min level = 8: about .* cells" \
  --set "Mesh/Min level=8" "$src/prm/verification/bridge_3d.prm"

# An output directory that holds a run is refused; --overwrite replaces that
# run's files and nothing else.
rm -rf out
"$exe" --output out --set Model/Level=ode "$good" >stdout 2>stderr
touch out/stale_0001.vtu out/notes.txt
"$exe" --output out --set Model/Level=ode "$good" >stdout 2>stderr
rc=$?
if [ "$rc" -eq 2 ] && grep -q "out: holds another run" stderr &&
   [ "$(wc -l <stderr)" -eq 1 ] && [ -e out/stale_0001.vtu ]; then
  echo "ok   [reused output directory refused]: $(cat stderr)"
else
  echo "FAIL [reused output directory refused]: exit $rc, $(cat stderr)"; fail=1
fi
if "$exe" --output out --overwrite --set Model/Level=ode "$good" >stdout 2>stderr &&
   [ ! -e out/stale_0001.vtu ] && [ -e out/notes.txt ] && [ -s out/summary.json ]; then
  echo "ok   [--overwrite replaces the run, keeps other files]"
else
  echo "FAIL [--overwrite replaces the run, keeps other files]: $(cat stderr)"; fail=1
fi

# A long series: one row per output, appended (2e5 rows).
rm -rf out
if "$exe" --output out --set Model/Level=ode --set "Time/End time=1e5" \
     --set "Output/Interval=0.5" "$good" >stdout 2>stderr &&
   [ "$(wc -l <out/timeseries.csv)" -eq 200002 ] &&
   [ "$(tail -c 1 out/timeseries.csv | od -An -c | tr -d ' ')" = '\n' ]; then
  echo "ok   [2e5 rows of timeseries.csv]"
else
  echo "FAIL [2e5 rows of timeseries.csv]: $(wc -l <out/timeseries.csv) lines, $(cat stderr)"; fail=1
fi

# SIGTERM and SIGINT stop a run between steps: the outputs are written,
# summary.json says "interrupted", the exit code is 128 + the signal. A run
# that lasts more than 5 s prints progress lines between its outputs, unless
# --quiet. The static bridge at eps = 1 µm runs for well over a minute; the
# signal is sent once the run is under way (TERM: after its first progress
# line, INT: after 3 s), so the test does not depend on the machine's speed.
for sig in TERM INT; do
  rm -rf out
  "$exe" --output out $([ $sig = INT ] && echo --quiet) \
    --set "Phase field/Interface width=1" \
    "$src/prm/verification/static_bridge.prm" >stdout 2>stderr &
  pid=$!
  if [ $sig = TERM ]; then
    for _ in $(seq 600); do
      grep -q "^progress: t = " stdout && break
      kill -0 $pid 2>/dev/null || break
      sleep 0.1
    done
  else
    sleep 3
  fi
  running=$(kill -0 $pid 2>/dev/null && echo yes || echo no)
  kill -s $sig $pid 2>/dev/null
  wait $pid
  rc=$?
  want=$([ $sig = TERM ] && echo 143 || echo 130)
  progress=$(grep -c "^progress: t = " stdout)
  if [ $sig = TERM ]; then progress_ok=$([ "$progress" -ge 1 ] && echo yes)
  else progress_ok=$([ "$progress" -eq 0 ] && echo yes); fi
  if [ "$running" = yes ] && [ "$rc" -eq "$want" ] &&
     grep -q "interrupted by SIG$sig at t = " stderr &&
     [ "$(wc -l <stderr)" -eq 1 ] &&
     grep -q '"status": "interrupted"' out/summary.json &&
     grep -q "\"failure_reason\": \"interrupted by SIG$sig" out/summary.json &&
     [ -s out/solver_statistics.json ] && [ "$progress_ok" = yes ]; then
    echo "ok   [SIG$sig: outputs written, exit $rc, $progress progress lines]: $(cat stderr)"
  else
    echo "FAIL [SIG$sig]: still running when signalled: $running, exit $rc (want $want), $progress progress lines, $(cat stderr)"; fail=1
  fi
done

"$exe" --print-parameters | grep -q "Aggregate radius" || { echo "FAIL [--print-parameters]"; fail=1; }
"$exe" --version | grep -q "livebridge" || { echo "FAIL [--version]"; fail=1; }
"$exe" --help | grep -q "usage" || { echo "FAIL [--help]"; fail=1; }
exit $fail
