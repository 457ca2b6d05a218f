#!/usr/bin/env bash
# Installs the build tree into a temporary prefix, builds the consumer project
# against it with find_package(pullbounds), and runs it on a table.
set -euo pipefail
build=$1 source=$2 table=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
cmake -S "$source/tests/cmake_export" -B "$work/consumer" -DCMAKE_PREFIX_PATH="$work/prefix" > "$work/configure.log" \
  || { cat "$work/configure.log"; exit 1; }
cmake --build "$work/consumer" > "$work/build.log" || { cat "$work/build.log"; exit 1; }
"$work/consumer/consumer" "$table"
# The installed stage binaries and Python module run from the prefix alone
# (their RPATHs point into it, not into the build tree).
site=$(cd "$work/prefix" && ls -d lib/python3*/site-packages)
for f in "$work/prefix/bin/pullbounds-query" "$work/prefix/$site"/pullbounds*.so; do
  deps=$(ldd "$f")  # (not piped into grep -q: an early exit would SIGPIPE ldd under pipefail)
  [[ $deps == *"libpullbounds_runtime.so."*" => $work/prefix/"* ]] \
    || { echo "$f does not load the runtime from the prefix:"; echo "$deps" | grep pullbounds; exit 1; }
done
"$work/prefix/bin/pullbounds-query" --version
PYTHONPATH="$work/prefix/$site" /usr/bin/python3 -c \
  "import pullbounds, read_table; t = pullbounds.Table.open('$table'); print('python', pullbounds.__version__, t.objects())"
