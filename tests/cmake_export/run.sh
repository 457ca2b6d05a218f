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
