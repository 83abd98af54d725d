#!/usr/bin/env bash
# Runs every test program of every build variant and adds their closing
# lines up ("N passed, M failed" or "N passed, M failed, K skipped").
# Prints the failing checks, the skips and the expected failures as the
# programs print them, one line per program with its time, then: the
# variants not built, the skips and the programs that skipped everything,
# the quick cases, the expected failures, the time per variant and the
# slowest programs, and last exactly one line "N passed, M failed" or
# "N passed, M failed, K skipped".
#
# Environment (set by `make test`): B (build directory), VARIANTS, TESTS,
# FULL_VARIANT (the variant that runs the slow cases at full size, gcc;
# every other one gets WGT_QUICK=1), MISSING_VARIANTS (lines "variant:
# reason;" for variants not built), WG_SHARED, EXAMPLE_NAMES (the
# examples tests/examples.sh runs).
set -u
B=${B:-build}
FULL_VARIANT=${FULL_VARIANT:-gcc}
MISSING_VARIANTS=${MISSING_VARIANTS:-}
passed=0; failed=0; skipped=0
xnames=(); xcount=0
skiplines=(); allskipped=(); quicklines=(); times=()
declare -A vtime=()
now() { if [ -n "${EPOCHREALTIME-}" ]; then echo "${EPOCHREALTIME/,/.}"; else date +%s.%N; fi; }
# keep one copy of each line in the array named $1
add_once() {
  local -n arr=$1
  local x
  for x in "${arr[@]}"; do [ "$x" = "$2" ] && return; done
  arr+=("$2")
}
mkdir -p build # the programs' scratch files (tests/wgtest.h)
# The programs run TEST_JOBS at a time (default 2: the machines have two
# cores; 1 runs them one by one). enqueue VARIANT NAME COMMAND... adds one;
# run_queue runs them all, each writing its output, exit status and times
# to $qdir/INDEX.*; collect INDEX then adds the summaries up in queue
# order, so the report reads as a serial run's. Programs of one variant
# use scratch files named after themselves (tests/wgtest.h, per variant
# under build/pytest for Python), so neighbours in the queue never share
# one.
TEST_JOBS=${TEST_JOBS:-2}
qdir=$(mktemp -d "${TMPDIR:-/tmp}/wg_run.XXXXXX")
trap 'rm -rf "$qdir"' EXIT
q_v=(); q_t=(); q_quick=(); q_cmd=()
enqueue() {
  local v=$1 t=$2; shift 2
  q_v+=("$v"); q_t+=("$t"); q_quick+=("$quick"); q_cmd+=("$(printf '%q ' "$@")")
}
run_job() {
  local i=$1
  echo "$(now)" > "$qdir/$i.t0"
  eval "WGT_VARIANT=${q_v[$i]} WGT_QUICK=${q_quick[$i]} WGT_WG=\"$B/wg\" ${q_cmd[$i]}" \
    > "$qdir/$i.out" 2>&1
  echo $? > "$qdir/$i.rc"
  echo "$(now)" > "$qdir/$i.t1"
}
run_queue() {
  local i running=0
  for ((i = 0; i < ${#q_v[@]}; i++)); do
    if [ "$running" -ge "$TEST_JOBS" ]; then wait -n; running=$((running - 1)); fi
    run_job "$i" &
    running=$((running + 1))
  done
  wait
}
collect() {
  local i=$1 v=${q_v[$1]} t=${q_t[$1]}
  local t0 t1 out rc secs last p f k line name
  t0=$(cat "$qdir/$i.t0"); t1=$(cat "$qdir/$i.t1"); rc=$(cat "$qdir/$i.rc")
  out=$(cat "$qdir/$i.out")
  secs=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.2f", b - a }')
  times+=("$secs $v/$t")
  vtime[$v]=$(awk -v a="${vtime[$v]}" -v b="$secs" 'BEGIN { printf "%.2f", a + b }')
  last=$(printf '%s\n' "$out" | tail -n 1)
  k=0
  if [[ "$last" =~ ^([0-9]+)\ passed,\ ([0-9]+)\ failed(,\ ([0-9]+)\ skipped)?$ ]]; then
    p=${BASH_REMATCH[1]}; f=${BASH_REMATCH[2]}; k=${BASH_REMATCH[4]:-0}
  else
    p=0; f=1
    echo "FAIL [$v] $t: crashed or ended without a summary (exit $rc)"
    printf '%s\n' "$out" | tail -n 20 | sed "s/^/  [$v $t] /"
  fi
  if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then
    f=1; echo "FAIL [$v] $t: exit status $rc with no failed check"
  fi
  if [ "$p" -eq 0 ] && [ "$f" -eq 0 ] && [ "$k" -eq 0 ]; then
    f=1; echo "FAIL [$v] $t: ran no check and skipped none"
  fi
  printf '%s\n' "$out" | grep -E '^(FAIL|skip:|skipped everything|note:)' | sed "s/^/[$v $t] /"
  while IFS= read -r line; do
    add_once skiplines "$t: ${line#skip: }"
  done < <(printf '%s\n' "$out" | grep -E '^skip: ')
  if printf '%s\n' "$out" | grep -q '^skipped everything'; then
    allskipped+=("$v/$t")
  fi
  while IFS= read -r line; do
    add_once quicklines "$t: ${line#quick: }"
  done < <(printf '%s\n' "$out" | grep -E '^quick: ')
  while IFS= read -r line; do
    echo "[$v $t] $line"
    name=${line#expected failure: }; name=${name%%:*}
    add_once xnames "$name"
    xcount=$((xcount + 1))
  done < <(printf '%s\n' "$out" | grep -E '^expected failure: ')
  if [ "$k" -gt 0 ]; then
    echo "  $v/$t: $p passed, $f failed, $k skipped ($secs s)"
  else
    echo "  $v/$t: $p passed, $f failed ($secs s)"
  fi
  passed=$((passed + p)); failed=$((failed + f)); skipped=$((skipped + k))
}
# The examples (tests/examples.sh), each run once and its output compared
# with tests/examples/NAME.out; queued first, as the Weingarten design of
# weingarten_fig3 is one of the longest programs (the queue runs two at a
# time, and a long one last would leave a core idle).
if [ -n "${EXAMPLE_NAMES-}" ]; then
  quick=
  vtime[examples]=0
  for t in $EXAMPLE_NAMES; do
    enqueue examples "$t" env B="$B" bash tests/examples.sh "$t"
  done
fi
for v in $VARIANTS; do
  vtime[$v]=0
  quick=1; [ "$v" = "$FULL_VARIANT" ] && quick=
  for t in $TESTS; do
    enqueue "$v" "$t" "$B/$v/$t"
  done
done
# The Python module's tests (tests/python/test_*.py), once per Python
# found: python3 on the PATH and Debian's /usr/bin/python3 (which has
# numpy when python3-numpy is installed), each only once. A missing
# python3 is one named skip.
quick=
pys=(); pyreal=()
for py in python3 /usr/bin/python3; do
  command -v "$py" > /dev/null 2>&1 || continue
  r=$(command -v "$py"); r=$(readlink -f "$r")
  seen=
  for x in "${pyreal[@]}"; do [ "$x" = "$r" ] && seen=1; done
  [ -n "$seen" ] && continue
  pyreal+=("$r"); pys+=("$py")
done
if [ ${#pys[@]} -eq 0 ]; then
  add_once skiplines "python: python3 not found: the Python module's tests did not run (apt-get install python3)"
  skipped=$((skipped + 1))
fi
# The first Python runs every test; a second one only those whose
# results depend on the interpreter's numpy (they call has_numpy).
first=1
for py in "${pys[@]}"; do
  v=py; [ "$first" ] || v=py-debian
  vtime[$v]=0
  VARIANTS="$VARIANTS $v"
  for t in $PY_TESTS; do
    if [ -z "$first" ] && ! grep -q has_numpy "$t"; then
      add_once quicklines "$(basename "$t" .py): the same with every Python (no numpy path): run with the first one only"
      continue
    fi
    enqueue "$v" "$(basename "$t" .py)" env B="$B" WG_SHARED="${WG_SHARED-}" "$py" "$t"
  done
  first=
done
[ -n "${EXAMPLE_NAMES-}" ] && VARIANTS="$VARIANTS examples"
run_queue
for ((qi = 0; qi < ${#q_v[@]}; qi++)); do collect "$qi"; done
echo "---"
if [ -n "$MISSING_VARIANTS" ]; then
  printf '%s\n' "$MISSING_VARIANTS" | tr ';' '\n' | sed 's/^ *//; /^$/d; s/^/variant not built: /'
fi
if [ ${#skiplines[@]} -gt 0 ]; then
  echo "skipped ($skipped skips over the variants; program: reason):"
  printf '  %s\n' "${skiplines[@]}"
fi
if [ ${#allskipped[@]} -gt 0 ]; then
  echo "programs that skipped everything (no check ran): ${allskipped[*]}"
fi
if [ ${#quicklines[@]} -gt 0 ]; then
  echo "quick (smaller sizes) in every variant but $FULL_VARIANT, full size in $FULL_VARIANT:"
  printf '  %s\n' "${quicklines[@]}"
fi
if [ ${#xnames[@]} -gt 0 ]; then
  echo "${#xnames[@]} expected failures: ${xnames[*]} ($xcount runs over the variants, each printed above with its figure)"
fi
line="time per variant (s):"
for v in $VARIANTS; do line="$line $v ${vtime[$v]}"; done
echo "$line"
echo "slowest: $(printf '%s\n' "${times[@]}" | sort -rn | head -n 6 | awk '{ printf "%s%s %s s", (NR > 1 ? ", " : ""), $2, $1 }')"
if [ "$skipped" -gt 0 ]; then
  echo "$passed passed, $failed failed, $skipped skipped"
else
  echo "$passed passed, $failed failed"
fi
[ "$failed" -eq 0 ]
