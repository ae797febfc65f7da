#!/usr/bin/env bash
# The peer comparison: contact-nn (`contact train`, both presets) against
# scikit-learn's MLPClassifier on the very same CSV files.
#
#   bash bench/peers/run.sh [SEED]
#
# Creates a virtual environment under target/peer-venv (pip installs from
# bench/peers/requirements.txt), simulates 112 training, 28 validation and
# 1000 test samples per state of data/tasks/block-corner.toml into
# target/peer/ (the paper-sized test set of 30 per state is too small to
# rank errors: one sample is 0.4 points), and prints each side's test
# misclassification, training time and one-sample predict time, then the
# verdict: each preset against scikit-learn's fastest solver at equal or
# lower test error. A benchmark, not part of the tests.
set -euo pipefail
cd "$(dirname "$0")/../.."
SEED="${1:-1}"
TASK=data/tasks/block-corner.toml
OUT=target/peer
VENV=target/peer-venv
mkdir -p "$OUT"

if [ ! -x "$VENV/bin/python" ]; then
    python3 -m venv "$VENV"
fi
"$VENV/bin/pip" install --quiet --disable-pip-version-check -r bench/peers/requirements.txt

cargo build --release --quiet -p contact-cli
cargo build --release --quiet -p contact-nn --example estimate_time
BIN=target/release/contact
$BIN simulate --task $TASK --per-state 112 --seed "$SEED" --out $OUT/train.csv --force > /dev/null
$BIN simulate --task $TASK --per-state 28 --seed $((SEED + 1000)) --out $OUT/val.csv --force > /dev/null
$BIN simulate --task $TASK --per-state 1000 --seed $((SEED + 2000)) --out $OUT/test.csv --force > /dev/null
echo "data: $OUT/{train,val,test}.csv (1008 / 252 / 9000 samples), seed $SEED"
echo "machine load: $(cut -d' ' -f1-3 /proc/loadavg)"
echo

echo "== contact-nn (best training time of 3 runs; the learning curve is not in it)"
OURS=()
for run in "paper --validation $OUT/val.csv:paper-val" "paper:paper" "modern --validation $OUT/val.csv:modern"; do
    args="${run%%:*}"
    name="${run##*:}"
    best=""
    for _ in 1 2 3; do
        # shellcheck disable=SC2086
        out=$($BIN train --task $TASK --data $OUT/train.csv --test $OUT/test.csv --preset $args \
            --seed "$SEED" --out "$OUT/$name.model" --force)
        line=${out%%$'\n'*}
        t=$(echo "$line" | sed -E 's/.* in ([0-9.]+) s:.*/\1/')
        if [ -z "$best" ] || awk "BEGIN{exit !($t < $best)}"; then best=$t; fi
        epochs=$(echo "$line" | sed -E 's/.* s: ([0-9]+) epochs.*/\1/')
    done
    est=$(target/release/examples/estimate_time $TASK "$OUT/$name.model" $OUT/test.csv)
    mis=$(echo "$est" | sed -E 's/.*test_misclass ([0-9.]+).*/\1/')
    printf "%-14s test_misclass %s  fit_s %s  epochs %5s\n" "$name" "$mis" "$best" "$epochs"
    OURS+=(--ours "$name=$mis,$best")
    printf "%-14s %s\n" "" "$(echo "$est" | sed -E 's/.*(estimate_one_ns .*)/\1/')"
done
echo
echo "== scikit-learn MLPClassifier, 15 tanh hidden (best fit time of 3)"
"$VENV/bin/python" bench/peers/sklearn_mlp.py $OUT/train.csv $OUT/test.csv --seed "$SEED" "${OURS[@]}"
