#!/usr/bin/env bash
# Writes reference logs with wallfollow-eval --log (several maps; a learned table and the PD
# controller; clean, with range noise, and with dropout read as +inf and as 0), then runs the
# Python tests against them. Usage: python_test.sh BIN_DIR SOURCE_DIR
set -euo pipefail
bin=$(cd "$1" && pwd) src=$(cd "$2" && pwd)
python=/usr/bin/python3
[ -x "$python" ] || python=python3
"$python" -c "import numpy, pytest" 2>/dev/null || { echo "SKIP: python3-numpy or python3-pytest missing"; exit 77; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$bin/wallfollow-train" --preset report --seed 3 --out "$tmp/table" --no-figures --quiet >/dev/null
"$bin/wallfollow-gen" --out "$tmp/courses" --suite gen:18:900000 >/dev/null
"$bin/wallfollow-train" --preset report --robot turtlebot3_burger --seed 3 --out "$tmp/tb" \
  --no-figures --quiet >/dev/null
# The report's robot on its courses; the TurtleBot3's world (too tight for it) below.
# The sanitizer build (WALLFOLLOW_PYTEST_PRELOAD, below) logs the shipped courses only: its pass is
# for the bindings, and each instrumented run is slow.
courses=("$tmp"/courses/*.yaml)
[ -n "${WALLFOLLOW_PYTEST_PRELOAD:-}" ] && courses=()
maps=()
for m in "$src"/maps/*.yaml "${courses[@]}"; do
  [ "$(basename "$m")" = turtlebot3_world.yaml ] || maps+=("$m")
done
mkdir -p "$tmp/logs"
k=0
for noise in "" "--set lidar.noise_stddev=0.02" \
             "--set lidar.dropout=0.05" "--set lidar.dropout=0.05 --set lidar.dropout_value=zero"; do
  for policy in "--qtable $tmp/table/qtable.npy" "--controller pd"; do
    for map in "${maps[@]}"; do
      # shellcheck disable=SC2086
      "$bin/wallfollow-eval" $policy --map "$map" --config "$tmp/table/config.yaml" --seed "$k" \
        $noise --log "$tmp/logs/$k.csv" >/dev/null
      k=$((k + 1))
    done
  done
done
# A policy trained with other bands, range limits and speeds (the TurtleBot3 Burger's).
mkdir -p "$tmp/tb-logs"
for noise in "" "--set lidar.dropout=0.05 --set lidar.dropout_value=zero"; do
  # shellcheck disable=SC2086
  "$bin/wallfollow-eval" --qtable "$tmp/tb/policy.json" --map "$src/maps/turtlebot3_world.yaml" \
    --seed "$k" $noise --log "$tmp/tb-logs/$k.csv" >/dev/null
  k=$((k + 1))
done
echo "reference scans: $(cat "$tmp"/logs/*.csv | grep -vc "^task,")"
# The package beside the built bindings when there are any, else the pure-Python sources.
pkg=$src/python
compgen -G "$bin/python/wallfollow/_core*.so" >/dev/null && pkg=$bin/python
# Gymnasium from PyPI in a throw-away virtual environment, for check_env; without it that test
# is skipped.
if "$python" -m venv --system-site-packages "$tmp/venv" >/dev/null 2>&1 &&
   "$tmp/venv/bin/pip" install -q gymnasium >/dev/null 2>&1; then
  python=$tmp/venv/bin/python
fi
cd "$pkg"
# In the sanitizer build the bindings need the ASan and UBSan runtimes loaded before Python
# (WALLFOLLOW_PYTEST_PRELOAD, set by CMake); any finding aborts the interpreter, failing the test.
preload=()
if [ -n "${WALLFOLLOW_PYTEST_PRELOAD:-}" ]; then
  compgen -G "$pkg/wallfollow/_core*.so" >/dev/null || { echo "FAIL: sanitizer build without the bindings"; exit 1; }
  preload=(env "LD_PRELOAD=$WALLFOLLOW_PYTEST_PRELOAD" WALLFOLLOW_SCAN_STRIDE=4
    "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1"
    "UBSAN_OPTIONS=halt_on_error=1:abort_on_error=1:print_stacktrace=1")
fi
PYTHONPATH=$pkg WALLFOLLOW_LOGS="$tmp/logs" WALLFOLLOW_BIN="$bin" WALLFOLLOW_TB_LOGS="$tmp/tb-logs" \
  WALLFOLLOW_RUN="$tmp/table" WALLFOLLOW_TB_RUN="$tmp/tb" \
  "${preload[@]}" "$python" -m pytest -q -p no:cacheprovider -rs "$src/python/tests"
