#!/usr/bin/env bash
# Builds the libFuzzer targets (clang-14, ASan + UBSan) and runs each for a time or a number of
# executions, growing a working corpus seeded from fuzz/corpus/ and fuzz/regressions/. Writes one log
# per target and summary.csv (target, executions, wall time, corpus size, coverage) to the output
# folder; exits 1 when any target found something (its reproducer is in OUT/artifacts/TARGET/).
#
#   fuzz/run.sh [--time SECONDS | --runs N] [--out DIR] [--build DIR] [--no-build] [TARGET...]
#
# Defaults: --time 20 (the CI smoke), --out build-fuzz/runs/latest, every target. The campaign of
# fuzz/README.md is `nice -n 10 fuzz/run.sh --runs 1000000 --out build-fuzz/runs/campaign`.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${here}/build-fuzz"
out=""
limit=(-max_total_time=20)
do_build=1
targets=()
while (($#)); do
  case "$1" in
    --time) limit=(-max_total_time="$2"); shift 2 ;;
    --runs) limit=(-runs="$2"); shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --build) build="$2"; shift 2 ;;
    --no-build) do_build=0; shift ;;
    -h|--help) sed -n '2,11p' "$0"; exit 0 ;;
    *) targets+=("$1"); shift ;;
  esac
done
out="${out:-${build}/runs/latest}"
all=(movingai_map movingai_scen movingai_3dmap movingai_3dscen octomap_bt scenario_json delivery_json
     trajectory_json cvrplib_vrp cvrplib_sol solomon cli_options)
((${#targets[@]})) || targets=("${all[@]}")

if ((do_build)); then
  if ! command -v clang++-14 >/dev/null; then
    echo "fuzz/run.sh: clang++-14 not found (scripts/setup.sh installs clang-14 and libclang-rt-14-dev)" >&2
    exit 2
  fi
  cmake -S "${here}" -B "${build}" -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DGMAPONET_BUILD_FUZZERS=ON -DGMAPONET_BUILD_TESTS=OFF >/dev/null
  cmake --build "${build}" --parallel "$(nproc 2>/dev/null || echo 2)" \
    --target $(printf '%s_fuzzer ' "${targets[@]}") >/dev/null
fi

dict_of() {
  case "$1" in
    movingai_*) echo movingai ;;
    *_json) echo json ;;
    cvrplib_*) echo cvrplib ;;
    octomap_bt) echo octomap ;;
    *) echo "$1" ;;
  esac
}

mkdir -p "${out}"
summary="${out}/summary.csv"
echo "target,executions,wall_s,corpus_files,coverage_edges,features,peak_rss_mb,findings" >"${summary}"
status=0
for t in "${targets[@]}"; do
  corpus="${out}/corpus/${t}"
  artifacts="${out}/artifacts/${t}/"
  mkdir -p "${corpus}" "${artifacts}"
  cp -n "${here}/fuzz/corpus/${t}/"* "${corpus}/" 2>/dev/null || true
  [[ -d "${here}/fuzz/regressions/${t}" ]] && cp -n "${here}/fuzz/regressions/${t}/"* "${corpus}/" 2>/dev/null || true
  log="${out}/${t}.log"
  start=$(date +%s.%N)
  set +e
  "${build}/fuzz/${t}_fuzzer" "${limit[@]}" -dict="${here}/fuzz/dict/$(dict_of "$t").dict" \
    -artifact_prefix="${artifacts}" -print_final_stats=1 -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
    "${corpus}" >"${log}" 2>&1
  rc=$?
  set -e
  end=$(date +%s.%N)
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "${log}" | awk '{print $2}' | tail -1)
  rss=$(grep -o 'stat::peak_rss_mb: *[0-9]*' "${log}" | awk '{print $2}' | tail -1)
  last=$(grep -E '^#[0-9]+' "${log}" | grep -E 'cov: [0-9]+' | tail -1)
  cov=$(sed -n 's/.*cov: \([0-9]*\).*/\1/p' <<<"${last}")
  ft=$(sed -n 's/.*ft: \([0-9]*\).*/\1/p' <<<"${last}")
  files=$(find "${corpus}" -type f | wc -l)
  findings=$(find "${artifacts}" -type f | wc -l)
  wall=$(awk -v a="${start}" -v b="${end}" 'BEGIN {printf "%.1f", b - a}')
  echo "${t},${execs:-0},${wall},${files},${cov:-0},${ft:-0},${rss:-0},${findings}" >>"${summary}"
  printf '%-16s %10s execs %8ss  corpus %5s  cov %5s  findings %s\n' "$t" "${execs:-0}" "${wall}" "${files}" \
    "${cov:-0}" "${findings}"
  if ((rc != 0 || findings > 0)); then
    status=1
    echo "  finding: see ${log} and ${artifacts}" >&2
  fi
done
exit "${status}"
