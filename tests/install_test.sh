#!/usr/bin/env bash
# Installs the build into a temporary prefix, builds a downstream project against it with
# find_package(wallfollow), and runs an installed program from elsewhere (it must find its maps).
# Usage: install_test.sh BUILD_DIR SOURCE_DIR
set -eu
build=$1 src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" >/dev/null
for f in bin/wallfollow-train include/wallfollow/env.hpp share/wallfollow/maps/largemaze.yaml \
         lib/cmake/wallfollow/wallfollowConfig.cmake; do
  [ -e "$tmp/prefix/$f" ] || { echo "FAIL: $f not installed"; exit 1; }
done
cmake -S "$src/tests/downstream" -B "$tmp/down" -G Ninja -DCMAKE_PREFIX_PATH="$tmp/prefix" >/dev/null
cmake --build "$tmp/down" >/dev/null
out=$("$tmp/down/downstream" "$tmp/prefix/share/wallfollow/maps/largemaze.yaml")
echo "$out" | grep -q "^state [0-9]* reward" || { echo "FAIL: downstream printed: $out"; exit 1; }
cd "$tmp"
"$tmp/prefix/bin/wallfollow-train" --preset report --max-episodes 3 --no-figures --quiet --out run >/dev/null
[ -s run/qtable.npy ] || { echo "FAIL: the installed program did not train on its shipped map"; exit 1; }
echo "PASS: install"
