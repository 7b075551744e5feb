#!/usr/bin/env bash
# Are two builds' plans identical? The exactness rule: a speed change keeps the same face
# assignment, directions and every other field for the same input and seed; only the stage timings
# may differ.
#   bench/plan/compare_plans.sh BASE_CLI NEW_CLI PART [PLAN OPTIONS...]
# Runs `plan PART OPTIONS --json` with both command-line clients and compares the JSON with
# stats.timings_s removed. Exit 0 when identical; otherwise prints the first differing fields.
set -euo pipefail
if [[ $# -lt 3 ]]; then
  echo "usage: $0 BASE_CLI NEW_CLI PART [PLAN OPTIONS...]" >&2
  exit 2
fi
base=$1 new=$2 part=$3
shift 3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$base" plan "$part" "$@" --json "$work/base.json" >/dev/null
"$new" plan "$part" "$@" --json "$work/new.json" >/dev/null
/usr/bin/python3 - "$work/base.json" "$work/new.json" "$part $*" <<'PY'
import json, sys


def load(path):
    plan = json.load(open(path))
    plan.get("stats", {}).pop("timings_s", None)
    return plan


def diff(a, b, where, out):
    if type(a) is not type(b):
        out.append(f"{where}: {a!r} != {b!r}")
    elif isinstance(a, dict):
        for key in sorted(set(a) | set(b)):
            if key not in a or key not in b:
                out.append(f"{where}.{key}: only in {'new' if key not in a else 'base'}")
            else:
                diff(a[key], b[key], f"{where}.{key}", out)
    elif isinstance(a, list):
        if len(a) != len(b):
            out.append(f"{where}: length {len(a)} != {len(b)}")
        for i, (x, y) in enumerate(zip(a, b)):
            diff(x, y, f"{where}[{i}]", out)
    elif a != b:
        out.append(f"{where}: {a!r} != {b!r}")


out = []
diff(load(sys.argv[1]), load(sys.argv[2]), "plan", out)
if out:
    print(f"{sys.argv[3]}: {len(out)} differences, first:", *out[:10], sep="\n  ")
    sys.exit(1)
print(f"{sys.argv[3]}: identical")
PY
