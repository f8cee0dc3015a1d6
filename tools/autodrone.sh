#!/usr/bin/env bash
# AutoDrone's one entry point for a fresh Debian 12 machine.
#   tools/autodrone.sh run    install what is missing, build, run the default scenario
#   tools/autodrone.sh test   install what is missing, build (CI preset), run every test
#   tools/autodrone.sh bench  install, build, run the benchmarks (figures, CSV, SVG in build/bench/)
#   tools/autodrone.sh fuzz [SECONDS [RUNS]]  build the libFuzzer targets with clang and run each for SECONDS
#                      (default 3600) or RUNS executions; AUTODRONE_FUZZ_TARGETS picks targets
#   tools/autodrone.sh pki OUT [--protection encrypt|sign|none]  a development DDS Security PKI (tools/make_pki.sh)
set -euo pipefail
cd "$(dirname "$0")/.."

# What the build uses, and nothing else (CMakeLists.txt finds each).
PACKAGES=(cmake ninja-build g++ libeigen3-dev libbox2d-dev cyclonedds-dev cyclonedds-tools
          libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libgtest-dev libstb-dev libboost-dev openssl)
# The browser tests: Debian's chromium, and Node.js with npm for playwright-core.
BROWSER_PACKAGES=(chromium nodejs)
# The sweep test on a real Slurm: slurmctld, slurmd and the client commands, and munge.
SLURM_PACKAGES=(slurm-wlm munge)

install_missing() {
  local missing=()
  for p in "${PACKAGES[@]}" "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if ((${#missing[@]})); then
    echo "== installing: ${missing[*]}"
    local sudo=""
    [ "$(id -u)" -eq 0 ] || sudo="sudo"
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
  fi
}

# npm ships with some Node.js builds (NodeSource's) and apart in Debian's: install it only when missing.
install_browser_tests() {
  install_missing "${BROWSER_PACKAGES[@]}"
  if ! command -v npm >/dev/null; then
    local sudo=""
    [ "$(id -u)" -eq 0 ] || sudo="sudo"
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends npm
  fi
  echo "== npm ci (tests/js: playwright-core, as locked)"
  (cd tests/js && npm ci --no-audit --no-fund --loglevel=error)
}

build() {
  local preset=$1
  echo "== configure + build ($preset)"
  cmake --preset "$preset" >/dev/null
  cmake --build --preset "$preset" -j "$(nproc)"
}

# run_fuzzers SECONDS [RUNS]: the regression inputs first, then each target
# until SECONDS have passed or RUNS inputs have run (default: no limit), on its
# corpus in build/fuzz/corpus (seeded from tests/fuzz/corpus and kept between
# campaigns, so a later campaign goes on where one stopped); exit 1 if any
# target finds something. AUTODRONE_FUZZ_TARGETS="a b" picks targets. Each
# target's run is appended to build/fuzz/campaign.tsv (date, commit, target,
# executions, seconds, result): the campaign's record across runs.
FUZZ_TARGETS=(movingai_map ascii_grid scen polygon scenario png_map request planner)
run_fuzzers() {
  local secs=$1 runs=${2:-0} failed=0
  local targets=(${AUTODRONE_FUZZ_TARGETS:-${FUZZ_TARGETS[@]}})
  local commit
  commit=$(git rev-parse --short HEAD 2>/dev/null || echo unknown)
  git diff --quiet HEAD 2>/dev/null || commit="$commit+changes"
  mkdir -p build/fuzz/corpus build/fuzz/findings
  for t in "${targets[@]}"; do
    local bin=build/fuzz/bin/fuzz-$t corpus=build/fuzz/corpus/$t
    [ -x "$bin" ] || { echo "FAIL fuzz-$t: no such target (known: ${FUZZ_TARGETS[*]})"; failed=1; continue; }
    if [ -d "tests/fuzz/regressions/$t" ] && ls "tests/fuzz/regressions/$t"/* >/dev/null 2>&1; then
      "$bin" -runs=1 "tests/fuzz/regressions/$t"/* >build/fuzz/$t-regressions.log 2>&1 || { echo "FAIL fuzz-$t: a regression input crashes again (build/fuzz/$t-regressions.log)"; failed=1; }
    fi
    mkdir -p "$corpus"
    cp -n tests/fuzz/corpus/$t/* "$corpus"/ 2>/dev/null || true
    local flags=() limit=()
    [ "$t" = scenario ] && flags=(-dict=tests/fuzz/scenario.dict)
    # The request target keeps one world across inputs, so every input ends
    # with more allocations than frees and libFuzzer would run a whole leak
    # scan after each (a third of its time, finding nothing). Leaks are still
    # checked when the run ends.
    # ... and each request in an input steps that world: inputs of at most 512
    # bytes (a dozen requests) keep an execution short.
    local max_len=8192
    [ "$t" = request ] && flags=(-detect_leaks=0) max_len=512
    [ "$runs" -gt 0 ] && limit=(-runs="$runs")
    local t0=$SECONDS result
    if "$bin" "$corpus" "${flags[@]}" "${limit[@]}" -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 -max_len="$max_len" \
         -print_final_stats=1 -artifact_prefix=build/fuzz/findings/$t- >build/fuzz/$t.log 2>&1; then
      result=clean
    elif grep -q "libFuzzer: run interrupted" build/fuzz/$t.log; then
      result=interrupted  # Ctrl-C or a signal: nothing found, but not a whole run
      failed=1
    else
      result=FOUND
      failed=1
    fi
    local n
    n=$(sed -nE 's/^stat::number_of_executed_units: *([0-9]+)/\1/p' build/fuzz/$t.log)
    printf "%s\t%s\t%s\t%s\t%s\t%s\n" "$(date -u +%FT%TZ)" "$commit" "$t" "${n:-0}" "$((SECONDS - t0))" "$result" >>build/fuzz/campaign.tsv
    if [ "$result" = clean ]; then
      printf "   fuzz-%-13s %12s executions in %s s, nothing found\n" "$t" "${n:-0}" "$((SECONDS - t0))"
    elif [ "$result" = interrupted ]; then
      echo "FAIL fuzz-$t was interrupted after ${n:-0} executions (nothing found until then): build/fuzz/$t.log"
    else
      echo "FAIL fuzz-$t found something: build/fuzz/$t.log, build/fuzz/findings/$t-*"
    fi
  done
  return $failed
}

# fuzz SECONDS [RUNS]: install clang, build the fuzz preset, run every target.
fuzz() {
  install_missing clang libclang-rt-14-dev
  echo "== configure + build (fuzz: clang, libFuzzer, ASan + UBSan)"
  cmake --preset fuzz >/dev/null
  cmake --build --preset fuzz -j "$(nproc)"
  echo "== fuzzing, $1 s a target${2:+ or $2 executions, whichever comes first}"
  run_fuzzers "$@"
}

cmd=${1:-run}
case "$cmd" in
  run)
    install_missing
    build dev
    mkdir -p build/out
    # The live view serves on 127.0.0.1 only; another port if 8080 is taken.
    export CYCLONEDDS_URI=${CYCLONEDDS_URI:-file://$PWD/idl/cyclonedds.xml}
    build/bin/autodrone-view --port "${AUTODRONE_VIEW_PORT:-8080}" >build/out/view.out 2>&1 &
    view=$!
    trap 'kill $view 2>/dev/null || true' EXIT
    sleep 0.5
    if ! kill -0 $view 2>/dev/null; then
      build/bin/autodrone-view --port 0 >build/out/view.out 2>&1 &
      view=$!
      sleep 0.5
    fi
    url=$(grep -o 'http://127.0.0.1:[0-9]*/' build/out/view.out || echo "(the view did not start: see build/out/view.out)")
    speed=${AUTODRONE_SPEED:-50}
    pace=(--speed "$speed") pace_text="at ${speed}x real time"
    [ "$speed" = 0 ] && pace=(--fast) pace_text="as fast as it goes"
    echo "== the default scenario, streamed over DDS on loopback (domain 0): scenarios/delivery/city.yaml, $pace_text"
    echo "   watch it live: open $url in a browser (click the map to order a delivery; pause, step and speed in the panel)"
    echo "   (AUTODRONE_SPEED=0 runs it as fast as it goes; report, events and a picture of the run land in build/out/)"
    build/bin/autodrone-server --scenario scenarios/delivery/city.yaml "${pace[@]}" --until-done \
      --report build/out/city.report.json --events build/out/city.events.jsonl --render build/out/city.svg --render build/out/city.png
    echo "== the run as a picture: build/out/city.svg and build/out/city.png"
    echo "== the planner on the paper's Fig. 3(a) layout (SVG: build/out/fig3a.svg)"
    build/bin/autodrone-plan --map scenarios/maps/paper/fig3a.txt --cell-size 3 --from 0,0 --to 18,12 \
      --method paper --svg build/out/fig3a.svg
    ;;
  test)
    install_missing "${SLURM_PACKAGES[@]}"
    install_browser_tests
    build ci
    echo "== tests"
    (cd build/ci && ctest --output-on-failure -j "$(nproc)" --timeout 900)
    echo "== scenarios (build/ci/tests/scenario-summary.md)"
    cat build/ci/tests/scenario-summary.md
    if [ "${AUTODRONE_SKIP_ASAN:-0}" != 1 ]; then
      build asan
      echo "== tests under ASan + UBSan"
      (cd build/asan && ctest --output-on-failure -j "$(nproc)" --timeout 1800 -L 'planner|sim|dds|small' -LE 'pace|browser|tls')
    fi
    # A short run of every fuzz target (the long campaign: tools/autodrone.sh fuzz).
    [ "${AUTODRONE_SKIP_FUZZ:-0}" = 1 ] || fuzz "${AUTODRONE_FUZZ_SECONDS:-10}"
    ;;
  bench)
    install_missing
    install_browser_tests
    build dev
    mkdir -p build/bench
    build/bin/autodrone-bench-planner --out build/bench
    build/bin/autodrone-bench-sim --out build/bench
    build/bin/autodrone-bench-memory --out build/bench
    build/bin/autodrone-bench-altitude --csv build/bench/altitude.csv
    build/bin/autodrone-bench-dds --out build/bench
    build/bin/autodrone-bench-journal --dir build/bench
    build/bin/autodrone-bench-soak --out build/bench
    bash bench/view_bench.sh build/bin build/bench
    ;;
  fuzz)
    fuzz "${2:-3600}" ${3:+"$3"}
    ;;
  pki)
    command -v openssl >/dev/null || install_missing openssl
    bash tools/make_pki.sh "${2:?usage: tools/autodrone.sh pki OUT [--protection encrypt|sign|none]}" "${@:3}"
    ;;
  *)
    echo "usage: tools/autodrone.sh run|test|bench|fuzz [SECONDS [RUNS]]|pki OUT" >&2
    exit 2
    ;;
esac
