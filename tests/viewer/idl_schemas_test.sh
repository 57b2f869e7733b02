#!/usr/bin/env bash
# ctest viewer_idl_schemas_test (issue 19): the schema the viewer advertises for each of the
# project's IDL files (its self-contained text, as scripts/idl_introspect.py embeds it in
# TypeSupport::idl) parses with Foxglove's own OMG IDL parser (@foxglove/omgidl-parser), and every
# struct in the file is in it: a type Foxglove cannot parse would be a channel no client decodes.
#   idl_schemas_test.sh SOURCE_DIR
set -euo pipefail
src=$1
web=$src/components/viewer/web
[ -d "$web/node_modules/@foxglove/omgidl-parser" ] || {
  echo "SKIP: components/viewer/web has no node_modules (scripts/install-deps.sh runs npm ci)"; exit 77; }
rc=0
for idl in "$src"/idl/afford/msg/*.idl; do
  python3 - "$src" "$idl" >"${TMPDIR:-/tmp}/afford-schema.$$.idl" <<'PY'
import sys
sys.path.insert(0, sys.argv[1] + "/scripts")
import idl_introspect as m
root, path = sys.argv[1] + "/idl", sys.argv[2]
print(m.wrap_nested_sequences(m.self_contained(root, path), path))
PY
  (cd "$web" && node -e '
const { parseIDL } = require("@foxglove/omgidl-parser");
const fs = require("fs");
const [schemaFile, idlFile] = process.argv.slice(1);
const names = new Set(parseIDL(fs.readFileSync(schemaFile, "utf8")).map((d) => d.name));
// The structs the file itself declares.
const own = [...fs.readFileSync(idlFile, "utf8").matchAll(/^\s*struct\s+(\w+)/gm)].map((m) => m[1]);
const missing = own.filter((s) => ![...names].some((n) => n.endsWith("::" + s)));
if (missing.length) { console.log(`FAIL ${idlFile}: not in the schema: ${missing}`); process.exit(1); }
console.log(`ok   ${idlFile.split("/").pop()}: ${names.size} definitions, ${own.length} structs of its own`);
' "${TMPDIR:-/tmp}/afford-schema.$$.idl" "$idl") || rc=1
done
rm -f "${TMPDIR:-/tmp}/afford-schema.$$.idl"
exit $rc
