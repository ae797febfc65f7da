#!/usr/bin/env bash
# The Python package against scikit-learn, side by side on the same arrays:
#
#   bash bench/peers/python.sh [--seed S] [--repeats N] [--big PER_STATE]
#
# Installs crates/contact-py (built by maturin, release) and its pinned test
# requirements into target/py-venv, as .ci/run does, then runs
# bench/peers/python_speed.py (predict on 10^6 samples, fit of the modern
# preset with test errors, one-sample calls). A benchmark, not a test.
set -euo pipefail
cd "$(dirname "$0")/../.."
VENV=target/py-venv
if [ ! -x "$VENV/bin/python" ]; then
    python3 -m venv "$VENV"
fi
PIP=("$VENV/bin/pip" --quiet --disable-pip-version-check --no-cache-dir)
"${PIP[@]}" install -r crates/contact-py/requirements-test.txt
PATH="$PWD/$VENV/bin:$PATH" "${PIP[@]}" install --no-build-isolation --no-deps --force-reinstall ./crates/contact-py
"$VENV/bin/python" bench/peers/python_speed.py "$@"
