#!/usr/bin/env bash
# One self-contained HTML page (report.html: interactive charts, plotly.js inline, works offline) and its Markdown
# twin (report.md, figures/*.svg) from an ftcsim output directory (docs/report.md).
#   scripts/report.sh DIR [--out REPORT_DIR] [--bin FTCSIM] [--top N]
#     DIR: a finished `ftcsim sweep --out DIR`, or an `ftcsim run --out DIR` (with --timeseries for figures)
set -euo pipefail
[[ $# -ge 1 && $1 != -h && $1 != --help ]] || { sed -n '2,5p' "$0" >&2; [[ $# -ge 1 ]] && exit 0; exit 2; }
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install-deps.sh" --report  # plotly and matplotlib, if missing
# The build tree's binary re-runs the worst and best cases, unless --bin or $FTCSIM names another.
[[ -n ${FTCSIM:-} || ! -x $root/build/ftcsim ]] || export FTCSIM=$root/build/ftcsim
exec /usr/bin/python3 "$root/scripts/report/report.py" "$@"
