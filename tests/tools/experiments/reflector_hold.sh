#!/bin/bash
# reflector_hold.sh <work-dir> <dataset>...
#
# The "reflector hold" experiment of docs/registration.md (not in the product:
# reflector_hold.patch next to this script holds its code and tests). A
# satellite corrected in the previous epoch (at most 1.5 s before) keeps a
# reflector whose mirror error is within reflector_hold_tolerance_deg, where no
# candidate passes the 5 deg specular check (c), if its delay is within 1 m of
# the previous correction: hysteresis against the class flips of
# docs/registration.md "Grid sensitivity". Builds c6ac936 + the patch in a
# worktree under <work-dir> and runs tests/tools/registration_agreement.sh on the
# datasets (300 s drives made by tests/tools/pipeline_results.py --keep-datasets)
# with the hold off (as shipped) and at 10 deg; prints both tables.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd); root=$(cd "$here/../../.." && pwd)
work=$(mkdir -p "$1" && cd "$1" && pwd); shift
export SKYRAY_SHARED_DATA=${SKYRAY_SHARED_DATA:-$root/../shared/data}
. "$here/patched_build.sh"
patched_build "$work" c6ac936 "$here/reflector_hold.patch" skyray skyray_compare_runs
echo "reflector_hold_tolerance_deg: 10" > "$work/hold10.yaml"
echo "### hold off"
bash "$work/src/tests/tools/registration_agreement.sh" "$work/build" "$work/off" "$@"
echo "### hold 10 deg"
bash "$work/src/tests/tools/registration_agreement.sh" "$work/build" "$work/hold10" "$@" -- --config "$work/hold10.yaml"
