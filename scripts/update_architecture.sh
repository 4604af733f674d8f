#!/usr/bin/env bash
# Regenerates the two generated blocks of docs/architecture.md from the code: the include graph
# of include/iaco3d by layer (scripts/check_layers.py --graph, mermaid) and the table of the ten
# longest functions of include/iaco3d (universal-ctags: each function's first and last line).
# usage: scripts/update_architecture.sh
set -euo pipefail
cd "$(dirname "$0")/.."
graph=$(/usr/bin/python3 scripts/check_layers.py --graph)
table=$(ctags --output-format=json --fields=+ne --kinds-c++=f --extras=-F -R -f - include/iaco3d |
  /usr/bin/python3 -c '
import json, sys
rows = []
for line in sys.stdin:
    t = json.loads(line)
    if t.get("kind") != "function" or "end" not in t:
        continue
    scope = t.get("scope", "").replace("iaco3d::", "").replace("iaco3d", "")
    name = (scope + "::" if scope else "") + t["name"]
    rows.append((t["end"] - t["line"] + 1, t["path"], t["line"], name))
rows.sort(key=lambda r: (-r[0], r[1], r[2]))
print("| lines | function | where |")
print("|---:|---|---|")
for n, path, line, name in rows[:10]:
    print(f"| {n} | `{name}` | {path}:{line} |")
over = sum(1 for r in rows if r[0] > 60)
print()
print(f"{len(rows)} functions in include/iaco3d; {over} above 60 lines.")
')
/usr/bin/python3 - "$graph" "$table" "$(git rev-parse --short HEAD)" <<'PY'
import re, sys
graph, table, rev = sys.argv[1:]
text = open("docs/architecture.md").read()
def put(tag, body):
    global text
    pat = re.compile(r"(<!-- BEGIN %s.*?-->\n).*?(<!-- END %s -->)" % (tag, tag), re.S)
    assert pat.search(text), tag
    text = pat.sub(lambda m: m.group(1) + body + "\n" + m.group(2), text)
put("INCLUDE GRAPH", "```mermaid\n" + graph + "\n```")
put("LONGEST FUNCTIONS", table + "\n(generated at git " + rev + ")")
open("docs/architecture.md", "w").write(text)
PY
echo "docs/architecture.md: include graph and function lengths regenerated"
