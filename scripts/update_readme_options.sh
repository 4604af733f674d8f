#!/usr/bin/env bash
# Regenerates the option table in README.md from the Options structs (iaco3d_plan --options-table).
# usage: scripts/update_readme_options.sh [path/to/iaco3d_plan]
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${1:-build/iaco3d_plan}
table=$("$BIN" --options-table)
/usr/bin/python3 - "$table" <<'PY'
import re, sys
table = sys.argv[1].rstrip("\n")
text = open("README.md").read()
new = re.sub(r"(<!-- BEGIN OPTIONS.*?-->\n)(?:.*?\n)?(<!-- END OPTIONS -->)",
             lambda m: m.group(1) + table + "\n" + m.group(2), text, flags=re.S)
open("README.md", "w").write(new)
PY
echo "README.md option table regenerated from $BIN"
