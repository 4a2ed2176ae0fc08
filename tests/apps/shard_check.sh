#!/bin/bash
# `dqmotion run --manifest FILE --shard K/N` (issue 16 item 5; docs/scale.md):
#   tests/apps/shard_check.sh DQMOTION LANDMARKS.jsonl WORK
# 1. N=3 shards run as parallel processes over a manifest of 7 copies of a landmark recording
#    (relative names, a comment, a blank line): every input is done exactly once (named in one
#    shard's report, its folder complete with dqmotion-done.txt), no shard took another's input;
# 2. the same shards again: every input is skipped (done by an earlier run), nothing rewritten;
# 3. a half-done input (its marker gone, a killed run's hidden temporary beside it) is redone
#    by its shard, the temporary removed, the other inputs skipped;
# 4. K from $JOB_COMPLETION_INDEX and from $SLURM_ARRAY_TASK_ID - $SLURM_ARRAY_TASK_MIN with
#    $SLURM_ARRAY_TASK_COUNT select the same inputs as --shard K/N;
# 5. a manifest input that is missing fails alone (exit 2), the others are done.
set -euo pipefail
dq=$1
lm=$2
work=$3
fail() { echo "shard_check: FAIL: $*" >&2; exit 1; }
rm -rf "$work"
mkdir -p "$work/inputs"
names=()
for k in 1 2 3 4 5 6 7; do
  cp "$lm" "$work/inputs/rec$k.jsonl"
  names+=("rec$k")
done
{
  echo "# seven copies of the same recording"
  for n in "${names[@]}"; do echo "inputs/$n.jsonl"; done
  echo ""
} >"$work/manifest.txt"
opts=(--no-pictures --formats csv -o "$work/out")
N=3

# 1. three shards at once
pids=()
for k in 0 1 2; do
  "$dq" run --manifest "$work/manifest.txt" --shard "$k/$N" "${opts[@]}" >"$work/shard$k.log" 2>&1 &
  pids+=($!)
done
for k in 0 1 2; do
  wait "${pids[$k]}" || fail "shard $k/$N exited $?: $(cat "$work/shard$k.log")"
done
for i in "${!names[@]}"; do
  n=${names[$i]}
  want=$((i % N))
  hits=$(grep -l -- "-> $work/out/$n\$" "$work"/shard*.log | wc -l)
  [ "$hits" -eq 1 ] || fail "$n was reported by $hits shards"
  grep -q -- "-> $work/out/$n\$" "$work/shard$want.log" || fail "$n was not done by shard $want"
  [ -f "$work/out/$n/dqmotion-done.txt" ] || fail "$n has no done marker"
  [ "$(head -1 "$work/out/$n/dqmotion-done.txt")" = "input: $(realpath "$work/inputs/$n.jsonl")" ] ||
    fail "$n's marker names $(head -1 "$work/out/$n/dqmotion-done.txt")"
  [ -f "$work/out/$n/session.json" ] || fail "$n has no session.json"
done
for k in 0 1 2; do
  grep -q "shard $k/$N (from --shard)" "$work/shard$k.log" || fail "shard $k does not say its share"
  if grep -q "skipped: done by an earlier run" "$work/shard$k.log"; then fail "shard $k skipped an input on the first run"; fi
done
[ "$(ls -A "$work/out" | grep -c '^\.')" -eq 0 ] || fail "temporaries left: $(ls -A "$work/out")"
echo "shard_check: 3 parallel shards did each of ${#names[@]} inputs exactly once"

# 2. again: all skipped, nothing rewritten
stamp=$(stat -c %Y.%i "$work/out/rec1/session.json")
for k in 0 1 2; do
  "$dq" run --manifest "$work/manifest.txt" --shard "$k/$N" "${opts[@]}" >"$work/again$k.log" 2>&1 ||
    fail "shard $k again: $(cat "$work/again$k.log")"
done
[ "$(cat "$work/"again*.log | grep -c "skipped: done by an earlier run")" -eq "${#names[@]}" ] ||
  fail "a second run did not skip every input: $(cat "$work/"again*.log)"
[ "$(stat -c %Y.%i "$work/out/rec1/session.json")" = "$stamp" ] || fail "a skipped input's folder was rewritten"
echo "shard_check: the second run skipped every input"

# 3. a half-done input: redone, its stale temporary removed
rm "$work/out/rec5/dqmotion-done.txt"
mkdir "$work/out/.rec5.tmp-AbC123"
echo partial >"$work/out/.rec5.tmp-AbC123/session.json"
k5=$((4 % N))
"$dq" run --manifest "$work/manifest.txt" --shard "$k5/$N" "${opts[@]}" >"$work/resume.log" 2>&1 ||
  fail "resume: $(cat "$work/resume.log")"
[ -f "$work/out/rec5/dqmotion-done.txt" ] || fail "the half-done input was not redone"
[ ! -e "$work/out/.rec5.tmp-AbC123" ] || fail "the killed run's temporary was left"
grep -A1 -- "-> $work/out/rec5\$" "$work/resume.log" | grep -q "skipped" && fail "the half-done input was skipped"
[ "$(grep -c "skipped: done by an earlier run" "$work/resume.log")" -eq 1 ] ||
  fail "shard $k5 should skip its other input: $(cat "$work/resume.log")"
echo "shard_check: a half-done input was redone, the finished one skipped"

# 4. the scheduler's index (--no-resume: they redo, and say which)
env -u JOB_COMPLETION_INDEX -u SLURM_ARRAY_TASK_ID "$dq" run --manifest "$work/manifest.txt" --shards 3 \
  --no-resume "${opts[@]}" >"$work/k8s.log" 2>&1 &&
  fail "--shards without an index succeeded" || true
grep -q "needs this process's index" "$work/k8s.log" || fail "--shards without an index: $(cat "$work/k8s.log")"
env -u SLURM_ARRAY_TASK_ID JOB_COMPLETION_INDEX=2 "$dq" run --manifest "$work/manifest.txt" --shards 3 --no-resume "${opts[@]}" \
  >"$work/k8s.log" 2>&1 || fail "JOB_COMPLETION_INDEX: $(cat "$work/k8s.log")"
env -u JOB_COMPLETION_INDEX SLURM_ARRAY_TASK_ID=12 SLURM_ARRAY_TASK_MIN=10 SLURM_ARRAY_TASK_COUNT=3 "$dq" run --manifest "$work/manifest.txt" \
  --no-resume "${opts[@]}" >"$work/slurm.log" 2>&1 || fail "SLURM_ARRAY_TASK_ID: $(cat "$work/slurm.log")"
for f in k8s slurm; do
  got=$(grep -o -- "-> $work/out/rec[0-9]*\$" "$work/$f.log" | sort | tr '\n' ' ')
  want=$(grep -o -- "-> $work/out/rec[0-9]*\$" "$work/shard2.log" | sort | tr '\n' ' ')
  [ "$got" = "$want" ] || fail "$f index 2 did [$got], --shard 2/3 did [$want]"
done
grep -q "shard 2/3 (from JOB_COMPLETION_INDEX)" "$work/k8s.log" || fail "k8s: $(cat "$work/k8s.log")"
grep -q "shard 2/3 (from SLURM_ARRAY_TASK_ID)" "$work/slurm.log" || fail "slurm: $(cat "$work/slurm.log")"
echo "shard_check: JOB_COMPLETION_INDEX and SLURM_ARRAY_TASK_ID pick the shard"

# 5. a missing input in the manifest fails alone
echo "inputs/gone.jsonl" >>"$work/manifest.txt"
set +e
"$dq" run --manifest "$work/manifest.txt" --shard 0/1 "${opts[@]}" >"$work/missing.log" 2>&1
rc=$?
set -e
[ "$rc" -eq 2 ] || fail "a missing manifest input: exit $rc, expected 2: $(cat "$work/missing.log")"
grep -q "7 of 8 input(s) done (7 by an earlier run), 1 failed" "$work/missing.log" ||
  fail "missing input summary: $(cat "$work/missing.log")"
[ ! -e "$work/out/gone/dqmotion-done.txt" ] || fail "a failed input was marked done"
echo "shard_check: ok"
rm -rf "$work"
