// Plain JSON of a message Foxglove's OMG IDL reader decoded: typed arrays as arrays, 64-bit
// integers as numbers, enums by name (as the project's own JSON renders them). Shared by the
// viewer's Foxglove client test and the recorder's MCAP export test.
function plain(value, fieldType, defs) {
  if (typeof value === "bigint") return Number(value);
  if (ArrayBuffer.isView(value)) return Array.from(value, (v) => plain(v));
  if (Array.isArray(value)) return value.map((v) => plain(v, fieldType, defs));
  if (value !== null && typeof value === "object") return plainStruct(value, fieldType, defs);
  return value;
}

export function plainStruct(value, typeName, defs) {
  const def = defs.get(typeName);
  const out = {};
  for (const [k, v] of Object.entries(value)) {
    const field = def?.definitions.find((f) => f.name === k && !f.isConstant);
    if (field?.enumType) {
      const names = defs.get(field.enumType)?.definitions ?? [];
      const byValue = (x) => names.find((c) => c.isConstant && c.value === x)?.name ?? x;
      out[k] = Array.isArray(v) || ArrayBuffer.isView(v) ? Array.from(v, byValue) : byValue(v);
    } else {
      out[k] = plain(v, field?.type, defs);
    }
  }
  return out;
}
