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
site=$(cd "$work/prefix" && ls -d lib/python3*/*-packages)
for f in "$work/prefix/bin/pullbounds-query" "$work/prefix/$site"/pullbounds/_core*.so; do
  deps=$(ldd "$f")  # (not piped into grep -q: an early exit would SIGPIPE ldd under pipefail)
  [[ $deps == *"libpullbounds_runtime.so."*" => $work/prefix/"* ]] \
    || { echo "$f does not load the runtime from the prefix:"; echo "$deps" | grep pullbounds; exit 1; }
done
"$work/prefix/bin/pullbounds-query" --version
PYTHONPATH="$work/prefix/$site" /usr/bin/python3 -c \
  "import pullbounds; from pullbounds import read_table; t = pullbounds.Table.open('$table'); print('python', pullbounds.__version__, t.objects(), read_table.Table(pullbounds.shipped_table('acrylic')).objects())"
# A sealed runtime: the installed library exports the public API only (no
# HDF5 codec, digest or option-rule internals; weak std:: instantiations over
# public types are vague linkage, not API), and no internal header is installed.
lib=$(ls "$work"/prefix/lib*/libpullbounds_runtime.so.* 2>/dev/null | head -1)
[[ -n $lib ]] || lib=$(ls "$work"/prefix/lib/*/libpullbounds_runtime.so.* | head -1)
syms=$(nm -DC --defined-only "$lib")
leaked=$(grep -E ' [TtDdBbRr] ' <<<"$syms" | grep -vE ' [TtDdBbRr] (pullbounds::[A-Za-z_0-9]+(::|\(|\[| )|_init|_fini)' || true)
inner=$(grep -E 'pullbounds::(h5|options|detail|sha256)|Sha256' <<<"$syms" || true)
if [[ -n $leaked || -n $inner ]]; then
  echo "libpullbounds_runtime exports more than the public API:"; echo "$leaked"; echo "$inner"; exit 1
fi
for h in box_qp.h detail option_rules.h h5io.h dormand_prince.h; do
  if find "$work/prefix/include" -name "$h" | grep -q .; then echo "internal header $h is installed"; exit 1; fi
done
echo "runtime exports $(grep -c ' T pullbounds::' <<<"$syms") public functions, no internals"
# pkg-config: the same consumer built without CMake, from the relocated .pc.
pc_dir=$(dirname "$(find "$work/prefix" -name pullbounds.pc | head -1)")
[[ -f $pc_dir/pullbounds.pc ]] || { echo "no pullbounds.pc installed"; exit 1; }
flags=$(PKG_CONFIG_PATH="$pc_dir" pkg-config --cflags --libs pullbounds)
[[ $(PKG_CONFIG_PATH="$pc_dir" pkg-config --modversion pullbounds) == "$("$work/prefix/bin/pullbounds-query" --version | cut -d' ' -f2)" ]] \
  || { echo "pullbounds.pc's version differs from the binaries'"; exit 1; }
# shellcheck disable=SC2086  # the flags are words
g++ -std=c++17 "$source/tests/cmake_export/consumer.cpp" -o "$work/consumer_pc" $flags -Wl,-rpath,"$(dirname "$lib")" \
  || { echo "pkg-config flags do not build the consumer: $flags"; exit 1; }
"$work/consumer_pc" "$table" > /dev/null
# While the major version is 0 a minor release may break the API: a project
# asking for the previous minor version is refused.
minor=$(PKG_CONFIG_PATH="$pc_dir" pkg-config --modversion pullbounds | cut -d. -f2)
mkdir -p "$work/old"
printf 'cmake_minimum_required(VERSION 3.20)\nproject(old LANGUAGES CXX)\nfind_package(pullbounds 0.%s REQUIRED)\n' \
  "$((minor - 1))" > "$work/old/CMakeLists.txt"
if cmake -S "$work/old" -B "$work/old/build" -DCMAKE_PREFIX_PATH="$work/prefix" > "$work/old.log" 2>&1; then
  echo "find_package(pullbounds 0.$((minor - 1))) accepted version 0.$minor"; exit 1
fi
echo "pkg-config builds the consumer; find_package of 0.$((minor - 1)) refuses 0.$minor"
