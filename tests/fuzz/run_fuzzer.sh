#!/usr/bin/env bash
# run_fuzzer.sh BINARY SECONDS CORPUS_DIR [SEED_FILE...]
# Seeds the corpus with the files that exist (the shared recordings may be absent), then fuzzes
# for SECONDS. Inputs are capped at 64 KiB so mutations stay fast on large takes; every crash,
# leak, sanitizer report, timeout (> 10 s per input) or 2 GiB of memory fails the test.
set -euo pipefail
bin="$1"; seconds="$2"; corpus="$3"; shift 3
mkdir -p "$corpus"
for s in "$@"; do
  if [ -f "$s" ]; then cp -f "$s" "$corpus/"; else echo "seed not found (skipped): $s"; fi
done
# Always at least one seed: an empty input.
[ -n "$(ls -A "$corpus")" ] || : > "$corpus/empty"
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=0}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
artifacts="$corpus/../artifacts_$(basename "$bin")/"
mkdir -p "$artifacts"
exec "$bin" -max_total_time="$seconds" -max_len=65536 -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=1024 \
  -print_final_stats=1 -artifact_prefix="$artifacts" "$corpus"
