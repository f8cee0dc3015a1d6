#!/usr/bin/env bash
# autodrone-sweep as a user runs it, locally: a run that crashes is recorded
# with its exit and log while the others go on; --resume runs only what has
# no whole report; every known metric is found in a real report; a bad sweep
# file and a value that makes a bad scenario stop before anything runs.
#   sweep_cli_test.sh BIN_DIR SOURCE_DIR WORK
set -u
BIN=$1 SRC=$2 WORK=$3
rm -rf "$WORK" && mkdir -p "$WORK"
fail() { echo "FAIL: $*" >&2; exit 1; }
metrics="orders, delivered, rejected, pending, collisions, separation_losses, failures, injected_failures, deliveries_per_hour, utilisation, on_time_rate, energy_wh, energy_wh_per_delivery, greedy_ratio_mean, greedy_ratio_max, greedy_ratio_p50, greedy_ratio_p95, sim_time_s, steps, wall_time_s, real_time_factor, peak_memory_mb, planner.calls, planner.us_p50, planner.us_p99"
cat >"$WORK/study.yaml" <<YAML
base: $SRC/scenarios/delivery/small-city.yaml
vary:
  bases[0].drones: [1, 2]
  layer_choice: [fewest_cells, shortest]
seeds: [2, 3]
metrics: [$metrics]
YAML
# A server that crashes on one run, as a bug would.
cat >"$WORK/crashy-server" <<SH
#!/usr/bin/env bash
case "\$*" in *"drones=2_layer_choice=shortest_seed=3.yaml"*) echo "about to crash"; kill -SEGV \$\$ ;; esac
exec "$BIN/autodrone-server" "\$@"
SH
chmod +x "$WORK/crashy-server"

rc=0; "$BIN/autodrone-sweep" run "$WORK/study.yaml" --out "$WORK/out" --jobs 2 --server "$WORK/crashy-server" >"$WORK/run1.out" 2>&1 || rc=$?
[ $rc -eq 1 ] || fail "a crashed run: exit $rc, expected 1: $(cat "$WORK/run1.out")"
ls "$WORK/out/runs/"*.yaml | wc -l | grep -qx 8 || fail "expected 8 run files"
crashed="$WORK/out/runs/bases0.drones=2_layer_choice=shortest_seed=3"
grep -qx "signal 11 .*" "$crashed.exit" || fail "the crash is not recorded: $(cat "$crashed.exit" 2>&1)"
grep -q "about to crash" "$crashed.log" || fail "the crashed run's log is not kept"
rc=0; "$BIN/autodrone-sweep" status "$WORK/out" >"$WORK/status1.out" || rc=$?
[ $rc -eq 1 ] || fail "status with a failed run: exit $rc"
grep -q "8 runs: 7 done, 0 expect failed, 1 failed, 0 pending" "$WORK/status1.out" || fail "status: $(cat "$WORK/status1.out")"
grep -q "failed: bases0.drones=2_layer_choice=shortest_seed=3 (signal 11)" "$WORK/status1.out" || fail "status does not name the failed run"
# Every metric column of a run that ended has a number: the metric names match the report.
awk -F, 'NR > 1 && $6 == "done" { for (i = 7; i <= NF; ++i) if ($i == "") { print "empty column " i " in: " $0; bad = 1 } } END { exit bad }' \
  "$WORK/out/runs.csv" || fail "runs.csv has a metric missing from a report"
[ "$(wc -l <"$WORK/out/runs.csv")" -eq 9 ] || fail "runs.csv: expected a header and 8 rows"
[ "$(wc -l <"$WORK/out/summary.csv")" -eq 5 ] || fail "summary.csv: expected a header and 4 points"
[ -s "$WORK/out/delivered-vs-bases0_drones.svg" ] && [ -s "$WORK/out/delivered-vs-bases0_drones.png" ] || fail "no plot"

# --resume: only the crashed run runs again (with the real server now).
before=$(stat -c %Y "$WORK/out/runs/bases0.drones=1_layer_choice=fewest_cells_seed=2.report.json")
sleep 1.1
rc=0; "$BIN/autodrone-sweep" run "$WORK/study.yaml" --out "$WORK/out" --resume --quiet >"$WORK/run2.out" 2>&1 || rc=$?
[ $rc -eq 0 ] || fail "resume: exit $rc: $(cat "$WORK/run2.out")"
grep -q "8 runs in .*, 1 to do (the others have whole reports)" "$WORK/run2.out" || fail "resume did not skip the whole runs: $(cat "$WORK/run2.out")"
[ "$(stat -c %Y "$WORK/out/runs/bases0.drones=1_layer_choice=fewest_cells_seed=2.report.json")" = "$before" ] || fail "resume ran a whole run again"
"$BIN/autodrone-sweep" status "$WORK/out" | grep -q "8 runs: 8 done" || fail "after resume: $("$BIN/autodrone-sweep" status "$WORK/out")"
# The same run in another sweep gives the same event log.
"$BIN/autodrone-server" --scenario "$crashed.yaml" --no-dds --fast --quiet --until-done --events "$WORK/direct.jsonl" >/dev/null
cmp -s "$WORK/direct.jsonl" "$crashed.events.jsonl" || fail "a run's event log differs from the same scenario run directly"

# Bad input: nothing runs.
printf 'base: %s\nvary:\n  bases[0].drones: [1, -1]\n' "$SRC/scenarios/delivery/small-city.yaml" >"$WORK/bad-value.yaml"
rc=0; "$BIN/autodrone-sweep" run "$WORK/bad-value.yaml" --out "$WORK/bad" >"$WORK/bad.out" 2>&1 || rc=$?
[ $rc -eq 2 ] || fail "a bad value: exit $rc"
grep -q "bad-value.yaml:3:3: vary.bases\[0\].drones: the value -1 makes a bad scenario: .*bases\[0\].drones" "$WORK/bad.out" || fail "bad value: $(cat "$WORK/bad.out")"
[ ! -e "$WORK/bad/sweep.json" ] && [ -z "$(ls -A "$WORK/bad/runs" 2>/dev/null)" ] || fail "a bad sweep wrote runs"
printf 'base: x.yaml\nvary: {layers: [[30]]}\nmetrix: [delivered]\n' >"$WORK/bad-field.yaml"
rc=0; "$BIN/autodrone-sweep" run "$WORK/bad-field.yaml" --out "$WORK/bad2" >"$WORK/bad2.out" 2>&1 || rc=$?
[ $rc -eq 2 ] && grep -q "bad-field.yaml:3:1: metrix: unknown field" "$WORK/bad2.out" || fail "bad field: exit $rc: $(cat "$WORK/bad2.out")"
rc=0; "$BIN/autodrone-sweep" status "$WORK/nowhere" >"$WORK/bad3.out" 2>&1 || rc=$?
[ $rc -eq 2 ] && grep -q "sweep.json: cannot read" "$WORK/bad3.out" || fail "status of no sweep: exit $rc: $(cat "$WORK/bad3.out")"
echo "sweep cli: ok"
