#!/usr/bin/env bash
# AutoDrone's one entry point for a fresh Debian 12 machine.
#   tools/autodrone.sh run    install what is missing, build, run the default scenario
#   tools/autodrone.sh test   install what is missing, build (CI preset), run every test
#   tools/autodrone.sh bench  install, build, run the benchmarks (figures, CSV, SVG in build/bench/)
set -euo pipefail
cd "$(dirname "$0")/.."

# What the build uses, and nothing else (CMakeLists.txt finds each).
PACKAGES=(cmake ninja-build g++ libeigen3-dev libbox2d-dev cyclonedds-dev cyclonedds-tools
          libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libgtest-dev libstb-dev)

install_missing() {
  local missing=()
  for p in "${PACKAGES[@]}"; do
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

build() {
  local preset=$1
  echo "== configure + build ($preset)"
  cmake --preset "$preset" >/dev/null
  cmake --build --preset "$preset" -j "$(nproc)"
}

cmd=${1:-run}
case "$cmd" in
  run)
    install_missing
    build dev
    mkdir -p build/out
    echo "== the default scenario, streamed over DDS on loopback (domain 0): scenarios/delivery/city.yaml"
    echo "   (report and events in build/out/; to watch it live: build/bin/autodrone-server --scenario scenarios/delivery/city.yaml --speed 20 & build/bin/autodrone-top)"
    build/bin/autodrone-server --scenario scenarios/delivery/city.yaml --fast --until-done \
      --report build/out/city.report.json --events build/out/city.events.jsonl
    echo "== the planner on the paper's Fig. 3(a) layout (SVG: build/out/fig3a.svg)"
    build/bin/autodrone-plan --map scenarios/maps/paper/fig3a.txt --cell-size 3 --from 0,0 --to 18,12 \
      --method paper --svg build/out/fig3a.svg
    ;;
  test)
    install_missing
    build ci
    echo "== tests"
    (cd build/ci && ctest --output-on-failure -j "$(nproc)" --timeout 900)
    echo "== scenarios (build/ci/tests/scenario-summary.md)"
    cat build/ci/tests/scenario-summary.md
    if [ "${AUTODRONE_SKIP_ASAN:-0}" != 1 ]; then
      build asan
      echo "== tests under ASan + UBSan"
      (cd build/asan && ctest --output-on-failure -j "$(nproc)" --timeout 1800 -L 'planner|sim|dds|small' -LE pace)
    fi
    ;;
  bench)
    install_missing
    build dev
    mkdir -p build/bench
    build/bin/autodrone-bench-planner --out build/bench
    build/bin/autodrone-bench-sim --out build/bench
    build/bin/autodrone-bench-memory --out build/bench
    build/bin/autodrone-bench-altitude --csv build/bench/altitude.csv
    build/bin/autodrone-bench-dds --out build/bench
    ;;
  *)
    echo "usage: tools/autodrone.sh run|test|bench" >&2
    exit 2
    ;;
esac
