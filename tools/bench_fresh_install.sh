#!/usr/bin/env bash
# Benchmark: the README's first command in a fresh virtualenv (no system site packages): clone this
# checkout, `pip install -e .` from PyPI, then `vcpp plan` of mission 01 twice (the first run
# compiles the numba kernels). Prints wall times, peak memory and the venv's size; the record
# goes to tools/results/fresh_install.txt. Usage: bash tools/bench_fresh_install.sh [WORKDIR]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
work="${1:-$(mktemp -d)}"
git clone -q "$root" "$work/src"
python3 -m venv "$work/venv"
cd "$work/src"
source "$work/venv/bin/activate"
t0=$(date +%s.%N)
nice pip install -q -e . > "$work/install.log" 2>&1
t1=$(date +%s.%N)
/usr/bin/time -f "first plan: wall %e s, peak RSS %M KB" vcpp plan missions/01_box_inspection.toml -o out/01 > "$work/plan1.log" 2>&1
/usr/bin/time -f "second plan: wall %e s, peak RSS %M KB" vcpp plan missions/01_box_inspection.toml -o out/01b > "$work/plan2.log" 2>&1
{
  echo "commit $(git -C "$root" rev-parse --short HEAD), $(date -u +%FT%TZ), load $(cut -d' ' -f1-3 /proc/loadavg)"
  echo "install: wall $(echo "$t1 - $t0" | bc) s; venv $(du -sh "$work/venv" | cut -f1)"
  tail -n 2 "$work/plan1.log"; tail -n 2 "$work/plan2.log"
  grep "time per stage" "$work/plan1.log" "$work/plan2.log"
} | tee "$root/tools/results/fresh_install.txt"
