#!/usr/bin/env bash
# docs/parameters.md must be what scripts/update-parameter-docs generates from
# the current livebridge. Usage: check_parameter_docs.sh LIVEBRIDGE SOURCE_DIR
set -u
if [ $# -ne 2 ]; then
  echo "usage: check_parameter_docs.sh LIVEBRIDGE SOURCE_DIR" >&2
  exit 2
fi
exe=$1
src=$2
doc=$src/docs/parameters.md
# outputs in the build tree (ctest's working directory), kept for a look
work=$PWD/output/check_parameter_docs
rm -rf "$work" && mkdir -p "$work"

if ! bash "$src/scripts/update-parameter-docs" --output "$work/parameters.md" \
       "$exe" >/dev/null; then
  echo "FAIL: scripts/update-parameter-docs could not generate the documentation"
  exit 1
fi
if [ ! -f "$doc" ]; then
  echo "FAIL: $doc is missing: run 'bash scripts/update-parameter-docs'"
  exit 1
fi
if ! diff -u "$doc" "$work/parameters.md" >"$work/diff"; then
  echo "FAIL: docs/parameters.md is out of date with 'livebridge --print-parameters':"
  echo "      run 'bash scripts/update-parameter-docs' and commit the result. Difference:"
  cat "$work/diff"
  exit 1
fi
echo "ok   docs/parameters.md matches livebridge --print-parameters"
exit 0
