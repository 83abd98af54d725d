#!/usr/bin/env bash
# Runs one example (examples/NAME.c, built by `make test` against the
# portable library: no SIMD kernels, so its figures do not depend on the
# CPU) and compares what it prints with the checked-in expected output,
# as CSparse's Demo/*.out: tests/examples/NAME.out holds its standard
# output, with the output directory written as OUTDIR and every time in
# seconds as "T s", followed by one line "file NAME LINES" per file it
# wrote. tests/examples/NAME.args holds its arguments (OUTDIR: a fresh
# directory). Standard error must be empty and the exit status 0.
#
#   bash tests/examples.sh NAME           check (ends "N passed, M failed")
#   bash tests/examples.sh --update NAME  rewrite tests/examples/NAME.out
set -u
B=${B:-build}
update=
if [ "${1-}" = "--update" ]; then update=1; shift; fi
name=$1
dir=$(dirname "$0")/examples
exe=$B/examples-run/$name
out=$(mktemp -d "${TMPDIR:-/tmp}/wg_example.XXXXXX")
trap 'rm -rf "$out"' EXIT
passed=0; failed=0
check() { # check OK WHAT
  if [ "$1" = 1 ]; then passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAIL $name: $2"; fi
}
args=$(sed "s|OUTDIR|$out/files|g" "$dir/$name.args")
mkdir -p "$out/files"
# shellcheck disable=SC2086
"$exe" $args > "$out/stdout" 2> "$out/stderr"
rc=$?
check "$([ "$rc" -eq 0 ] && echo 1)" "exit status $rc"
check "$([ ! -s "$out/stderr" ] && echo 1)" "standard error not empty: $(head -c 300 "$out/stderr")"
# the comparable text: the output directory and the times masked
{
  sed -e "s|$out/files|OUTDIR|g" -E -e 's/[0-9]+(\.[0-9]+)?(e[-+]?[0-9]+)? s\b/T s/g' "$out/stdout"
  for f in $(cd "$out/files" && ls); do echo "file $f $(wc -l < "$out/files/$f")"; done
} > "$out/got"
if [ -n "$update" ]; then
  cp "$out/got" "$dir/$name.out"
  echo "wrote $dir/$name.out"
  exit 0
fi
if [ -f "$dir/$name.out" ] && diff -u "$dir/$name.out" "$out/got" > "$out/diff"; then
  check 1 ""
else
  check 0 "output differs from $dir/$name.out:"
  sed 's/^/  /' "$out/diff" | head -n 40
fi
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
