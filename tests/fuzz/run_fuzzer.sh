#!/usr/bin/env bash
# run_fuzzer.sh BINARY SECONDS CORPUS_DIR [SEED_FILE_OR_DIR...]
# Seeds the corpus with the files that exist (make_seeds writes small seeds that parse; the
# shared recordings may be absent), then fuzzes for SECONDS and prints the coverage reached.
# Inputs are capped at 64 KiB so mutations stay fast; every crash,
# leak, sanitizer report, timeout (> 10 s per input) or 2 GiB of memory fails the test.
# On a failure the last lines repeat what went wrong and where the input was written (and the
# input itself in base64 when it is small), because CI logs keep only the start and the end.
set -euo pipefail
bin="$1"; seconds="$2"; corpus="$3"; shift 3
mkdir -p "$corpus"
for s in "$@"; do
  if [ -d "$s" ]; then cp -f "$s"/* "$corpus/" 2>/dev/null || true
  elif [ -f "$s" ]; then cp -f "$s" "$corpus/"
  else echo "seed not found (skipped): $s"; fi
done
# Always at least one seed: an empty input.
[ -n "$(ls -A "$corpus")" ] || : > "$corpus/empty"
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=0}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
artifacts="$corpus/../artifacts_$(basename "$bin")/"
mkdir -p "$artifacts"
log="$corpus/../$(basename "$bin").log"
stamp="$log.start"
: > "$stamp"
rc=0
"$bin" -max_total_time="$seconds" -max_len=65536 -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=1024 \
  -print_final_stats=1 -artifact_prefix="$artifacts" "$corpus" > "$log" 2>&1 || rc=$?
cat "$log"
# Coverage: with the seeds alone (INITED) and at the end (DONE), in edges (cov) and features (ft).
echo "coverage of $(basename "$bin"): seeds $(grep -m1 -oE 'INITED cov: [0-9]+ ft: [0-9]+' "$log" | cut -d' ' -f2-) ->" \
  "end $(grep -oE 'DONE +cov: [0-9]+ ft: [0-9]+' "$log" | tail -n1 | tr -s ' ' | cut -d' ' -f2-)"
if [ "$rc" -ne 0 ]; then
  echo "=== $(basename "$bin") failed (exit $rc); what went wrong:"
  grep -E '^(==[0-9]+==ERROR|SUMMARY|ALARM|==[0-9]+== ERROR)|runtime error|Test unit written|out-of-memory|timeout after' "$log" \
    | head -n 12 || true
  grep -E '^ +#[0-9]+ ' "$log" | head -n 12 || true
  find "$artifacts" -type f -newer "$stamp" | while read -r f; do
    size=$(stat -c %s "$f")
    echo "input $f ($size bytes)"
    if [ "$size" -le 8192 ]; then base64 -w 0 "$f"; echo; fi
  done
fi
exit "$rc"
