#!/usr/bin/env bash
# Command-line smoke tests. Usage: cli_test.sh CASE BIN_DIR SOURCE_DIR
set -u
case_name=$1 bin=$2 src=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
train="$bin/wallfollow-train" eval="$bin/wallfollow-eval"

fail() { echo "FAIL: $*"; exit 1; }
# expect_exit CODE CMD...: runs CMD, captures stderr in $tmp/err, checks the exit code.
expect_exit() {
  local want=$1; shift
  "$@" >"$tmp/out" 2>"$tmp/err"
  local got=$?
  [ "$got" -eq "$want" ] || fail "exit $got (wanted $want) from: $* -- $(cat "$tmp/err")"
}
# The error must be exactly one line naming the program.
one_line_error() {
  [ "$(wc -l <"$tmp/err")" -eq 1 ] || fail "expected one error line, got: $(cat "$tmp/err")"
  grep -q "$1" "$tmp/err" || fail "error does not mention '$1': $(cat "$tmp/err")"
}

case $case_name in
  help)
    expect_exit 0 "$train" --help; grep -q -- "--max-episodes" "$tmp/out" || fail "train help"
    expect_exit 0 "$eval" --help; grep -q -- "--qtable" "$tmp/out" || fail "eval help"
    expect_exit 0 "$train" --list-keys; grep -q "train.alpha" "$tmp/out" || fail "list keys" ;;
  version)
    expect_exit 0 "$train" --version; grep -q "wallfollow-train [0-9]" "$tmp/out" || fail "version"
    expect_exit 0 "$eval" --version ;;
  train_and_eval)
    expect_exit 0 "$train" --map "$src/maps/largemaze.yaml" --seed 2 --out "$tmp/run" --quiet
    for f in qtable.csv qtable.npy episodes.csv summary.json config.yaml; do
      [ -s "$tmp/run/$f" ] || fail "missing $f"
    done
    [ "$(wc -l <"$tmp/run/qtable.csv")" -eq 82 ] || fail "qtable.csv rows"
    grep -q '"converged": true' "$tmp/run/summary.json" || fail "did not converge"
    # The run repeats from its own folder, bit for bit.
    expect_exit 0 "$train" --map "$src/maps/largemaze.yaml" --config "$tmp/run/config.yaml" \
      --out "$tmp/again" --quiet
    cmp -s "$tmp/run/qtable.npy" "$tmp/again/qtable.npy" || fail "rerun from config.yaml differs"
    cmp -s "$tmp/run/episodes.csv" "$tmp/again/episodes.csv" || fail "episodes differ"
    expect_exit 0 "$eval" --qtable "$tmp/run/qtable.npy" --map "$src/maps/straight.yaml" --json "$tmp/e.json"
    grep -q '"total": 1' "$tmp/e.json" || fail "eval json"
    grep -q "straight" "$tmp/out" || fail "eval table" ;;
  bad_flag)
    expect_exit 2 "$train" --frobnicate; one_line_error "frobnicate"
    expect_exit 2 "$eval" --qtable; one_line_error "wallfollow-eval"
    expect_exit 2 "$train" stray-argument; one_line_error "unexpected argument" ;;
  bad_seed)
    expect_exit 2 "$train" --seed -4 --out "$tmp/x"; one_line_error "seed"
    expect_exit 2 "$train" --max-episodes lots --out "$tmp/x"; one_line_error "max-episodes"
    [ ! -e "$tmp/x" ] || fail "output folder created on bad input" ;;
  unknown_set_key)
    expect_exit 2 "$train" --set train.alfa=1 --out "$tmp/x"; one_line_error "unknown key 'train.alfa'"
    expect_exit 2 "$train" --set lidar.range_max=nan --out "$tmp/x"; one_line_error "finite number"
    expect_exit 2 "$train" --set train.gamma=-0.5 --out "$tmp/x"; one_line_error "train.gamma" ;;
  malformed_map)
    printf 'walls:\n  - points: [[0, 0], [1, 1]\n' >"$tmp/bad.yaml"
    expect_exit 2 "$train" --map "$tmp/bad.yaml" --out "$tmp/x"; one_line_error "bad.yaml:"
    expect_exit 2 "$train" --map "$tmp/none.yaml" --out "$tmp/x"; one_line_error "none.yaml" ;;
  start_in_wall)
    printf 'walls:\n  - points: [[0, 0], [4, 0]]\nstarts:\n  - [1, 0, 0]\n' >"$tmp/m.yaml"
    expect_exit 2 "$train" --map "$tmp/m.yaml" --out "$tmp/x"; one_line_error "m.yaml:4: starts\[0\]"
    expect_exit 2 "$eval" --qtable "$tmp/q.csv" --map "$src/maps/straight.yaml" --start 1,0,0 --goal 5,0,1
    one_line_error "" ;;
  bad_qtable)
    printf 'state,a,b\nx,1,2\n' >"$tmp/q.csv"
    expect_exit 2 "$eval" --qtable "$tmp/q.csv" --map "$src/maps/straight.yaml"; one_line_error "q.csv:1"
    printf 'garbage' >"$tmp/q.npy"
    expect_exit 2 "$eval" --qtable "$tmp/q.npy" --map "$src/maps/straight.yaml"; one_line_error "q.npy" ;;
  no_partial_output)
    # Bad input after the folder exists must leave no files (and no temporaries) behind.
    mkdir -p "$tmp/out1"
    printf 'train:\n  alpha: 0.3\n  beta: big\n' >"$tmp/c.yaml"
    expect_exit 2 "$train" --config "$tmp/c.yaml" --out "$tmp/out1"; one_line_error "c.yaml:3"
    [ -z "$(ls -A "$tmp/out1")" ] || fail "files left in the output folder: $(ls -A "$tmp/out1")"
    expect_exit 0 "$train" --max-episodes 3 --out "$tmp/out1" --quiet
    [ -z "$(ls "$tmp/out1" | grep tmp)" ] || fail "temporary files left" ;;
  ros_map)
    { printf 'P2\n20 20\n255\n'; for y in $(seq 0 19); do for x in $(seq 0 19); do
        if [ "$x" -lt 1 ] || [ "$y" -lt 1 ] || [ "$x" -gt 18 ] || [ "$y" -gt 18 ]; then printf '0 '; else printf '254 '; fi
      done; echo; done; } >"$tmp/room.pgm"
    printf 'image: room.pgm\nresolution: 0.25\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n' >"$tmp/room.yaml"
    expect_exit 0 "$train" --map "$tmp/room.yaml" --spawn random --max-episodes 5 --out "$tmp/r" --quiet
    expect_exit 0 "$eval" --qtable "$tmp/r/qtable.csv" --map "$tmp/room.yaml" --start 2.5,1.0,0 --goal 4,4,0.5 --time-limit 5
    grep -q "custom" "$tmp/out" || fail "eval on a ROS map" ;;
  eval_custom_task)
    expect_exit 0 "$train" --max-episodes 2 --out "$tmp/r" --quiet
    expect_exit 0 "$eval" --qtable "$tmp/r/qtable.csv" --map "$src/maps/straight.yaml" \
      --start 0,0.75,0 --goal 3,0.75,0.4 --time-limit 10 --json "$tmp/e.json"
    grep -q '"name": "custom"' "$tmp/e.json" || fail "custom task json"
    expect_exit 2 "$eval" --qtable "$tmp/r/qtable.csv" --map "$src/maps/straight.yaml" --task nope
    one_line_error "one of the map's tasks: straight" ;;
  *) fail "unknown case $case_name" ;;
esac
echo "PASS: $case_name"
