#!/bin/sh
# A solve allocates nothing: the heap-allocation count of the CLI must not grow with the number of solves.
# (The one allocation left is stdio's output buffer.) Needs valgrind; skipped without it.
cli=${1:-./build/vibrobed}
if ! command -v valgrind >/dev/null 2>&1; then echo "alloc-check: skipped (no valgrind)"; exit 0; fi
count() { valgrind "$cli" "$@" 2>&1 >/dev/null | sed -n 's/.*total heap usage: \([0-9,]*\) allocs.*/\1/p' | tr -d ,; }
fail=0
for cmd in "solve" "profile"; do
  a=$(count $cmd --repeat 1); b=$(count $cmd --repeat 100)
  if [ -n "$a" ] && [ "$a" = "$b" ]; then echo "alloc-check: $cmd --repeat 1 and 100 both make $a heap allocations";
  else echo "alloc-check: $cmd allocations differ: $a vs $b"; fail=1; fi
done
if [ $fail -eq 0 ]; then echo "alloc-check: 2 passed, 0 failed"; else echo "alloc-check: 0 passed, 1 failed"; exit 1; fi
