#!/usr/bin/env bash
# pip install . at the repository root into a throw-away virtual environment, made by pyenv's
# newest Python when the machine has pyenv (else Debian's python3), then the Python tests against
# the installed package, run from outside the checkout. Build requirements and gymnasium come from
# PyPI; pip's cache is off and the CMake build folder is <BUILD_DIR>/pip-build-<version>, so
# nothing is cached outside the build folder. Exit 77 (skipped) when pip cannot reach its index.
# Usage: pip_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$(cd "$1" && pwd) src=$(cd "$2" && pwd)
python=/usr/bin/python3
pyenv_root=${PYENV_ROOT:-$HOME/.pyenv}
for p in $(ls -d "$pyenv_root"/versions/3.* 2>/dev/null | sort -V); do
  "$p/bin/python3" -c 'import sys, venv; sys.exit(sys.version_info < (3, 8))' 2>/dev/null &&
    python=$p/bin/python3
done
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$python" -m venv "$tmp/venv" || { echo "FAIL: $python -m venv"; exit 1; }
pip=("$tmp/venv/bin/python" -m pip --no-cache-dir --disable-pip-version-check)
if ! "${pip[@]}" download -q --no-deps -d "$tmp/probe" scikit-build-core >/dev/null 2>&1; then
  echo "SKIP: pip cannot reach its package index"
  exit 77
fi
version=$("$tmp/venv/bin/python" -c 'import sys; print("%d.%d" % sys.version_info[:2])')
echo "python $version: $python"
# The compiler and launcher of the build this test runs in: with ccache (scripts/deps.sh) the
# libraries' objects, compiled with the same flags, come from its cache.
cmake_defines=()
for var in CMAKE_CXX_COMPILER CMAKE_CXX_COMPILER_LAUNCHER; do
  value=$(sed -n "s/^$var:[A-Z]*=//p" "$build/CMakeCache.txt" 2>/dev/null)
  [ -n "$value" ] && cmake_defines+=("--config-settings=cmake.define.$var=$value")
done
start=$SECONDS
"${pip[@]}" install -q --config-settings=build-dir="$build/pip-build-$version" \
  "${cmake_defines[@]}" "$src[test]" ||
  { echo "FAIL: pip install $src"; exit 1; }
echo "pip install: $((SECONDS - start)) s"
cd "$tmp"
WALLFOLLOW_INSTALLED=1 "$tmp/venv/bin/python" -m pytest -q -p no:cacheprovider -rs \
  "$src/python/tests"
