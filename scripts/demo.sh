#!/usr/bin/env bash
# The main job. Until the demo mission exists (issue 7), it builds and shows the best runnable
# thing there is.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/scripts/build.sh" "$root/build"
echo "demo: built; the demo mission does not exist yet."
