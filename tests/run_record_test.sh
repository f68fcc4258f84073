#!/usr/bin/env bash
# Every run saves what made it: parameters.prm (rerunnable, same results)
# and run_info.json, before it starts, so that a failed run keeps them too.
# Usage: run_record_test.sh LIVEBRIDGE SOURCE_DIR
set -u
exe=$1
src=$2
# outputs in the build tree (ctest's working directory), kept for a look
work=$PWD/output/run_record_test
rm -rf "$work" && mkdir -p "$work"
cd "$work"
fail=0
ok() { echo "ok   [$1]"; }
bad() { echo "FAIL [$1]: $2"; fail=1; }

# A quick ode run with overrides, then a rerun from its parameters.prm.
"$exe" --output first --set Model/Level=ode \
  --set "Geometry/Aggregate radius=120" --set "Biology/Doubling time=21" \
  --set "Biology/Early phase duration=10" "$src/prm/bridge.prm" \
  >stdout 2>stderr || bad "ode run" "$(cat stderr)"
if [ -s first/parameters.prm ] &&
   grep -Eq '^ *set Aggregate radius *= *120( |$)' first/parameters.prm &&
   grep -Eq '^ *set Doubling time *= *21( |$)' first/parameters.prm; then
  ok "parameters.prm holds the overrides"
else
  bad "parameters.prm holds the overrides" "$(ls first)"
fi
# Its directory must not matter: rerun from elsewhere.
mkdir elsewhere && cp first/parameters.prm elsewhere/
if "$exe" --output second elsewhere/parameters.prm >stdout 2>stderr; then
  ok "rerun from parameters.prm"
else
  bad "rerun from parameters.prm" "$(cat stderr)"
fi
# Same results: timeseries.csv but for its wall_s column, summary.json but
# for wall_s.
without_wall() {
  awk -F, -v OFS=, 'NR == 1 { for (i = 1; i <= NF; ++i) if ($i == "wall_s") w = i }
                    { $w = ""; print }' "$1"
}
if [ -s second/timeseries.csv ] &&
   head -1 first/timeseries.csv | grep -q wall_s &&
   cmp -s <(without_wall first/timeseries.csv) \
          <(without_wall second/timeseries.csv) &&
   cmp -s <(grep -v wall_s first/summary.json) \
          <(grep -v wall_s second/summary.json); then
  ok "the rerun gives the same results"
else
  bad "the rerun gives the same results" \
      "$(diff first/summary.json second/summary.json)"
fi
if cmp -s <(grep -v '^#' first/parameters.prm) \
          <(grep -v '^#' second/parameters.prm); then
  ok "the rerun's parameters.prm is the same"
else
  bad "the rerun's parameters.prm is the same" \
      "$(diff first/parameters.prm second/parameters.prm | head -5)"
fi

# run_info.json: version, the argv as a list, the parameter file (absolute),
# the number of ranks, the start time in ISO 8601 UTC.
check_info() { # DIR RANKS ARGV...
  /usr/bin/python3 - "$@" <<'PY'
import json, os, re, sys
directory, ranks, argv = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
with open(os.path.join(directory, "run_info.json")) as f:
    info = json.load(f)
problems = []
if set(info) != {"version", "command_line", "parameter_file", "ranks",
                 "start_time"}:
    problems.append("keys %s" % sorted(info))
if not re.fullmatch(r"[0-9A-Za-z._+-]+", info.get("version", "")):
    problems.append("version %r" % info.get("version"))
if info.get("command_line") != argv:
    problems.append("command_line %r, expected %r"
                    % (info.get("command_line"), argv))
if info.get("parameter_file") != os.path.abspath(argv[-1]):
    problems.append("parameter_file %r" % info.get("parameter_file"))
if info.get("ranks") != ranks:
    problems.append("ranks %r, expected %d" % (info.get("ranks"), ranks))
if not re.fullmatch(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ",
                    info.get("start_time", "")):
    problems.append("start_time %r" % info.get("start_time"))
print("; ".join(problems))
sys.exit(1 if problems else 0)
PY
}
if msg=$(check_info second 1 "$exe" --output second elsewhere/parameters.prm)
then ok "run_info.json"; else bad "run_info.json" "$msg"; fi

# On two MPI ranks rank 0 writes it once, with ranks = 2.
if command -v mpirun >/dev/null; then
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 \
         OMPI_MCA_rmaps_base_oversubscribe=1
  if mpirun -np 2 "$exe" --output np2 elsewhere/parameters.prm \
       >stdout 2>stderr &&
     msg=$(check_info np2 2 "$exe" --output np2 elsewhere/parameters.prm)
  then ok "run_info.json on 2 ranks"
  else bad "run_info.json on 2 ranks" "$msg $(cat stderr)"; fi
fi

# A run that fails keeps the record: explicit Euler far beyond its step
# limit diverges (exit 1).
"$exe" --quiet --output failed \
  --set "Phase field/Time stepping/Scheme=explicit euler" \
  --set "Phase field/Time stepping/Initial time step=5" \
  --set "Phase field/Time stepping/Minimum time step=5" \
  --set "Phase field/Time stepping/Maximum time step=5" \
  --set "Time/End time=50" --set "Output/Interval=10" \
  "$src/prm/verification/pfhub_bm1b.prm" >stdout 2>stderr
rc=$?
if [ "$rc" -eq 1 ] && [ -s failed/parameters.prm ] &&
   [ -s failed/run_info.json ]; then
  ok "a failed run keeps parameters.prm and run_info.json"
else
  bad "a failed run keeps parameters.prm and run_info.json" \
      "exit $rc, $(ls failed 2>&1), $(cat stderr)"
fi
exit $fail
