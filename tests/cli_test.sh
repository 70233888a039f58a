#!/usr/bin/env bash
# Command-line smoke tests. Usage: cli_test.sh CASE BIN_DIR SOURCE_DIR
set -u
case_name=$1 bin=$2 src=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
eval="$bin/wallfollow-eval" gen="$bin/wallfollow-gen"
# Most cases test mechanics, so they train the report's fast recipe; default_recipe trains the default.
train_default="$bin/wallfollow-train" train="$tmp/train-report"
printf '#!/bin/sh\nexec "%s" --preset report "$@"\n' "$train_default" >"$train"
chmod +x "$train"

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
  [ -n "$1" ] || fail "one_line_error needs the text the error must contain"
  [ "$(wc -l <"$tmp/err")" -eq 1 ] || fail "expected one error line, got: $(cat "$tmp/err")"
  grep -q -- "$1" "$tmp/err" || fail "error does not mention '$1': $(cat "$tmp/err")"
}

# Strips wall-clock fields, which legitimately differ between runs of the same sweep.
no_clock_csv() { awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "wall_time_s") skip = i }
  { out = ""; for (i = 1; i <= NF; i++) if (i != skip) out = out (out == "" ? "" : ",") $i; print out }' "$1"; }
no_clock_json() { grep -v -E '"(wall_time_s|steps_per_s|run_time_s|mean_run_time_s|threads)"' "$1"; }
same_sweep() {
  cmp -s <(no_clock_csv "$1/runs.csv") <(no_clock_csv "$2/runs.csv") || fail "runs.csv differ: $(diff <(no_clock_csv "$1/runs.csv") <(no_clock_csv "$2/runs.csv") | head -5)"
  cmp -s "$1/curve.csv" "$2/curve.csv" || fail "curve.csv differ"
  cmp -s <(no_clock_json "$1/sweep.json") <(no_clock_json "$2/sweep.json") || fail "sweep.json differ: $(diff <(no_clock_json "$1/sweep.json") <(no_clock_json "$2/sweep.json") | head -5)"
}

case $case_name in
  help)
    expect_exit 0 "$train" --help; grep -q -- "--max-episodes" "$tmp/out" || fail "train help"
    expect_exit 0 "$eval" --help; grep -q -- "--qtable" "$tmp/out" || fail "eval help"
    expect_exit 0 "$train" --list-keys; grep -q "train.alpha" "$tmp/out" || fail "list keys" ;;
  resume_after_kill)
    # A sweep killed (SIGKILL) at several moments, resumed each time, ends as an uninterrupted one.
    expect_exit 0 "$train" --runs 40 --threads 2 --out "$tmp/whole" --quiet --no-figures
    for delay in 0.3 0.8 1.3; do
      "$train" --runs 40 --threads 2 --out "$tmp/k$delay" --quiet --no-figures >/dev/null 2>&1 &
      pid=$!
      sleep "$delay"
      kill -KILL "$pid" 2>/dev/null
      wait "$pid" 2>/dev/null
      expect_exit 0 "$train" --runs 40 --threads 2 --resume "$tmp/k$delay" --quiet --no-figures
      same_sweep "$tmp/whole" "$tmp/k$delay"
    done
    # Without --resume a folder holding a sweep is refused; with other settings resuming is refused.
    expect_exit 2 "$train" --runs 40 --out "$tmp/whole" --quiet; one_line_error "--resume"
    expect_exit 2 "$train" --runs 40 --set train.alpha=0.3 --resume "$tmp/whole" --quiet
    one_line_error "train.alpha" ;;
  output_folders)
    # An output that cannot be written is exit 1 (a failure), not 2 (bad input), in one line.
    printf 'x' >"$tmp/file"
    expect_exit 1 "$train" --max-episodes 2 --out "$tmp/file/sub" --quiet; one_line_error "cannot write"
    expect_exit 0 "$train" --max-episodes 2 --out "$tmp/q" --quiet --no-figures
    expect_exit 1 "$eval" --qtable "$tmp/q/qtable.npy" --map "$src/maps/straight.yaml" --json "$tmp/e.json" --out "$tmp/file/x"
    [ ! -e "$tmp/e.json" ] || fail "--json written although --out failed"
    [ -z "$(find "$tmp/q" -name '.staging-*')" ] || fail "staging folder left behind"
    # Two writers of one folder: the second fails at once.
    "$train" --runs 2000 --threads 1 --out "$tmp/busy" --quiet --no-figures >/dev/null 2>&1 &
    pid=$!
    sleep 0.5
    expect_exit 2 "$train" --runs 3 --out "$tmp/busy" --quiet; one_line_error "holds its lock"
    kill -INT "$pid"; wait "$pid"
    # A run without --eval into an old folder removes the old eval.json.
    expect_exit 0 "$train" --max-episodes 3 --eval --out "$tmp/old" --quiet --no-figures
    [ -f "$tmp/old/eval.json" ] || fail "no eval.json"
    expect_exit 0 "$train" --max-episodes 3 --out "$tmp/old" --quiet --no-figures
    [ ! -e "$tmp/old/eval.json" ] || fail "stale eval.json kept"
    # Shards of different sweeps do not merge.
    expect_exit 0 "$train" --runs 2 --shard 0/2 --out "$tmp/s0" --quiet --no-figures
    expect_exit 0 "$train" --runs 2 --shard 1/2 --set train.gamma=0.8 --out "$tmp/s1" --quiet --no-figures
    expect_exit 2 "$train" --merge --out "$tmp/m" "$tmp/s0" "$tmp/s1"; one_line_error "gamma" ;;
  hostile_paths)
    # Bad paths are bad input (exit 2) in one line, never "internal error".
    ln -s loop "$tmp/loop"
    expect_exit 2 "$eval" --controller pd --map "$tmp/loop"; one_line_error "symbolic links"
    long=$tmp/$(printf 'a%.0s' $(seq 5000))
    expect_exit 2 "$train" --max-episodes 2 --out "$long" --quiet; one_line_error "5[0-9]* characters"
    grep -q "internal error" "$tmp/err" && fail "internal error for a long path"
    if [ "$(id -u)" -ne 0 ]; then  # root reads and writes everything
      mkdir "$tmp/locked" && chmod 000 "$tmp/locked"
      expect_exit 2 "$train" --max-episodes 2 --out "$tmp/locked/x" --quiet; one_line_error "Permission denied"
      chmod 700 "$tmp/locked"
    fi
    # --json onto a device writes into it; onto a symlink replaces the target, keeps the link.
    expect_exit 0 "$eval" --controller pd --map "$src/maps/straight.yaml" --json /dev/null
    [ -c /dev/null ] || fail "/dev/null replaced"
    echo old >"$tmp/target.json" && ln -s target.json "$tmp/link.json"
    expect_exit 0 "$eval" --controller pd --map "$src/maps/straight.yaml" --json "$tmp/link.json"
    [ -L "$tmp/link.json" ] || fail "symlink replaced by a file"
    grep -q '"passed"' "$tmp/target.json" || fail "symlink target not written"
    # An output onto an input (the table, the map) is refused before anything is written.
    expect_exit 0 "$train" --max-episodes 2 --out "$tmp/q" --quiet --no-figures
    expect_exit 2 "$eval" --qtable "$tmp/q/qtable.npy" --map "$src/maps/straight.yaml" --json "$tmp/q/./qtable.npy"
    one_line_error "--json: a file other than the input"
    cmp -s <(head -c 6 "$tmp/q/qtable.npy") <(printf '\223NUMPY') || fail "the table was overwritten"
    cp "$src/maps/straight.yaml" "$tmp/m.yaml"
    expect_exit 2 "$bin/wallfollow-map" "$tmp/m.yaml" --out "$tmp/m.yaml"; one_line_error "--out: a file other than"
    # A full stdout is a failure, not a success.
    if [ -w /dev/full ]; then
      "$train" --help >/dev/full 2>"$tmp/err"; [ $? -eq 1 ] || fail "--help > /dev/full exit 0"
      one_line_error "stdout"
      "$eval" --controller pd --map "$src/maps/straight.yaml" >/dev/full 2>"$tmp/err"
      [ $? -eq 1 ] || fail "eval > /dev/full exit 0"
    fi
    # A gridded seed is the seed the runs train with, and labelled so.
    expect_exit 0 "$train" --runs 1 --grid train.seed=1,100 --max-episodes 2 --out "$tmp/g" --quiet --no-figures
    [ "$(cut -d, -f3,4 "$tmp/g/runs.csv" | tail -n 2 | tr '\n' ' ')" = "1,1 100,100 " ] ||
      fail "seed labels: $(cut -d, -f1-4 "$tmp/g/runs.csv")"
    expect_exit 2 "$train" --runs 1 --grid train.alpha=0.1 --grid train.alpha=0.2 --out "$tmp/g2" --quiet
    one_line_error "given twice" ;;
  hostile_specs)
    # Seeds: any 64-bit value, but no spec or sweep whose seeds would wrap around to 0.
    expect_exit 0 "$train" --seed 18446744073709551615 --max-episodes 2 --out "$tmp/s" --quiet --no-figures
    expect_exit 2 "$train" --seed 18446744073709551615 --runs 2 --max-episodes 2 --out "$tmp/sw" --quiet
    one_line_error "--runs: seeds up to 18446744073709551615"
    expect_exit 2 "$eval" --controller pd --suite gen:2:18446744073709551615; one_line_error "SEED + N - 1"
    expect_exit 2 "$gen" --out "$tmp/g" --suite gen:1:; one_line_error "gen:1:"
    expect_exit 2 "$train" --set validate.suite=gen:2:18446744073709551615 --max-episodes 2 --out "$tmp/x"
    one_line_error "validate.suite"
    # A newline in a path or a task name is written as \n: the error stays one line.
    expect_exit 2 "$eval" --controller pd --map "$tmp/no
such.yaml"; one_line_error 'no.nsuch.yaml: a readable'
    # A TurtleBot3 policy contradicts --robot triton and a triton config, though their values are the
    # preset's; a run does not start from a table trained for another robot.
    expect_exit 0 "$train" --robot turtlebot3_burger --max-episodes 2 --out "$tmp/tb" --quiet --no-figures
    expect_exit 0 "$train" --max-episodes 2 --out "$tmp/tr" --quiet --no-figures
    expect_exit 2 "$eval" --qtable "$tmp/tb/policy.json" --map "$src/maps/straight.yaml" --robot triton
    one_line_error "the table was trained with"
    expect_exit 2 "$eval" --qtable "$tmp/tb/qtable.npy" --map "$src/maps/straight.yaml" --config "$tmp/tr/config.yaml"
    one_line_error "tb/policy.json"
    expect_exit 2 "$train" --init-qtable "$tmp/tb/qtable.npy" --max-episodes 2 --out "$tmp/i" --quiet
    one_line_error "but this run trains with"
    expect_exit 0 "$train" --robot turtlebot3_burger --init-qtable "$tmp/tb/policy.json" --max-episodes 2 --out "$tmp/i" --quiet --no-figures
    # A policy whose LiDAR leaves a sector without a beam is refused, naming the file.
    sed 's/"lidar.num_beams": 360/"lidar.num_beams": 10/' "$tmp/tr/policy.json" >"$tmp/p10.json"
    expect_exit 2 "$eval" --qtable "$tmp/p10.json" --map "$src/maps/straight.yaml"; one_line_error "p10.json: settings"
    # Outputs onto inputs, however named: --log through a symlink to the --json file not yet
    # written, --json onto a map of a --suite folder, a --map among the run's own files.
    ln -s "$tmp/same.json" "$tmp/link.csv"
    expect_exit 2 "$eval" --controller pd --map "$src/maps/straight.yaml" --json "$tmp/same.json" --log "$tmp/link.csv"
    one_line_error "--log: a file other than the one --json writes"
    mkdir -p "$tmp/suite" "$tmp/runs"; cp "$src/maps/straight.yaml" "$tmp/suite/"; cp "$src/maps/straight.yaml" "$tmp/runs/summary.json"
    expect_exit 2 "$eval" --controller pd --suite "$tmp/suite" --json "$tmp/suite/straight.yaml"; one_line_error "--json"
    expect_exit 2 "$train" --map "$tmp/runs/summary.json" --max-episodes 2 --out "$tmp/runs" --quiet; one_line_error "overwritten"
    grep -q walls "$tmp/suite/straight.yaml" && grep -q walls "$tmp/runs/summary.json" || fail "an input was overwritten"
    ;;
  hostile_outputs)
    # A folder holds one kind of result: a single run into a sweep folder and the reverse are refused.
    expect_exit 0 "$train" --runs 2 --max-episodes 2 --out "$tmp/sw" --quiet --no-figures
    expect_exit 2 "$train" --max-episodes 2 --out "$tmp/sw" --quiet; one_line_error "holds a sweep"
    expect_exit 0 "$train" --max-episodes 2 --out "$tmp/one" --quiet --no-figures
    expect_exit 2 "$train" --runs 2 --max-episodes 2 --out "$tmp/one" --quiet; one_line_error "single run"
    # Resuming with fewer runs or another map is refused (orphans, mixed maps).
    expect_exit 2 "$train" --runs 1 --max-episodes 2 --resume "$tmp/sw" --quiet; one_line_error "run-001"
    expect_exit 2 "$train" --runs 2 --max-episodes 2 --map "$src/maps/straight.yaml" --resume "$tmp/sw" --quiet
    one_line_error "trained on"
    # Staging folders a SIGKILL left behind are removed by the next writer.
    mkdir -p "$tmp/sw/.staging-99999" "$tmp/sw/run-000/.staging-99998"
    expect_exit 0 "$train" --runs 2 --max-episodes 2 --resume "$tmp/sw" --quiet --no-figures
    [ -z "$(find "$tmp/sw" -name '.staging-*')" ] || fail "stale staging folders kept"
    # Shards evaluated and not, or trained on other maps, do not merge.
    expect_exit 0 "$train" --runs 2 --shard 0/2 --max-episodes 2 --out "$tmp/s0" --quiet --no-figures
    expect_exit 0 "$train" --runs 2 --shard 1/2 --max-episodes 2 --eval --out "$tmp/s1" --quiet --no-figures
    expect_exit 2 "$train" --merge --out "$tmp/m" "$tmp/s0" "$tmp/s1"; one_line_error "--eval"
    expect_exit 0 "$train" --runs 2 --shard 1/2 --max-episodes 2 --map "$src/maps/straight.yaml" --out "$tmp/s2" --quiet --no-figures
    expect_exit 2 "$train" --merge --out "$tmp/m" "$tmp/s0" "$tmp/s2"; one_line_error "trained on"
    # Tampered records: a negative seed, a float run index, negative times are refused at merge.
    cp -r "$tmp/s0" "$tmp/t0"
    sed -i 's/"seed": [0-9]*/"seed": -5/' "$tmp/t0/run-000/run.json"
    expect_exit 2 "$train" --merge --out "$tmp/m" "$tmp/t0"; one_line_error "seed: a non-negative integer"
    cp -r "$tmp/s0" "$tmp/t1"
    sed -i 's/"run": 0/"run": 1e300/' "$tmp/t1/run-000/run.json"
    expect_exit 2 "$train" --merge --out "$tmp/m" "$tmp/t1"; one_line_error "run: an integer from 0"
    cp -r "$tmp/s0" "$tmp/t2"
    sed -i 's/"wall_time_s": [0-9.e-]*/"wall_time_s": -3/' "$tmp/t2/run-000/run.json"
    expect_exit 2 "$train" --merge --out "$tmp/m" "$tmp/t2"; one_line_error "wall_time_s"
    # A re-run without --eval keeps the old eval.json until its own files are in place.
    expect_exit 0 "$train" --max-episodes 2 --eval --out "$tmp/ev" --quiet --no-figures
    chmod 500 "$tmp/ev" 2>/dev/null
    if [ "$(id -u)" -ne 0 ]; then
      expect_exit 1 "$train" --max-episodes 2 --out "$tmp/ev" --quiet --no-figures
      [ -f "$tmp/ev/eval.json" ] || fail "eval.json removed before the new run was written"
    fi
    chmod 700 "$tmp/ev"
    # An empty suite is not a pass.
    mkdir -p "$tmp/nosuite" && printf 'walls:\n  - points: [[0, 0], [4, 0]]\n' >"$tmp/nosuite/m.yaml"
    expect_exit 2 "$eval" --controller pd --suite "$tmp/nosuite"; one_line_error "at least one task" ;;
  hostile_round3)
    # Abbreviated long options (getopt_long takes unique prefixes: --see 5 was --seed 5) are
    # refused by every program, naming the option in full.
    for p in "$train" "$eval" "$bin/wallfollow-map" "$gen" "$bin/wallfollow-bench"; do
      expect_exit 2 "$p" --hel; one_line_error "give it in full as --help"
    done
    expect_exit 2 "$train" --see 5 --out "$tmp/x"
    one_line_error "wallfollow-train: --see: options are not abbreviated: give it in full as --seed"
    expect_exit 2 "$eval" --controller pd --map "$src/maps/u_turn.yaml" --js="$tmp/r.json"
    one_line_error "in full as --json"
    expect_exit 2 "$train" --se 3; one_line_error "did you mean --seed or --set?"
    [ ! -e "$tmp/x" ] && [ ! -e "$tmp/r.json" ] || fail "an abbreviated option wrote output"
    # --resume of a folder that does not exist no longer starts a fresh sweep.
    expect_exit 2 "$train" --runs 2 --resume "$tmp/nothere"; one_line_error "does not exist"
    [ ! -e "$tmp/nothere" ] || fail "--resume created the folder"
    # "r.json" and "./r.json" are one file; a dangling symlink stays a symlink; a file whose folder
    # does not exist is refused before any work.
    cd "$tmp" || fail "cd"
    expect_exit 2 "$eval" --controller pd --map "$src/maps/u_turn.yaml" --json r.json --log ./r.json
    one_line_error "--log: a file other than the one --json writes"
    ln -s nowhere/x.json "$tmp/dl"
    expect_exit 2 "$eval" --controller pd --map "$src/maps/u_turn.yaml" --json "$tmp/dl"
    one_line_error "is not one"
    mkdir "$tmp/nowhere"
    expect_exit 0 "$eval" --controller pd --map "$src/maps/u_turn.yaml" --json "$tmp/dl"
    [ -L "$tmp/dl" ] && [ -s "$tmp/nowhere/x.json" ] || fail "the symlink was replaced by a file"
    expect_exit 2 "$bin/wallfollow-bench" --quick --json "$tmp/missing/b.json"
    one_line_error "--json: a file in an existing folder"
    # A map inside --out under the name of a file the run writes (config.yaml) is refused.
    mkdir "$tmp/m" && cp "$src/maps/u_turn.yaml" "$tmp/m/config.yaml"
    expect_exit 2 "$train" --max-episodes 3 --map "$tmp/m/config.yaml" --out "$tmp/m" --quiet
    one_line_error "would be overwritten"
    cmp -s "$src/maps/u_turn.yaml" "$tmp/m/config.yaml" || fail "the map was overwritten"
    # A map name that is not UTF-8 reaches summary.json replaced (U+FFFD), not as an internal error.
    { printf 'name: "\xff"\n'; grep -v '^name:' "$src/maps/u_turn.yaml"; } >"$tmp/nu.yaml"
    expect_exit 0 "$train" --max-episodes 3 --map "$tmp/nu.yaml" --out "$tmp/nu" --quiet --no-figures
    grep -q "$(printf '"name": "\xef\xbf\xbd"')" "$tmp/nu/summary.json" || fail "name not replaced"
    # Two evaluation maps with a task of one name are refused (results are keyed by name); the
    # courses run again under --eval-noisy are keyed set/name in runs.csv and sweep.json.
    mkdir -p "$tmp/a" "$tmp/b" && cp "$src/maps/u_turn.yaml" "$tmp/a/m.yaml" && cp "$src/maps/u_turn.yaml" "$tmp/b/m.yaml"
    expect_exit 2 "$train" --max-episodes 3 --eval-maps "$tmp/a/m.yaml,$tmp/b/m.yaml" --out "$tmp/e" --quiet
    one_line_error "task 'u_turn' is also a task of $tmp/a/m.yaml"
    expect_exit 0 "$train" --max-episodes 3 --runs 2 --eval-maps "$src/maps/u_turn.yaml" \
      --eval-noisy lidar.noise_stddev=0.02 --out "$tmp/n" --quiet --no-figures
    head -1 "$tmp/n/runs.csv" | grep -q "pass_u_turn,pass_courses_noisy/u_turn" || fail "runs.csv: $(head -1 "$tmp/n/runs.csv")"
    grep -q '"courses_noisy/u_turn"' "$tmp/n/sweep.json" || fail "sweep.json pass_rates"
    # A sweep's curve figure that cannot be written (a 4 KB file size limit for a full disk;
    # curve.png needs 9 KB) exits 1 and leaves neither the earlier sweep's curve.png beside the new
    # summaries nor a staging folder.
    expect_exit 0 env -u DISPLAY "$train" --runs 2 --max-episodes 30 --out "$tmp/cs" --quiet
    [ -s "$tmp/cs/curve.png" ] || fail "no curve.png"
    (trap '' XFSZ; ulimit -f 4; exec env -u DISPLAY "$train" --runs 2 --max-episodes 30 --resume "$tmp/cs" --quiet) 2>"$tmp/err"
    [ $? -eq 1 ] || fail "a curve that could not be written: not exit 1: $(cat "$tmp/err")"
    one_line_error "curve.png"
    [ ! -e "$tmp/cs/curve.png" ] || fail "the earlier sweep's curve.png left beside the new summaries"
    [ -z "$(find "$tmp/cs" -name '.staging-*')" ] || fail "staging folder left" ;;
  map_preview)
    expect_exit 0 "$bin/wallfollow-map" "$src/maps/largemaze.yaml" --out "$tmp/m.png"
    grep -q "surfaces  32 as drawn, 20 cast" "$tmp/out" && grep -q "task maze_loop" "$tmp/out" || fail "facts: $(cat "$tmp/out")"
    [ "$(head -c 8 "$tmp/m.png" | od -An -tx1 | tr -d ' ')" = "89504e470d0a1a0a" ] || fail "preview is not a PNG"
    expect_exit 2 "$bin/wallfollow-map"; one_line_error "no map file given: wallfollow-map F"
    grep -q "wallfollow-map: wallfollow-map" "$tmp/err" && fail "program named twice: $(cat "$tmp/err")"
    expect_exit 2 "$bin/wallfollow-map" "$src/maps/largemaze.yaml" "$src/maps/u_turn.yaml"
    one_line_error "u_turn.yaml: unexpected argument: one map file" ;;
  flag_typos)
    # A near miss gets a suggestion; a value that is an option is not taken as the value.
    expect_exit 2 "$train" --seeds 3; one_line_error "did you mean --seed?"
    expect_exit 2 "$eval" --qtabel x.npy; one_line_error "did you mean --qtable?"
    expect_exit 2 "$train" --map --out "$tmp/x"; one_line_error "got the option '--out'"
    # A known flag without its value, or with one it does not take, says so (not "did you mean").
    expect_exit 2 "$train" --seed 3 --out; one_line_error "^wallfollow-train: --out: expected a value after it"
    expect_exit 2 "$bin/wallfollow-map" "$src/maps/largemaze.yaml" --suggest
    one_line_error "^wallfollow-map: --suggest: expected a value after it"
    expect_exit 2 "$eval" --controller PD --map "$src/maps/u_turn.yaml"; one_line_error "^wallfollow-eval: --controller: expected pd (the PD wall follower; a table goes with --qtable), got 'PD'"
    expect_exit 2 "$train" --quiet=yes; one_line_error "^wallfollow-train: --quiet: takes no value, got '--quiet=yes'"
    grep -q "did you mean" "$tmp/err" && fail "a known flag got a suggestion: $(cat "$tmp/err")"
    [ ! -e "$tmp/x" ] || fail "--out was created"
    # Defaults in --help are the preset's.
    expect_exit 0 "$train_default" --preset report --help; grep -q "cap on episodes per learner \[3000\]" "$tmp/out" || fail "report help"
    expect_exit 0 "$train_default" --help; grep -q "cap on episodes per learner \[6000\]" "$tmp/out" || fail "default help: $(grep max-episodes "$tmp/out")"
    # A yaw in degrees is accepted with a warning; a forgotten --map says what it trains on.
    sed 's/\[0.0, -3.25, 0.0\]/[0.0, -3.25, 90]/' "$src/maps/largemaze.yaml" >"$tmp/deg.yaml"
    expect_exit 0 "$train" --map "$tmp/deg.yaml" --max-episodes 2 --out "$tmp/d" --no-figures
    grep -q "yaw 90 is beyond +-2 pi" "$tmp/err" || fail "no degree warning: $(cat "$tmp/err")"
    # wallfollow-eval warns too, for a map's task and for --start.
    expect_exit 0 "$eval" --controller pd --map "$tmp/deg.yaml"
    grep -q "wallfollow-eval: warning: .*task maze_loop: yaw 90 is beyond +-2 pi" "$tmp/err" || fail "no eval map warning: $(cat "$tmp/err")"
    expect_exit 0 "$eval" --controller pd --map "$src/maps/u_turn.yaml" --start 1,0.75,180 --goal 3,0.75,0.3 --time-limit 1
    grep -q "wallfollow-eval: warning: --start: yaw 180 is beyond +-2 pi" "$tmp/err" || fail "no --start warning: $(cat "$tmp/err")"
    expect_exit 2 "$eval" --controller pd --map "$src/maps/u_turn.yaml" --start 1,0.75,0
    one_line_error "^wallfollow-eval: --goal: missing: --goal goes with --start X,Y,YAW"
    expect_exit 0 "$train" --max-episodes 2 --out "$tmp/n" --no-figures
    grep -q "no --map given: training on .*maps/largemaze.yaml" "$tmp/err" || fail "no implicit-map warning" ;;
  map_suggest)
    expect_exit 0 "$bin/wallfollow-map" "$src/maps/largemaze.yaml" --suggest 3 --out "$tmp/m.png"
    [ "$(grep -c "# suggestion" "$tmp/out")" -eq 3 ] || fail "three suggestions: $(cat "$tmp/out")"
    # largemaze has starts: and tasks: already: the items go into them (a second key is refused).
    grep -q "^# 3 starts .*(wallfollow-map --suggest 3); .*/largemaze.yaml has starts: or tasks: already: add the items to its lists" "$tmp/out" || fail "header: $(head -12 "$tmp/out")"
    # The printed block is valid map YAML: pasted into the map, it loads and every start is free.
    sed -n '/^starts:/,$p' "$tmp/out" | grep -v '^wrote' >"$tmp/s.yaml"
    { sed '/^starts:/,$d' "$src/maps/largemaze.yaml"; cat "$tmp/s.yaml"; } >"$tmp/mine.yaml"
    expect_exit 0 "$bin/wallfollow-map" "$tmp/mine.yaml"
    [ "$(grep -c "^start [0-9]" "$tmp/out")" -eq 3 ] || fail "pasted starts: $(cat "$tmp/out")"
    grep -q "too close" "$tmp/out" && fail "a suggested start is too close to a wall"
    expect_exit 2 "$bin/wallfollow-map" "$src/maps/largemaze.yaml" --suggest 0; one_line_error "--suggest"
    # A corridor too narrow for 0.75 m: no empty starts:/tasks: keys (they would not load), a hint.
    printf 'walls:\n  - {points: [[0, 0], [10, 0]]}\n  - {points: [[0, 1.2], [10, 1.2]]}\n' >"$tmp/narrow.yaml"
    expect_exit 0 "$bin/wallfollow-map" "$tmp/narrow.yaml" --suggest 2
    grep -q -e "^starts:" -e "^tasks:" "$tmp/out" && fail "empty lists printed: $(cat "$tmp/out")"
    one_line_error "found 0 of 2 starts: .*a smaller --distance"
    expect_exit 0 "$bin/wallfollow-map" "$tmp/narrow.yaml" --suggest 2 --distance 0.5
    grep -q "^# [12] starts\? 0.5 m .*(wallfollow-map --suggest 2 --distance 0.5); paste into" "$tmp/out" || fail "header with --distance: $(cat "$tmp/out")"
    sed -n '/^starts:/,$p' "$tmp/out" >"$tmp/narrow-s.yaml"
    cat "$tmp/narrow.yaml" "$tmp/narrow-s.yaml" >"$tmp/narrow-mine.yaml"
    expect_exit 0 "$bin/wallfollow-map" "$tmp/narrow-mine.yaml"
    # --robot: a TurtleBot3's Good band (0.3 m from the wall) and speeds (goals at least 0.55 m
    # away, radius 0.25 m), in the header; its smaller collision distance allows nearer starts.
    expect_exit 0 "$bin/wallfollow-map" "$src/maps/turtlebot3_world.yaml" --suggest 2 --robot turtlebot3_burger
    grep -q "^# 2 starts 0.3 m .*(wallfollow-map --suggest 2 --robot turtlebot3_burger)" "$tmp/out" || fail "--robot header: $(cat "$tmp/out")"
    grep -q "^  - {name: suggested_0, .*, 0.25\], time_limit: 60}" "$tmp/out" || fail "--robot task: $(cat "$tmp/out")"
    expect_exit 2 "$bin/wallfollow-map" "$tmp/narrow.yaml" --suggest 2 --distance 0.3; one_line_error "--distance: 0.35 to 5 meters"
    expect_exit 0 "$bin/wallfollow-map" "$tmp/narrow.yaml" --suggest 2 --distance 0.3 --robot turtlebot3_burger
    expect_exit 2 "$bin/wallfollow-map" "$tmp/narrow.yaml" --robot r2d2; one_line_error "--robot" ;;
  run_script)
    # scripts/run's count is the table's: the report recipe's seed 1 times out on three courses
    # where the PD controller passes (the count once took the PD's "passed" for the table's).
    WALLFOLLOW_NO_BUILD=1 WALLFOLLOW_BUILD_DIR="$bin" WALLFOLLOW_OUT="$tmp/run" \
      "$src/scripts/run" --preset report --seed 1 --no-figures >"$tmp/out" 2>"$tmp/err" || fail "scripts/run: $(cat "$tmp/err")"
    rows=$(awk '$2 == "PASS" || $2 == "TIMEOUT" || $2 == "COLLIDE"' "$tmp/out" | wc -l)
    pass=$(awk '$2 == "PASS"' "$tmp/out" | wc -l)
    [ "$rows" -eq 6 ] && [ "$pass" -lt 6 ] || fail "expected 6 rows, some failing: $(cat "$tmp/out")"
    grep -q "^passed $pass/6 courses$" "$tmp/out" || fail "count is not the table's ($pass): $(cat "$tmp/out")"
    grep -q "^wrote" "$tmp/out" && fail "eval's wrote line in the table: $(cat "$tmp/out")"
    grep -q "^  policy         $tmp/run/train/policy.json" "$tmp/out" || fail "no policy line: $(cat "$tmp/out")"
    # The PD line's times are sums over the tasks both pass, and say so.
    expect_exit 0 "$eval" --qtable "$tmp/run/train/qtable.npy" --suite "$src/maps/straight.yaml,$src/maps/u_turn.yaml"
    grep -q "^PD controller passed [0-9]*/2; .*, total time to goal " "$tmp/out" || fail "PD line: $(cat "$tmp/out")" ;;
  per_world)
    # With --map and generated courses, the end line and summary.json say how each world went.
    small=(--set train.suite=gen:3:100000 --set validate.suite=gen:3:200000 --set train.max_total_steps=20000)
    expect_exit 0 "$train_default" --map "$src/maps/largemaze.yaml" "${small[@]}" --out "$tmp/w" --no-figures --validate-on-map
    grep -q "^  largemaze: [0-9]* episodes, [0-9]*% collided" "$tmp/out" || fail "map line: $(cat "$tmp/out")"
    grep -q "the kept table passes [01]/1 of its tasks" "$tmp/out" || fail "map tasks: $(cat "$tmp/out")"
    grep -q "^  generated courses: [0-9]* episodes" "$tmp/out" || fail "generated line: $(cat "$tmp/out")"
    grep -q "/4 validation courses" "$tmp/out" || fail "the map's task did not join validation: $(cat "$tmp/out")"
    python3 - "$tmp/w/summary.json" <<'PY' || fail "summary worlds"
import json, sys
w = json.load(open(sys.argv[1]))["worlds"]
assert [x["kind"] for x in w] == ["map", "generated"], w
assert w[0]["tasks"]["total"] == 1 and w[1]["courses"] == 3, w
assert sum(x["episodes"] for x in w) == json.load(open(sys.argv[1]))["episodes"], w
PY
    expect_exit 2 "$train" --validate-on-map --out "$tmp/v"; one_line_error "validate.every" ;;
  map_bounded)
    # Every start-up step is bounded on any valid map: a wall 9.9 km away, a resolution typed as 5
    # (a 2 km map, with a warning), and an image that is a FIFO (refused, never opened).
    printf 'walls:\n  - points: [[0, 0], [5, 0]]\n  - points: [[9900, 9900], [9901, 9900]]\n' >"$tmp/far.yaml"
    expect_exit 0 timeout 60 "$bin/wallfollow-map" "$tmp/far.yaml"
    { printf 'P2\n400 400\n255\n'; for _ in $(seq 400); do printf '254 %.0s' $(seq 400); echo; done; } >"$tmp/big.pgm"
    printf 'image: big.pgm\nresolution: 5\norigin: [0, 0, 0]\n' >"$tmp/typo.yaml"
    expect_exit 0 timeout 60 "$bin/wallfollow-map" "$tmp/typo.yaml"
    grep -q "warning: 5 m per cell" "$tmp/out" || fail "no resolution warning: $(cat "$tmp/out")"
    mkfifo "$tmp/fifo.pgm"
    printf 'image: fifo.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n' >"$tmp/fifo.yaml"
    expect_exit 2 timeout 20 "$bin/wallfollow-map" "$tmp/fifo.yaml"; one_line_error "regular file" ;;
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
    grep -q "straight" "$tmp/out" || fail "eval table"
    # A table's run is compared with the PD controller's on the same task.
    grep -q '"pd":' "$tmp/e.json" && grep -q '"mean_speed_mps"' "$tmp/e.json" || fail "eval json: pd"
    grep -q "PASS       0.500    19.2" "$tmp/out" || fail "eval: pd columns" ;;
  robot_profile)
    # A TurtleBot3 Burger trained with its profile follows the walls of the hexagon with pillars
    # that the report's bands cannot start in; its policy drives the evaluation.
    expect_exit 0 "$train_default" --robot turtlebot3_burger --seed 1 --out "$tmp/tb" --quiet \
      --no-figures --eval
    grep -q '"robot": "turtlebot3_burger"' "$tmp/tb/policy.json" || fail "policy robot"
    grep -q '"name": "hexagon_loop"' "$tmp/tb/eval.json" && grep -q '"success": true' "$tmp/tb/eval.json" ||
      fail "hexagon_loop: $(cat "$tmp/tb/eval.json")"
    expect_exit 0 "$eval" --qtable "$tmp/tb/policy.json" --map "$src/maps/turtlebot3_world.yaml"
    grep -q "hexagon_loop *PASS" "$tmp/out" || fail "eval with the policy: $(cat "$tmp/out")"
    expect_exit 2 "$eval" --controller pd --map "$src/maps/turtlebot3_world.yaml"
    one_line_error "--robot turtlebot3_burger"
    expect_exit 2 "$train_default" --robot roomba --out "$tmp/x"; one_line_error "triton, turtlebot3_burger" ;;
  policy_file)
    # policy.json carries the settings; flags that contradict them are refused, a bare table warned.
    expect_exit 0 "$train" --seed 2 --out "$tmp/run" --quiet --no-figures
    [ -s "$tmp/run/policy.json" ] || fail "no policy.json"
    mkdir "$tmp/alone" && cp "$tmp/run/qtable.npy" "$tmp/alone/"
    for table in "$tmp/run/policy.json" "$tmp/run/qtable.npy" "$tmp/alone/qtable.npy"; do
      expect_exit 0 "$eval" --qtable "$table" --map "$src/maps/u_turn.yaml"
      grep "u_turn" "$tmp/out" >>"$tmp/results"
    done
    [ "$(sort -u "$tmp/results" | wc -l)" -eq 1 ] || fail "the three forms differ: $(cat "$tmp/results")"
    grep -q "warning: .*alone/qtable.npy carries no settings.*report preset with robot triton" "$tmp/err" ||
      fail "bare table warning: $(cat "$tmp/err")"
    expect_exit 2 "$eval" --qtable "$tmp/run/policy.json" --map "$src/maps/u_turn.yaml" \
      --set perception.far_above=1.2
    one_line_error "perception.far_above: the table was trained with 1"
    expect_exit 2 "$eval" --qtable "$tmp/run/qtable.npy" --map "$src/maps/u_turn.yaml" \
      --robot turtlebot3_burger
    one_line_error "policy.json: world.robot_radius"
    # Settings that are not the policy's (noise) are the evaluation's own.
    expect_exit 0 "$eval" --qtable "$tmp/run/policy.json" --map "$src/maps/u_turn.yaml" \
      --set lidar.noise_stddev=0.02
    # A table that does not fit its settings is refused, naming the field.
    sed '0,/^    \[/s/^    \[[^,]*,/    [/' "$tmp/run/policy.json" >"$tmp/short.json"
    expect_exit 2 "$eval" --qtable "$tmp/short.json" --map "$src/maps/u_turn.yaml"
    one_line_error "qtable: expected 81 rows (one per state) of 9 values (one per action), found row 0 with 8" ;;
  default_recipe)
    # The default recipe: generated training courses, validation-based selection, a fallback.
    expect_exit 0 "$train_default" --seed 3 --out "$tmp/d" --quiet --no-figures --eval
    grep -q '"stop_reason"' "$tmp/d/summary.json" || fail "no stop reason"
    grep -q '"kept_table"' "$tmp/d/summary.json" && grep -q '"validation"' "$tmp/d/summary.json" || fail "no kept table"
    grep -q '"fallback": "nearest"' "$tmp/d/summary.json" || fail "fallback"
    grep -q '"total": 6' "$tmp/d/eval.json" || fail "six shipped courses"
    grep -q "suite: gen:90:100000" "$tmp/d/config.yaml" || fail "training suite in config.yaml"
    # Its policy.json alone carries the recipe's Close band (0.35 m, not the report's 0.5 m), and
    # the evaluation perceives with it: 0.41 m from the wall on the right and 0.48 m ahead right
    # read Good/Good (state 67, Far/Good/Good/aligned), Close/Close (55) with the report's bands.
    grep -q '"perception.close_below": 0.35,' "$tmp/d/policy.json" || fail "policy: close_below"
    mkdir "$tmp/p" "$tmp/b" && cp "$tmp/d/policy.json" "$tmp/p/" && cp "$tmp/d/qtable.npy" "$tmp/b/"
    near="--map $src/maps/straight.yaml --start 1,0.45,0 --goal 6,0.75,0.3 --time-limit 0.1"
    # shellcheck disable=SC2086
    expect_exit 0 "$eval" --qtable "$tmp/p/policy.json" $near --log "$tmp/p/log.csv"
    [ "$(sed -n 2p "$tmp/p/log.csv" | cut -d, -f12)" = 67 ] || fail "policy's band: $(sed -n 2p "$tmp/p/log.csv")"
    # shellcheck disable=SC2086
    expect_exit 0 "$eval" --qtable "$tmp/b/qtable.npy" $near --log "$tmp/b/log.csv"
    [ "$(sed -n 2p "$tmp/b/log.csv" | cut -d, -f12)" = 55 ] || fail "report's band: $(sed -n 2p "$tmp/b/log.csv")"
    expect_exit 2 "$eval" --qtable "$tmp/p/policy.json" --map "$src/maps/u_turn.yaml" \
      --set perception.close_below=0.5
    one_line_error "perception.close_below: the table was trained with 0.35"
    # Its config.yaml repeats it bit for bit, also under the other preset's flag.
    expect_exit 0 "$train" --config "$tmp/d/config.yaml" --out "$tmp/d2" --quiet --no-figures
    cmp -s "$tmp/d/qtable.npy" "$tmp/d2/qtable.npy" || fail "rerun from config.yaml differs"
    expect_exit 2 "$train_default" --preset reprot --out "$tmp/x"; one_line_error "preset" ;;
  gen_suite)
    expect_exit 0 "$gen" --out "$tmp/g" --suite gen:9:900000
    [ "$(ls "$tmp"/g/*.yaml | wc -l)" -eq 9 ] && [ -s "$tmp/g/slam_grid-900008.pgm" ] || fail "nine courses"
    # The written files evaluate exactly as the in-memory suite of the same spec.
    expect_exit 0 "$eval" --controller pd --suite "$tmp/g" --json "$tmp/files.json"
    cp "$tmp/out" "$tmp/files.txt"
    expect_exit 0 "$eval" --controller pd --suite gen:9:900000 --json "$tmp/mem.json"
    cmp -s "$tmp/files.txt" "$tmp/out" || fail "files and gen: differ: $(diff "$tmp/files.txt" "$tmp/out" | head -5)"
    grep -q '"families"' "$tmp/mem.json" && grep -q "passed 9/9" "$tmp/out" || fail "scorecard"
    expect_exit 2 "$eval" --controller pd --suite gen:0; one_line_error "gen:N"
    expect_exit 2 "$gen" --out "$tmp/g" --family nope; one_line_error "family" ;;
  bad_flag)
    expect_exit 2 "$train" --frobnicate; one_line_error "frobnicate"
    expect_exit 2 "$eval" --qtable; one_line_error "wallfollow-eval"
    expect_exit 2 "$train" stray-argument; one_line_error "unexpected argument"
    # A flag the mode would ignore, or a map given twice, is refused.
    expect_exit 2 "$train" --merge --runs 5 --out "$tmp/m" "$tmp"; one_line_error "--merge: only --out"
    expect_exit 2 "$train" --runs 2 --resume "$tmp/r" --out "$tmp/o"; one_line_error "either --out or --resume"
    expect_exit 2 "$bin/wallfollow-map" "$src/maps/straight.yaml" --distance 0.5
    one_line_error "--distance: goes with --suggest"
    expect_exit 2 "$gen" --out "$tmp/g" --rotate 10; one_line_error "--rotate: goes with --building"
    expect_exit 2 "$eval" --controller pd --suite "$src/maps/straight.yaml,$src/maps/./straight.yaml"
    one_line_error "each map once" ;;
  bad_seed)
    expect_exit 2 "$train" --seed -4 --out "$tmp/x"; one_line_error "seed"
    expect_exit 2 "$train" --max-episodes lots --out "$tmp/x"; one_line_error "max-episodes"
    # One number parser everywhere (no hex, no wrap-around); a flag twice or empty is refused.
    expect_exit 2 "$train" --seed 0x10 --out "$tmp/x"; one_line_error "--seed: expected an integer"
    expect_exit 2 "$train" --set "train.seed= -5" --out "$tmp/x"; one_line_error "non-negative integer"
    expect_exit 2 "$train" --seed 1 --seed 2 --out "$tmp/x"; one_line_error "--seed: given twice"
    expect_exit 2 "$train" --set train.alpha=0.1 --set train.alpha=0.2 --out "$tmp/x"
    one_line_error "train.alpha: each key once"
    expect_exit 2 "$eval" --controller pd --map "$src/maps/straight.yaml" --json ''
    one_line_error "--json: expected a value"
    [ ! -e "$tmp/x" ] || fail "output folder created on bad input" ;;
  unknown_set_key)
    expect_exit 2 "$train" --set train.alfa=1 --out "$tmp/x"; one_line_error "unknown key 'train.alfa'"
    expect_exit 2 "$train" --set lidar.range_max=nan --out "$tmp/x"; one_line_error "finite number"
    expect_exit 2 "$train" --set train.gamma=-0.5 --out "$tmp/x"; one_line_error "train.gamma"
    expect_exit 2 "$train" --set world.control_period=1e-300 --out "$tmp/x"; one_line_error "world.control_period: expected at least" ;;
  malformed_map)
    printf 'walls:\n  - points: [[0, 0], [1, 1]\n' >"$tmp/bad.yaml"
    expect_exit 2 "$train" --map "$tmp/bad.yaml" --out "$tmp/x"; one_line_error "bad.yaml:"
    printf 'walls:\n  - points: [[0, 0], [4, 0]]\n---\nwalls: []\n' >"$tmp/two.yaml"
    expect_exit 2 "$train" --map "$tmp/two.yaml" --out "$tmp/x"; one_line_error "two.yaml:3: one YAML document"
    expect_exit 2 "$train" --map "$tmp/none.yaml" --out "$tmp/x"; one_line_error "none.yaml" ;;
  start_in_wall)
    printf 'walls:\n  - points: [[0, 0], [4, 0]]\nstarts:\n  - [1, 0, 0]\n' >"$tmp/m.yaml"
    expect_exit 2 "$train" --map "$tmp/m.yaml" --out "$tmp/x"; one_line_error "m.yaml:4: starts\[0\]"
    # A real table, so that the start is what fails.
    "$train" --max-episodes 2 --out "$tmp/t" --quiet --no-figures >/dev/null || fail "train"
    expect_exit 2 "$eval" --qtable "$tmp/t/qtable.csv" --map "$src/maps/straight.yaml" --start 1,0,0 --goal 5,0,1
    one_line_error "task custom: a start in free space, but (1, 0) is inside a wall"
    # Numbers Box2D's float32 cannot hold, an empty value, a goal that already holds the start.
    expect_exit 2 "$eval" --controller pd --map "$src/maps/largemaze.yaml" --start 0,-3.25,1e300 --goal 3,2,0.4
    one_line_error "a start of finite numbers within"
    expect_exit 2 "$eval" --controller pd --map "$src/maps/largemaze.yaml" --start "" --goal 3,2,0.4
    one_line_error "--start: expected a value, got an empty one ('')"
    expect_exit 2 "$eval" --controller pd --map "$src/maps/straight.yaml" --start 1,0.75,0 --goal 1.2,0.75,0.5
    one_line_error "a goal circle that does not contain the start"
    # Task names name figure files and CSV columns: '/', ',' and duplicates are refused at load.
    for name in "a/b" "a,b"; do
      printf 'walls:\n  - points: [[0, 0], [4, 0]]\ntasks:\n  - {name: "%s", start: [1, 1, 0], goal: [3, 1, 0.3]}\n' "$name" >"$tmp/n.yaml"
      expect_exit 2 "$eval" --controller pd --map "$tmp/n.yaml"; one_line_error "n.yaml:4: a task name of"
    done
    printf 'walls:\n  - points: [[0, 0], [4, 0]]\ntasks:\n  - {name: a, start: [1, 1, 0], goal: [3, 1, 0.3]}\n  - {name: a, start: [1, 1, 0], goal: [2, 1, 0.3]}\n' >"$tmp/n.yaml"
    expect_exit 2 "$eval" --controller pd --map "$tmp/n.yaml"; one_line_error "n.yaml:5: each task name once"
    # Free but nearer a wall than env.collision_distance: it would collide at the first step.
    expect_exit 2 "$eval" --qtable "$tmp/t/qtable.csv" --map "$src/maps/straight.yaml" --start 1,0.2,0 --goal 5,0.75,1
    one_line_error "--start: a pose at least 0.3 m (env.collision_distance) from every wall"
    printf 'walls:\n  - points: [[0, 0], [4, 0]]\ntasks:\n  - {name: near, start: [1, 0.2, 0], goal: [3, 0.75, 0.3]}\n' >"$tmp/near.yaml"
    expect_exit 2 "$eval" --qtable "$tmp/t/qtable.csv" --map "$tmp/near.yaml"
    one_line_error "task near: a start at least 0.3 m" ;;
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
    one_line_error "one of the map's tasks (straight), got 'nope'" ;;
  sweep_threads)
    expect_exit 0 "$train" --runs 6 --threads 1 --out "$tmp/t1" --quiet
    expect_exit 0 "$train" --runs 6 --threads 2 --out "$tmp/t2" --quiet
    [ "$(wc -l <"$tmp/t1/runs.csv")" -eq 7 ] || fail "runs.csv rows"
    for k in 000 003 005; do cmp -s "$tmp/t1/run-$k/qtable.npy" "$tmp/t2/run-$k/qtable.npy" || fail "run-$k differs"; done
    same_sweep "$tmp/t1" "$tmp/t2"
    grep -q '"convergence_rate"' "$tmp/t1/sweep.json" || fail "sweep.json" ;;
  sweep_grid_eval)
    expect_exit 0 "$train" --runs 2 --grid train.alpha=0.2,0.4 --eval --out "$tmp/g" --quiet
    head -1 "$tmp/g/runs.csv" | grep -q "train.alpha" || fail "grid column"
    head -1 "$tmp/g/runs.csv" | grep -q "pass_u_turn" || fail "eval columns"
    [ "$(wc -l <"$tmp/g/runs.csv")" -eq 5 ] || fail "runs.csv rows"
    grep -q '"pass_rates"' "$tmp/g/sweep.json" || fail "pass rates"
    [ "$(grep -c '"combo":' "$tmp/g/sweep.json")" -eq 2 ] || fail "two combos"
    expect_exit 2 "$train" --grid train.alpha=0.1,7 --runs 2 --out "$tmp/x"; one_line_error "train.alpha"
    expect_exit 2 "$train" --grid train.alpha=0.1 --out "$tmp/x"; one_line_error "goes with --runs" ;;
  shard_merge)
    # GNU parallel drives the shards, as on one machine; a Slurm array does the same per task.
    command -v parallel >/dev/null || fail "GNU parallel is not installed"
    expect_exit 0 "$train" --runs 5 --threads 2 --out "$tmp/whole" --quiet
    parallel --will-cite "$train" --runs 5 --threads 1 --shard {}/2 --out "$tmp/shard{}" --quiet ::: 0 1 \
      >/dev/null 2>&1 || fail "parallel shards"
    [ -d "$tmp/shard0/run-000" ] && [ -d "$tmp/shard1/run-001" ] && [ ! -d "$tmp/shard0/run-001" ] || fail "shard slices"
    expect_exit 0 "$train" --merge --out "$tmp/merged" "$tmp/shard0" "$tmp/shard1"
    same_sweep "$tmp/whole" "$tmp/merged"
    expect_exit 2 "$train" --merge --out "$tmp/m2" "$tmp/shard0" "$tmp/shard0"; one_line_error "two shard folders"
    # A merge writes into no folder holding another result: another sweep's run folders, or a
    # single run's files. Into one of its own shards it may (last below).
    expect_exit 2 "$train" --merge --out "$tmp/whole" "$tmp/shard0" "$tmp/shard1"; one_line_error "holds run folders"
    expect_exit 0 "$train" --max-episodes 2 --out "$tmp/single" --quiet --no-figures
    expect_exit 2 "$train" --merge --out "$tmp/single" "$tmp/shard0" "$tmp/shard1"; one_line_error "single run"
    expect_exit 2 "$train" --shard 2/2 --runs 3 --out "$tmp/x"; one_line_error "shard"
    # Shards trained with other batch sizes are other algorithms: refused, and resuming with
    # another batch size too.
    expect_exit 0 "$train" --runs 2 --shard 1/2 --batch-episodes 4 --out "$tmp/b4" --quiet --no-figures
    expect_exit 2 "$train" --merge --out "$tmp/m3" "$tmp/shard0" "$tmp/b4"; one_line_error "batch-episodes 4 against 1"
    expect_exit 2 "$train" --runs 2 --shard 1/2 --resume "$tmp/b4" --quiet --no-figures; one_line_error "batch-episodes 4, not 1"
    # A merge into a folder with an earlier merge's per-combination figures leaves none of them.
    expect_exit 0 "$train" --runs 4 --grid train.alpha=0.1,0.2 --out "$tmp/g" --quiet
    expect_exit 0 "$train" --merge --out "$tmp/gm" "$tmp/g"
    [ -s "$tmp/gm/curve-1.png" ] || fail "no per-combination figure"
    expect_exit 0 "$train" --merge --out "$tmp/gm" "$tmp/shard0" "$tmp/shard1"
    [ -s "$tmp/gm/curve.png" ] && [ ! -e "$tmp/gm/curve-0.png" ] && [ ! -e "$tmp/gm/curve-1.png" ] || fail "stale per-combination figures: $(ls "$tmp/gm")"
    expect_exit 0 "$train" --merge --out "$tmp/shard1" "$tmp/shard0" "$tmp/shard1" --no-figures ;;
  batch_threads)
    expect_exit 0 "$train" --batch-episodes 4 --threads 1 --out "$tmp/b1" --quiet
    expect_exit 0 "$train" --batch-episodes 4 --threads 2 --out "$tmp/b2" --quiet
    cmp -s "$tmp/b1/qtable.npy" "$tmp/b2/qtable.npy" || fail "batch result depends on threads"
    cmp -s "$tmp/b1/episodes.csv" "$tmp/b2/episodes.csv" || fail "batch episodes depend on threads"
    # The largest batch on the most threads keeps to the step budget and the machine's threads
    # (it held 8 GB and ran for minutes): the hang guard only catches a regression.
    expect_exit 0 timeout 60 "$train" --batch-episodes 4096 --threads 1024 \
      --set train.max_total_steps=3000 --out "$tmp/big" --quiet --no-figures
    grep -q "step budget" "$tmp/out" || fail "not stopped at the step budget: $(cat "$tmp/out")" ;;
  unreadable_inputs)
    # A suite folder, or a map in it, the program may not read: one line naming it, exit 2. The
    # tests run as root, whom permissions do not stop, so the programs then run as nobody.
    as_user=()
    if [ "$(id -u)" -eq 0 ]; then
      command -v setpriv >/dev/null || fail "setpriv (util-linux) missing"
      as_user=(setpriv --reuid=nobody --regid=nogroup --clear-groups)
      chmod 755 "$tmp"
    fi
    mkdir "$tmp/suite"; cp "$src/maps/u_turn.yaml" "$tmp/suite/"
    chmod 311 "$tmp/suite"
    expect_exit 2 "${as_user[@]}" "$eval" --controller pd --suite "$tmp/suite"
    one_line_error "$tmp/suite: Permission denied"
    expect_exit 2 "${as_user[@]}" "$train" --eval-suite "$tmp/suite" --out "$tmp/o"
    one_line_error "$tmp/suite: Permission denied"
    chmod 755 "$tmp/suite"; chmod 000 "$tmp/suite/u_turn.yaml"
    expect_exit 2 "${as_user[@]}" "$eval" --controller pd --suite "$tmp/suite"
    one_line_error "u_turn.yaml: a readable file"
    expect_exit 2 "${as_user[@]}" "$train" --map "$tmp/suite/u_turn.yaml" --out "$tmp/o"
    one_line_error "u_turn.yaml: a readable file" ;;
  interrupts)
    # Ctrl-C during --eval after training: acted on at the next task, exit 130, the table kept and
    # no eval.json (an incomplete evaluation is not written). The progress line's newline says
    # training is over.
    "$train" --map "$src/maps/largemaze.yaml" --out "$tmp/ev" --no-figures --progress \
      --eval-suite gen:800 >"$tmp/out" 2>"$tmp/err" &
    pid=$!
    for _ in $(seq 600); do [ "$(wc -l <"$tmp/err")" -ge 1 ] && break; sleep 0.1; done
    kill -INT "$pid"; t0=$(date +%s%N); wait "$pid"; rc=$?
    [ "$rc" -eq 130 ] || fail "exit $rc after SIGINT during --eval (wanted 130): $(cat "$tmp/err")"
    [ $(( ($(date +%s%N) - t0) / 1000000 )) -lt 10000 ] || fail "SIGINT during --eval acted on late"
    [ -s "$tmp/ev/qtable.npy" ] && [ ! -e "$tmp/ev/eval.json" ] || fail "table not kept or eval.json written"
    grep -q "interrupted during the evaluation" "$tmp/err" || fail "no message: $(cat "$tmp/err")"
    # Ctrl-C after some episodes never replaces a complete earlier run: it goes to interrupted/.
    expect_exit 0 "$train" --out "$tmp/c" --quiet --no-figures
    cp "$tmp/c/qtable.npy" "$tmp/before.npy"
    "$train" --out "$tmp/c" --quiet --no-figures --max-episodes 100000000 \
      --set train.return_threshold=1e9 >"$tmp/out" 2>"$tmp/err" &
    pid=$!
    sleep 2; kill -INT "$pid"; wait "$pid"; rc=$?
    [ "$rc" -eq 130 ] || fail "exit $rc after SIGINT (wanted 130): $(cat "$tmp/err")"
    cmp -s "$tmp/c/qtable.npy" "$tmp/before.npy" || fail "the complete earlier table was replaced"
    grep -q '"interrupted": true' "$tmp/c/interrupted/summary.json" || fail "no interrupted/ run"
    one_line_error "holds a complete earlier run"
    # A complete run replaces both, the partial one last.
    expect_exit 0 "$train" --out "$tmp/c" --quiet --no-figures --seed 2
    [ ! -e "$tmp/c/interrupted" ] || fail "stale interrupted/ kept" ;;
  sweep_interrupt)
    "$train" --runs 2000 --threads 2 --out "$tmp/i" --quiet >"$tmp/out" 2>"$tmp/err" &
    pid=$!
    sleep 2; kill -INT "$pid"; wait "$pid"; rc=$?
    [ "$rc" -eq 130 ] || fail "exit $rc after SIGINT (wanted 130): $(cat "$tmp/err")"
    finished=$(ls -d "$tmp"/i/run-*/run.json 2>/dev/null | wc -l)
    [ "$finished" -ge 1 ] && [ "$finished" -lt 2000 ] || fail "$finished runs finished"
    [ "$(($(wc -l <"$tmp/i/runs.csv") - 1))" -eq "$finished" ] || fail "runs.csv does not cover the finished runs"
    [ -z "$(find "$tmp/i" -name '*.tmp.*')" ] || fail "half-written files left"
    for d in "$tmp"/i/run-*; do [ -f "$d/run.json" ] || fail "unfinished run folder $d"; done
    # Every program ends on SIGTERM (and Ctrl-C) with 130 and one line, its outputs untouched.
    "$eval" --controller pd --suite gen:2000 --json "$tmp/e.json" >/dev/null 2>"$tmp/err" &
    pid=$!
    sleep 1; kill -TERM "$pid"; wait "$pid"; rc=$?
    [ "$rc" -eq 130 ] || fail "eval: exit $rc after SIGTERM (wanted 130)"
    one_line_error "wallfollow-eval: interrupted"
    [ ! -e "$tmp/e.json" ] || fail "eval wrote its JSON although interrupted" ;;
  figures)
    env -u DISPLAY "$train" --out "$tmp/f" --quiet >/dev/null 2>"$tmp/err" || fail "train: $(cat "$tmp/err")"
    for f in reward.png qtable_evolution.png heatmap.png; do
      [ "$(head -c 8 "$tmp/f/$f" | od -An -tx1 | tr -d ' ')" = "89504e470d0a1a0a" ] || fail "$f is not a PNG"
    done
    [ ! -s "$tmp/err" ] || fail "warnings: $(cat "$tmp/err")"
    expect_exit 0 env -u DISPLAY "$eval" --qtable "$tmp/f/qtable.csv" --map "$src/maps/u_turn.yaml" --out "$tmp/e"
    [ -s "$tmp/e/eval_u_turn.png" ] || fail "eval figure"
    expect_exit 0 env -u DISPLAY "$eval" --qtable "$tmp/f/qtable.csv" --map "$src/maps/u_turn.yaml" --out "$tmp/a" --animate
    [ "$(head -c 6 "$tmp/a/eval_u_turn.gif")" = "GIF89a" ] || fail "no animated GIF"
    grep -q "^wrote $tmp/a/: eval_u_turn.png, eval_u_turn.gif$" "$tmp/out" || fail "where the figures went: $(cat "$tmp/out")"
    # An animation that cannot be written is a failure (exit 1) in one line, and leaves no file.
    mkdir -p "$tmp/a2/eval_u_turn.gif/busy"
    expect_exit 1 env -u DISPLAY "$eval" --qtable "$tmp/f/qtable.csv" --map "$src/maps/u_turn.yaml" --out "$tmp/a2" --animate
    one_line_error "eval_u_turn.gif"
    [ -z "$(find "$tmp/a2" -name '*.tmp.*')" ] || fail "half-written animation left"
    expect_exit 2 "$eval" --qtable "$tmp/f/qtable.csv" --map "$src/maps/u_turn.yaml" --animate; one_line_error "goes with --out"
    expect_exit 0 "$train" --runs 3 --out "$tmp/s" --quiet
    [ -s "$tmp/s/curve.png" ] && [ ! -e "$tmp/s/run-000/heatmap.png" ] || fail "sweep figures"
    expect_exit 0 "$train" --no-figures --out "$tmp/n" --quiet
    [ ! -e "$tmp/n/reward.png" ] || fail "--no-figures wrote figures"
    # A re-run whose figure cannot be written (a 16 KB file size limit stands in for a full disk:
    # qtable_evolution.png needs 30 KB) fails with exit 1 and leaves the earlier run as it was, not
    # its new tables beside the old figures.
    expect_exit 0 env -u DISPLAY "$train" --max-episodes 30 --seed 1 --out "$tmp/fd" --quiet
    cp -r "$tmp/fd" "$tmp/fd0"
    (trap '' XFSZ; ulimit -f 16; exec env -u DISPLAY "$train" --max-episodes 30 --seed 2 --out "$tmp/fd" --quiet) 2>"$tmp/err"
    [ $? -eq 1 ] || fail "a figure that could not be written: not exit 1: $(cat "$tmp/err")"
    one_line_error "qtable_evolution.png"
    for f in "$tmp/fd0"/*; do cmp -s "$f" "$tmp/fd/${f##*/}" || fail "${f##*/} replaced by a failed re-run"; done
    [ -z "$(find "$tmp/fd" -name '.staging-*')" ] || fail "staging folder left" ;;
  figures_without_osmesa)
    # A renderer failure is one warning per figure; the training results still land.
    WALLFOLLOW_OSMESA=libnonexistent-osmesa.so expect_exit 0 "$train" --out "$tmp/f" --quiet
    grep -q "warning: reward.png not written (cannot load libOSMesa" "$tmp/err" || fail "no warning: $(cat "$tmp/err")"
    [ -s "$tmp/f/qtable.npy" ] && [ -s "$tmp/f/summary.json" ] || fail "results missing"
    [ ! -e "$tmp/f/reward.png" ] || fail "a figure was written" ;;
  hostile_round4)
    map="$src/maps/u_turn.yaml"
    # A file-size limit (ulimit -f) fails the write with EFBIG, in one line and exit 1, without
    # SIGXFSZ killing the program mid-write; no temporary or staging folder is left.
    (ulimit -f 2; exec "$train" --map "$map" --max-episodes 3 --out "$tmp/fs" --quiet) 2>"$tmp/err"
    [ $? -eq 1 ] || fail "train under ulimit -f: not exit 1: $(cat "$tmp/err")"
    one_line_error "File too large"
    (ulimit -f 1; exec "$eval" --controller pd --suite gen:9 --json "$tmp/fs.json") >/dev/null 2>"$tmp/err"
    [ $? -eq 1 ] || fail "eval under ulimit -f: not exit 1: $(cat "$tmp/err")"
    one_line_error "File too large"
    [ -z "$(find "$tmp" -name '*.tmp.*' -o -name '.staging-*')" ] || fail "temporaries left"
    # No lock file is left in a results folder.
    expect_exit 0 "$train" --map "$map" --max-episodes 3 --out "$tmp/lk" --quiet --no-figures
    [ ! -e "$tmp/lk/.wallfollow.lock" ] || fail ".wallfollow.lock left behind"
    # A FIFO nobody reads is refused at once; /dev/stdout through a pipe is written.
    mkfifo "$tmp/fifo.json"
    expect_exit 1 timeout 20 "$eval" --controller pd --map "$map" --json "$tmp/fifo.json"
    one_line_error "nobody reads"
    "$eval" --controller pd --map "$map" --json /dev/stdout 2>"$tmp/err" | grep -q '"passed": 1' ||
      fail "--json /dev/stdout into a pipe: $(cat "$tmp/err")"
    # SIGHUP (the terminal closed) ends a program as SIGTERM does: exit 130, one line, no output.
    "$eval" --controller pd --suite gen:2000 --json "$tmp/h.json" >/dev/null 2>"$tmp/err" &
    pid=$!
    sleep 1; kill -HUP "$pid"; wait "$pid"; rc=$?
    [ "$rc" -eq 130 ] || fail "eval: exit $rc after SIGHUP (wanted 130)"
    one_line_error "wallfollow-eval: interrupted"
    [ ! -e "$tmp/h.json" ] || fail "eval wrote its JSON although hung up"
    # A renderer that cannot run is the machine's failure in one line, not an internal error (a
    # GALLIUM_DRIVER other than OSMesa's software ones crashed Mesa).
    GALLIUM_DRIVER=zink expect_exit 1 "$bin/wallfollow-map" "$map" --out "$tmp/m.png"
    one_line_error "GALLIUM_DRIVER=zink"
    WALLFOLLOW_OSMESA=libnonexistent-osmesa.so expect_exit 1 "$bin/wallfollow-map" "$map" --out "$tmp/m.png"
    one_line_error "not drawn (cannot load libOSMesa"
    [ ! -e "$tmp/m.png" ] || fail "a preview was written"
    # wallfollow-bench --json onto its own --map is refused before the work, the map kept.
    cp "$map" "$tmp/bm.yaml"
    expect_exit 2 "$bin/wallfollow-bench" --quick --map "$tmp/bm.yaml" --json "$tmp/bm.yaml"
    one_line_error "would be overwritten"
    cmp -s "$map" "$tmp/bm.yaml" || fail "bench overwrote its --map" ;;
  hostile_round7)
    map="$src/maps/u_turn.yaml"
    # A configuration value checked late (train.suite, a folder read as training starts) or by
    # range is named by the file's line.
    printf 'train:\n  alpha: 0.3\n  suite: 5\n' >"$tmp/s.yaml"
    expect_exit 2 "$train" --config "$tmp/s.yaml" --out "$tmp/o"
    one_line_error "s.yaml:3: train.suite: 5: a readable file"
    printf 'lidar:\n  num_beams: 1000000000\n' >"$tmp/s.yaml"
    expect_exit 2 "$train" --config "$tmp/s.yaml" --out "$tmp/o"
    one_line_error "s.yaml:2: lidar.num_beams: expected at most"
    # A bad --grid leaves no (empty) --out folder.
    expect_exit 2 "$train" --runs 1 --grid train.alpha= --out "$tmp/o"
    one_line_error "--grid"
    # An evaluation map without tasks is refused, as wallfollow-eval refuses it (it evaluated
    # nothing, exit 0, no eval.json).
    printf 'walls:\n  - points: [[0, 0], [5, 0]]\n' >"$tmp/lone.yaml"
    expect_exit 2 "$train" --max-episodes 2 --eval-maps "$tmp/lone.yaml" --out "$tmp/o"
    one_line_error "lone.yaml: tasks: a map to evaluate on needs tasks:"
    [ ! -e "$tmp/o" ] || fail "a refused run left its --out folder"
    # Outputs that could never be written are refused before the work: --json onto the --out
    # folder, a file name longer than the file system takes (bench printed its table first).
    expect_exit 2 "$eval" --controller pd --map "$map" --out "$tmp/r" --json "$tmp/r"
    one_line_error "--json: a file other than the --out folder"
    long=$(printf 'x%.0s' $(seq 300))
    expect_exit 2 "$eval" --controller pd --map "$map" --json "$tmp/$long"
    one_line_error "--json: a file name of at most"
    [ ! -s "$tmp/out" ] || fail "eval ran before refusing its --json"
    expect_exit 2 "$bin/wallfollow-bench" --quick --scene largemaze --no-import --json "$tmp/$long"
    one_line_error "a file name of at most"
    # A map with no room 0.3 m from its walls (a lone wall) drew the bench's poses for ever.
    expect_exit 2 timeout 20 "$bin/wallfollow-bench" --quick --scene largemaze --no-import --map "$tmp/lone.yaml"
    one_line_error "lone.yaml: a map with free space 0.3 m from every wall"
    [ -z "$(ls "$tmp" | grep -v -e '\.yaml$' -e '^train-report$' -e '^out$' -e '^err$')" ] ||
      fail "refused runs left files: $(ls "$tmp")" ;;
  hostile_round8)
    # An output onto a ROS map's image (an input the YAML names) is refused before the work, by
    # every program; the image is left as it was (eval --json m.pgm replaced it with JSON).
    printf 'P5\n20 20\n255\n' >"$tmp/m.pgm"
    head -c 400 /dev/zero | tr '\0' '\376' >>"$tmp/m.pgm"
    printf 'image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n' >"$tmp/m.yaml"
    cp "$tmp/m.pgm" "$tmp/m.pgm.orig"
    expect_exit 2 "$eval" --controller pd --map "$tmp/m.yaml" --start 1,1,0 --goal 1.5,1.5,0.2 --json "$tmp/m.pgm"
    one_line_error "--json: a file other than the input"
    expect_exit 2 "$eval" --controller pd --map "$tmp/m.yaml" --start 1,1,0 --goal 1.5,1.5,0.2 --log "$tmp/./m.pgm"
    one_line_error "--log: a file other than the input"
    expect_exit 2 "$eval" --controller pd --suite "$tmp/m.yaml" --json "$tmp/m.pgm"
    one_line_error "--json: a file other than the input"
    expect_exit 2 "$bin/wallfollow-bench" --quick --scene largemaze --no-import --map "$tmp/m.yaml" --json "$tmp/m.pgm"
    one_line_error "--json: a file other than the input"
    expect_exit 2 "$bin/wallfollow-map" "$tmp/m.yaml" --out "$tmp/m.pgm"
    one_line_error "--out: a file other than the input"
    mkdir "$tmp/run"; cp "$tmp/m.pgm" "$tmp/run/summary.json"
    sed 's/m.pgm/summary.json/' "$tmp/m.yaml" >"$tmp/run/m.yaml"
    expect_exit 2 "$train" --map "$tmp/run/m.yaml" --out "$tmp/run" --max-episodes 1
    one_line_error "a map or map image outside the files the run writes"
    cmp -s "$tmp/m.pgm" "$tmp/m.pgm.orig" && cmp -s "$tmp/run/summary.json" "$tmp/m.pgm.orig" ||
      fail "a map's image was overwritten"
    # A figure of --out onto an input (a map whose image is eval_<task>.png, drawn into its own
    # folder) is refused before any task; a refused evaluation leaves no --out folder (it was made
    # before the table, map or task was read).
    mkdir "$tmp/fig"; cp "$tmp/m.pgm" "$tmp/fig/eval_t.png"
    sed 's/m.pgm/eval_t.png/' "$tmp/m.yaml" >"$tmp/fig/f.yaml"
    printf 'tasks:\n  - {name: t, start: [1, 1, 0], goal: [1.5, 1.5, 0.2], time_limit: 2}\n' >>"$tmp/fig/f.yaml"
    expect_exit 2 "$eval" --controller pd --map "$tmp/fig/f.yaml" --out "$tmp/fig"
    one_line_error "--out: a folder whose figure"
    cmp -s "$tmp/fig/eval_t.png" "$tmp/m.pgm.orig" || fail "the map's image was overwritten by a figure"
    expect_exit 2 "$eval" --qtable "$tmp/nope.csv" --map "$src/maps/u_turn.yaml" --out "$tmp/nd/sub"
    one_line_error "nope.csv"
    expect_exit 2 "$eval" --controller pd --map "$src/maps/u_turn.yaml" --task nosuch --out "$tmp/nd/sub"
    one_line_error "--task"
    [ ! -e "$tmp/nd" ] || fail "a refused evaluation left its --out folder"
    # A flag the mode ignores is refused: a suite's --log (nothing was logged, exit 0), --train
    # with a scene the recipe does not train on, a merge's training flags, --quiet with --progress.
    expect_exit 2 "$eval" --controller pd --suite gen:1 --log "$tmp/l.csv"
    one_line_error "no --task, --start, --goal, --out or --log with a suite"
    expect_exit 2 "$bin/wallfollow-bench" --scene rosgrid --train --quick
    one_line_error "--train: goes with --scene largemaze or all"
    for f in "--threads 2" "--robot triton" "--spawn origin" --validate-on-map; do
      # shellcheck disable=SC2086
      expect_exit 2 "$train_default" --merge --out "$tmp/mg" $f "$tmp/t"
      one_line_error "--merge: only --out, --no-figures"
    done
    expect_exit 2 "$train" --quiet --progress --out "$tmp/o"; one_line_error "either --quiet or --progress"
    [ ! -e "$tmp/l.csv" ] && [ ! -e "$tmp/mg" ] || fail "a refused run left its output"
    # A suite spec too long for a path is named by its field (it named only the path).
    expect_exit 2 "$train" --set "train.suite=$(printf 'a/%.0s' $(seq 3000))" --out "$tmp/o"
    one_line_error "train.suite"
    # '-' names no file: it is standard output to most programs (a file named '-' appeared).
    expect_exit 2 "$eval" --controller pd --map "$src/maps/u_turn.yaml" --json -
    one_line_error "'-' is not standard output here"
    expect_exit 2 "$bin/wallfollow-map" "$src/maps/u_turn.yaml" --out -
    one_line_error "'-' is not standard output here"
    [ ! -e ./- ] && [ ! -e "$tmp/-" ] || fail "a file named - was written"
    # An integer beyond the field's range is named as an integer, as the file wrote it (a policy's
    # 18446744073709551617 was quoted as 1.8446744073709552e+19, 2^63 - 1 "expected an integer").
    expect_exit 0 "$train" --max-episodes 2 --out "$tmp/t" --no-figures --quiet
    sed 's/"lidar.num_beams": 360/"lidar.num_beams": 18446744073709551617/' "$tmp/t/policy.json" >"$tmp/big.json"
    expect_exit 2 "$eval" --qtable "$tmp/big.json" --map "$src/maps/u_turn.yaml"
    one_line_error "lidar.num_beams: expected an integer from -1000000000 to 1000000000, got '18446744073709551617'"
    sed 's/"version": 1/"version": 18446744073709551617/' "$tmp/t/policy.json" >"$tmp/big.json"
    expect_exit 2 "$eval" --qtable "$tmp/big.json" --map "$src/maps/u_turn.yaml"
    one_line_error "version: expected 1, found 18446744073709551617"
    expect_exit 2 "$train" --set lidar.num_beams=9223372036854775807 --out "$tmp/o"
    one_line_error "expected an integer from -1000000000 to 1000000000, got '9223372036854775807'"
    # scripts/rule_table.py: a usage line, not a traceback; the table written whole through a
    # rename, or to standard output with '-'; one line and exit 2 for a bad path, 1 for a full disk.
    rule="$src/scripts/rule_table.py" py=/usr/bin/python3
    [ -x "$py" ] || py=python3
    expect_exit 2 "$py" "$rule"; one_line_error "rule_table.py: no output file: usage"
    expect_exit 2 "$py" "$rule" "$tmp/a.csv" "$tmp/b.csv"; one_line_error "unexpected arguments"
    expect_exit 2 "$py" "$rule" "$tmp"; one_line_error "rule_table.py: $tmp: cannot write"
    expect_exit 2 "$py" "$rule" "$tmp/nodir/r.csv"; one_line_error "is not one"
    expect_exit 1 "$py" "$rule" /dev/full; one_line_error "No space left on device"
    expect_exit 0 "$py" "$rule" "$tmp/r.csv"
    expect_exit 0 "$py" "$rule" -
    cmp -s "$tmp/out" "$tmp/r.csv" || fail "rule_table.py - differs from the file it writes"
    [ "$(wc -l <"$tmp/r.csv")" -eq 82 ] || fail "rule table of $(wc -l <"$tmp/r.csv") lines"
    expect_exit 0 "$eval" --qtable "$tmp/r.csv" --map "$src/maps/u_turn.yaml"
    expect_exit 1 "$py" "$src/scripts/study_table.py"; one_line_error "study_table.py: usage"
    [ -z "$(ls -A "$tmp" | grep -e '\.tmp\.' -e '^-$')" ] || fail "left: $(ls -A "$tmp")" ;;
  hostile_round9)
    py=/usr/bin/python3
    [ -x "$py" ] || py=python3
    ros='resolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n'
    # A grid whose content would make the import run for minutes into gigabytes is refused by its
    # image: more runs of occupied cells than despeckling may label (a noisy 16384 x 16384 image
    # needed tens of GB), or more boxes than the physics may hold (2048 x 2048 of noise took 9.5 s
    # and 620 MB, 4096 x 4096 over a minute).
    "$py" -c "
import sys
open(sys.argv[1], 'wb').write(b'P5\n4096 2048\n255\n' + b'\x00\xfe' * (2048 * 2048))
open(sys.argv[2], 'wb').write(b'P5\n2600 2600\n255\n' + ((b'\x00\x00\x00\xfe' * 650) * 3 + b'\xfe' * 2600) * 650)
" "$tmp/stripes.pgm" "$tmp/blocks.pgm"
    printf "image: stripes.pgm\n$ros" >"$tmp/stripes.yaml"
    printf "image: blocks.pgm\n$ros" >"$tmp/blocks.yaml"
    expect_exit 2 "$bin/wallfollow-map" "$tmp/stripes.yaml"
    one_line_error "stripes.yaml:1: image: stripes.pgm: an occupancy grid of at most 4,000,000 runs"
    expect_exit 2 "$eval" --controller pd --map "$tmp/blocks.yaml" --start 0.1,0.1,0 --goal 1,1,0.2
    one_line_error "blocks.yaml:1: image: blocks.pgm: an occupancy grid of at most 400,000 solid boxes"
    # A raster beyond 256 MB of samples (16-bit or colour at the largest size, read whole, took the
    # import past 1 GB) is refused from its header; so is a maxval glued to the raster or
    # followed by more digits ("255.0" was read as 255 with every row shifted by two bytes).
    printf 'P5\n16384 16384\n65535\n\0\0' >"$tmp/m16.pgm"; printf "image: m16.pgm\n$ros" >"$tmp/m16.yaml"
    expect_exit 2 "$bin/wallfollow-map" "$tmp/m16.yaml"
    one_line_error "m16.pgm: a PGM raster of at most 268435456 bytes, but 16384 x 16384 pixels of 2 bytes"
    { printf 'P5\n20 20\n255.0\n'; head -c 400 /dev/zero | tr '\0' '\376'; } >"$tmp/mf.pgm"
    printf "image: mf.pgm\n$ros" >"$tmp/mf.yaml"
    expect_exit 2 "$bin/wallfollow-map" "$tmp/mf.yaml"
    one_line_error "mf.pgm: a PGM maxval followed by one whitespace byte, got .x2e after 255"
    # A text file (YAML, JSON, CSV) beyond 4 MiB is refused before it is parsed (yaml-cpp held
    # about 60 bytes a byte: a 15 MB configuration took 970 MB).
    { printf 'train:\n  alpha: 0.3\n'; head -c 4200000 /dev/zero | tr '\0' '#'; echo; } >"$tmp/big.yaml"
    expect_exit 2 "$train" --config "$tmp/big.yaml" --out "$tmp/o"
    one_line_error "big.yaml: a file of at most 4 MiB (4194304 bytes), but it has 4200021 bytes"
    # Counts that allocate per unit are bounded: train.repair_draws 1e9 ended in std::bad_alloc,
    # train.repair_window 1e9 took 1.9 GB; a building of more than 10,000 cells a side (500 m at
    # 0.01 m was an internal error, 200 m at 0.01 m over a minute and 1.2 GB).
    expect_exit 2 "$train" --set train.repair_draws=1000000 --out "$tmp/o"
    one_line_error "train.repair_draws: expected at most 1000 runs per course"
    expect_exit 2 "$train" --set train.repair_window=1000000000 --out "$tmp/o"
    one_line_error "train.repair_window: expected at most 100000 steps"
    expect_exit 2 "$bin/wallfollow-gen" --out "$tmp/g" --building 500 --resolution 0.01
    one_line_error "--resolution: at most 10000 cells a side, so at least 0.05 m for a 500 m building"
    [ ! -e "$tmp/o" ] && [ ! -e "$tmp/g" ] || fail "a refused run left its output"
    # scripts/real-maps-table: JSON nested deeper than Python recurses is one line, not a
    # traceback; --help is its usage, not a file name.
    "$py" -c "import sys; open(sys.argv[1], 'w').write('[' * 100000 + ']' * 100000)" "$tmp/deep.json"
    expect_exit 2 "$py" "$src/scripts/real-maps-table" "$tmp/deep.json"
    one_line_error "real-maps-table: $tmp/deep.json: a wallfollow-bench JSON"
    expect_exit 0 "$py" "$src/scripts/real-maps-table" --help
    [ -z "$(ls -A "$tmp" | grep -e '\.tmp\.')" ] || fail "left: $(ls -A "$tmp")" ;;
  *) fail "unknown case $case_name" ;;
esac
echo "PASS: $case_name"
