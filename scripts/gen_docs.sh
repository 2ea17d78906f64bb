#!/usr/bin/env bash
# Regenerates docs/parameters.md from the parameter schemas (the single source of truth).
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
bin="${1:-$here/build/trackdyn}"
{
  echo "# Parameters"
  echo
  echo "Generated from the schemas in \`include/trackdyn/\` by \`scripts/gen_docs.sh\` (also: \`trackdyn schema NAME\`)."
  echo "A test fails when this page and the code disagree."
  for s in vehicle terrain steady-case scenario; do
    echo
    echo "## $s"
    echo
    "$bin" schema "$s"
  done
} > "$here/docs/parameters.md"
