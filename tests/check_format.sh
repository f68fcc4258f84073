#!/usr/bin/env bash
# Every C++ source and header is formatted as .clang-format says.
# Usage: check_format.sh CLANG_FORMAT SOURCE_DIR
set -u
clang_format=$1
cd "$2" || exit 1
bad=0
while IFS= read -r f; do
  if ! "$clang_format" --dry-run -Werror "$f" >/dev/null 2>&1; then
    echo "not clang-formatted: $f (run: clang-format -i $f)"
    bad=1
  fi
done < <(find src include tests -name '*.cc' -o -name '*.h' | sort)
[ $bad -eq 0 ] && echo "ok   all sources clang-formatted"
exit $bad
