#!/usr/bin/env python3
"""Generate afford's type traits and JSON introspection from IDL files (run by cmake/AffordIdl.cmake).

fastddsgen writes the data types and their Fast DDS type support; this script adds, per IDL file,
X_traits.hpp/.cpp with:
  * afford::MessageTraits<T> for every struct: the type name and a TypeSupport that core/ uses to
    create the DDS type support, so components never include Fast DDS headers;
  * afford::JsonCodec<T> for every struct and enum: to_json (`afford topic echo`) and from_json
    (`afford topic pub`, which names the path of a member it refuses);
and, per target, register_<target>.cpp with a function that registers every struct of the target.

It reads the IDL 4 subset the project uses: modules, structs (no inheritance), enums, typedefs,
integer constants, sequences, strings, arrays and annotations. Anything else is refused with the
file and line, so the generated code never silently misses a member.
"""
import argparse
import os
import re
import sys

PRIMITIVES = {
    "boolean", "char", "wchar", "octet", "short", "long", "float", "double", "int8", "uint8",
    "int16", "uint16", "int32", "uint32", "int64", "uint64", "unsigned", "string", "wstring",
}
# IDL 4.2 keywords (7.2.4): not allowed as identifiers, whatever their case.
KEYWORDS = set("""abstract any alias attribute bitfield bitmask bitset boolean case char component
connector const consumes context custom default double exception emits enum eventtype factory
false finder fixed float getraises getter home import in inout interface local long manages map
mirrorport module multiple native Object octet oneway out primarykey private port porttype
provides public publishes raises readonly setraises setter sequence short string struct supports
switch true truncatable typedef typeid typename typeprefix unsigned union uses ValueBase valuetype
void wchar wstring int8 uint8 int16 int32 int64 uint16 uint32 uint64""".lower().split())
UNSUPPORTED = {"union", "interface", "valuetype", "bitset", "bitmask", "map", "any", "fixed",
               "native", "exception", "component"}


class IdlError(Exception):
    pass


TOKEN_RE = re.compile(r"""
    (?P<ws>[ \t\r]+) | (?P<nl>\n) | (?P<lc>//[^\n]*) | (?P<bc>/\*.*?\*/) |
    (?P<pp>\#[^\n]*) | (?P<str>"(?:[^"\\]|\\.)*") |
    (?P<num>0[xX][0-9a-fA-F]+|\d+(?:\.\d*)?(?:[eE][+-]?\d+)?) |
    (?P<id>[A-Za-z_][A-Za-z0-9_]*) | (?P<scope>::) | (?P<p>[{}();<>,\[\]:@=+\-*/|&~])
""", re.VERBOSE | re.DOTALL)


def tokenize(text, path):
    tokens, includes, line, pos = [], [], 1, 0
    while pos < len(text):
        m = TOKEN_RE.match(text, pos)
        if not m:
            raise IdlError(f"{path}:{line}: unexpected character {text[pos]!r}")
        kind, val = m.lastgroup, m.group()
        if kind == "pp":
            inc = re.match(r'#\s*include\s*[<"]([^">]+)[">]', val)
            if inc:
                includes.append(inc.group(1))
            elif not re.match(r"#\s*(pragma|ifndef|define|endif|ifdef)\b", val):
                raise IdlError(f"{path}:{line}: unsupported preprocessor line {val!r}")
        elif kind not in ("ws", "nl", "lc", "bc"):
            tokens.append((kind, val, line))
        line += val.count("\n")
        pos = m.end()
    tokens.append(("eof", "", line))
    return tokens, includes


class Parser:
    def __init__(self, tokens, path):
        self.t, self.i, self.path = tokens, 0, path
        self.structs, self.enums, self.consts = [], [], {}

    def peek(self, k=0):
        return self.t[self.i + k]

    def err(self, msg, tok=None):
        tok = tok or self.peek()
        return IdlError(f"{self.path}:{tok[2]}: {msg} (at {tok[1]!r})")

    def take(self, val=None, kind=None):
        tok = self.peek()
        if (val is not None and tok[1] != val) or (kind is not None and tok[0] != kind):
            raise self.err(f"expected {val or kind}")
        self.i += 1
        return tok

    def accept(self, val):
        if self.peek()[1] == val:
            self.i += 1
            return True
        return False

    def annotations(self):
        names = []
        while self.accept("@"):
            names.append(self.take(kind="id")[1])
            if self.accept("("):
                depth = 1
                while depth:
                    tok = self.take()
                    if tok[0] == "eof":
                        raise self.err("unterminated annotation")
                    depth += {"(": 1, ")": -1}.get(tok[1], 0)
        return names

    def const_int(self):
        tok = self.take()
        if tok[0] == "num":
            return int(tok[1], 0)
        if tok[0] == "id" and tok[1] in self.consts:
            return self.consts[tok[1]]
        raise self.err("expected an integer constant", tok)

    def type_spec(self):
        tok = self.peek()
        if tok[1] == "sequence":
            self.take()
            self.take("<")
            inner = self.type_spec()
            bound = self.const_int() if self.accept(",") else None
            self.take(">")
            return ("sequence", inner, bound)
        if tok[1] in ("string", "wstring"):
            self.take()
            bound = None
            if self.accept("<"):
                bound = self.const_int()
                self.take(">")
            return (tok[1], bound)
        if tok[1] in UNSUPPORTED:
            raise self.err(f"IDL '{tok[1]}' is not supported by afford's introspection")
        if tok[1] in PRIMITIVES:
            words = [self.take()[1]]
            while self.peek()[1] in ("long", "short", "double", "int"):
                words.append(self.take()[1])
            return ("primitive", " ".join(words))
        name = ""
        if self.accept("::"):
            name = "::"
        name += self.take(kind="id")[1]
        while self.accept("::"):
            name += "::" + self.take(kind="id")[1]
        return ("named", name)

    def definitions(self, scope, end):
        while self.peek()[1] != end:
            if self.peek()[0] == "eof":
                raise self.err("unexpected end of file")
            self.definition(scope)

    def definition(self, scope):
        ann = self.annotations()
        tok = self.take(kind="id")
        kw = tok[1]
        if kw == "module":
            name = self.take(kind="id")[1]
            self.take("{")
            self.definitions(scope + [name], "}")
            self.take("}")
        elif kw == "struct":
            name = self.take(kind="id")[1]
            if self.accept(";"):
                return  # forward declaration
            if self.peek()[1] == ":":
                raise self.err("struct inheritance is not supported")
            self.take("{")
            members = []
            while not self.accept("}"):
                mann = self.annotations()
                if "optional" in mann:
                    raise self.err("@optional is not supported by Fast DDS 2.9")
                mtype = self.type_spec()
                while True:
                    mtok = self.take(kind="id")
                    mname = mtok[1]
                    if mname.lower() in KEYWORDS:
                        raise self.err(f"member name '{mname}' is an IDL keyword", mtok)
                    while self.accept("["):
                        self.const_int()
                        self.take("]")
                    members.append({"name": mname, "type": mtype, "key": "key" in mann})
                    if not self.accept(","):
                        break
                self.take(";")
            if not members:
                raise self.err(f"struct {name} has no members")
            self.structs.append({"scope": scope, "name": name, "members": members,
                                 "keyed": any(m["key"] for m in members), "annotations": ann})
        elif kw == "enum":
            name = self.take(kind="id")[1]
            self.take("{")
            values = []
            while True:
                self.annotations()
                values.append(self.take(kind="id")[1])
                if not self.accept(","):
                    break
            self.take("}")
            self.enums.append({"scope": scope, "name": name, "values": values})
        elif kw == "typedef":
            self.type_spec()
            self.take(kind="id")
            while self.accept("["):
                self.const_int()
                self.take("]")
        elif kw == "const":
            self.type_spec()
            name = self.take(kind="id")[1]
            self.take("=")
            tok = self.take()
            if tok[0] == "num" and re.fullmatch(r"0[xX][0-9a-fA-F]+|\d+", tok[1]):
                self.consts[name] = int(tok[1], 0)
        elif kw in UNSUPPORTED:
            raise self.err(f"IDL '{kw}' is not supported by afford's introspection", tok)
        else:
            raise self.err("expected module, struct, enum, typedef or const", tok)
        self.take(";")


def parse(path):
    with open(path, encoding="utf-8") as f:
        text = f.read()
    tokens, includes = tokenize(text, path)
    p = Parser(tokens, path)
    while p.peek()[0] != "eof":
        p.definition([])
    return p, includes


def rel_stem(root, path):
    rel = os.path.relpath(os.path.abspath(path), os.path.abspath(root))
    if rel.startswith(".."):
        raise IdlError(f"{path}: not below the IDL root {root}")
    return os.path.splitext(rel)[0]


def qualified(scope, name):
    return "::" + "::".join(scope + [name])


def write_if_changed(path, text):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    if os.path.exists(path):
        with open(path, encoding="utf-8") as f:
            if f.read() == text:
                return
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)


def self_contained(root, path, seen=None):
    """The IDL text of path with what it includes before it, each file once and no #include left:
    what a reader that knows none of the project's files needs to parse the file's types (the
    Foxglove channels' `omgidl` schemas, a recording's)."""
    seen = set() if seen is None else seen
    key = os.path.abspath(path)
    if key in seen:
        return ""
    seen.add(key)
    with open(path, encoding="utf-8") as f:
        text = f.read()
    parts = []
    for line in text.splitlines():
        inc = re.match(r'\s*#\s*include\s*[<"]([^">]+)[">]', line)
        if inc:
            parts.append(self_contained(root, os.path.join(root, inc.group(1)), seen))
    body = "\n".join(l for l in text.splitlines() if not re.match(r"\s*#\s*include", l))
    parts.append(f"// {rel_stem(root, path)}.idl\n{body.strip()}\n")
    return "\n".join(x for x in parts if x)


# Foxglove's OMG IDL parser (@foxglove/omgidl-parser) takes no sequence of sequences, not even
# through a typedef. A struct with one sequence member has the same plain-CDR bytes as the sequence
# itself, so the schema text that clients get wraps each inner sequence in such a struct
# (afford::idl_compat::SequenceOf_double { sequence<double> items; }): a Foxglove client decodes
# the samples as they are sent and sees {"items": [...]} for each inner sequence (docs/viewer.md).
NESTED_SEQUENCE = re.compile(r"sequence<\s*sequence<\s*([A-Za-z_]\w*)\s*>\s*>")
PRIMITIVES = {"boolean", "octet", "char", "int8", "uint8", "int16", "uint16", "int32", "uint32",
              "int64", "uint64", "float", "double", "string", "short", "long"}


def wrap_nested_sequences(schema, path):
    inner = sorted(set(NESTED_SEQUENCE.findall(schema)))
    if not inner:
        return schema
    for t in inner:
        if t not in PRIMITIVES:
            raise IdlError(f"{path}: a sequence of sequences of {t}: only of primitive types can be "
                           "given to Foxglove clients")
    wrappers = "".join(f"struct SequenceOf_{t} {{ sequence<{t}> items; }};\n" for t in inner)
    body = NESTED_SEQUENCE.sub(lambda m: f"sequence<afford::idl_compat::SequenceOf_{m.group(1)}>", schema)
    return ("// afford::idl_compat: sequences of sequences, for readers that take none "
            "(scripts/idl_introspect.py)\nmodule afford {\nmodule idl_compat {\n" + wrappers +
            "};\n};\n" + body)


def gen_traits(root, out, path):
    p, includes = parse(path)
    stem = rel_stem(root, path)
    base = os.path.basename(stem)
    hdr = [f"// Generated by scripts/idl_introspect.py from {stem}.idl. Do not edit.", "#pragma once",
           "", f'#include "{base}.h"', "", "#include <afford/core/message_traits.hpp>"]
    for inc in includes:
        hdr.append(f"#include <{os.path.splitext(inc)[0]}_traits.hpp>")
    hdr += ["", "namespace afford {"]
    src = [f"// Generated by scripts/idl_introspect.py from {stem}.idl. Do not edit.",
           f'#include "{base}_traits.hpp"', f'#include "{base}PubSubTypes.h"', "",
           "#include <afford/core/detail/type_support_impl.hpp>", "", "namespace afford {"]
    schema = wrap_nested_sequences(self_contained(root, path), path)
    if ')afford_idl"' in schema:
        raise IdlError(f"{path}: the text )afford_idl\" cannot be embedded")
    src += ["namespace {", "// This file's types with everything they use, as one IDL text (TypeSupport::idl).",
            f'constexpr std::string_view kIdl = R"afford_idl({schema})afford_idl";', "}  // namespace", ""]
    for e in p.enums:
        q = qualified(e["scope"], e["name"])
        hdr += ["template <>", f"struct JsonCodec<{q}> {{",
                f"  static void to_json(nlohmann::ordered_json& j, const {q}& v, const JsonOptions& o);",
                f"  static void from_json(const nlohmann::ordered_json& j, {q}& v, const std::string& path);",
                "};"]
        ns = "::".join(q.split("::")[:-1])
        src += [f"void JsonCodec<{q}>::to_json(nlohmann::ordered_json& j, const {q}& v, const JsonOptions&) {{",
                "  switch (v) {"]
        for val in e["values"]:
            src.append(f'    case {ns}::{val}: j = "{val}"; return;')
        src += ["  }", "  j = static_cast<long long>(v);  // a value this build does not know", "}", ""]
        # From its name (what to_json writes); a number is refused: it may name no value.
        src += [f"void JsonCodec<{q}>::from_json(const nlohmann::ordered_json& j, {q}& v, const std::string& path) {{",
                '  if (!j.is_string()) json_mismatch(path, "the name of a value", j);',
                "  const auto name = j.get<std::string>();"]
        for val in e["values"]:
            src.append(f'  if (name == "{val}") {{ v = {ns}::{val}; return; }}')
        src += [f'  throw std::invalid_argument(path + ": \'" + name + "\' is none of {", ".join(e["values"])}");',
                "}", ""]
    for s in p.structs:
        q = qualified(s["scope"], s["name"])
        name = "::".join(s["scope"] + [s["name"]])
        pubsub = qualified(s["scope"], s["name"] + "PubSubType")
        hdr += ["template <>", f"struct JsonCodec<{q}> {{",
                f"  static void to_json(nlohmann::ordered_json& j, const {q}& v, const JsonOptions& o);",
                f"  static void from_json(const nlohmann::ordered_json& j, {q}& v, const std::string& path);",
                "};",
                "template <>", f"struct MessageTraits<{q}> {{",
                f'  static constexpr const char* kTypeName = "{name}";',
                f"  static constexpr bool kKeyed = {'true' if s['keyed'] else 'false'};",
                "  static const TypeSupport& support();", "};"]
        src += [f"void JsonCodec<{q}>::to_json(nlohmann::ordered_json& j, const {q}& v, const JsonOptions& o) {{",
                "  j = nlohmann::ordered_json::object();"]
        for m in s["members"]:
            src.append(f'  to_json_value(j["{m["name"]}"], v.{m["name"]}(), o);')
        names = [m["name"] for m in s["members"]]
        src += ["}", f"void JsonCodec<{q}>::from_json(const nlohmann::ordered_json& j, {q}& v, const std::string& path) {{",
                '  if (!j.is_object()) json_mismatch(path, "an object", j);',
                "  for (const auto& [key, x] : j.items()) {"]
        for k, n in enumerate(names):
            src.append(f'    {"if" if k == 0 else "else if"} (key == "{n}") from_json_value(x, v.{n}(), member_path(path, "{n}"));')
        src += [f'    {"else " if names else ""}throw std::invalid_argument(member_path(path, key.c_str()) + ": {name} has no such member (it has: {", ".join(names)})");',
                "  }", "}"]
        src += [f"const TypeSupport& MessageTraits<{q}>::support() {{",
                f"  static const TypeSupport s = detail::make_type_support<{q}, {pubsub}>(",
                f'      "{name}", {"true" if s["keyed"] else "false"}, kIdl);', "  return s;", "}", ""]
    hdr += ["}  // namespace afford", ""]
    src += ["}  // namespace afford", ""]
    out_base = os.path.join(out, stem)
    write_if_changed(out_base + "_traits.hpp", "\n".join(hdr))
    write_if_changed(out_base + "_traits.cpp", "\n".join(src))


def gen_registry(root, out, target, paths):
    lines = [f"// Generated by scripts/idl_introspect.py for target {target}. Do not edit.",
             "#include <afford/core/type_registry.hpp>"]
    adds = []
    for path in paths:
        p, _ = parse(path)
        lines.append(f"#include <{rel_stem(root, path)}_traits.hpp>")
        for s in p.structs:
            adds.append(f"  registry.add(MessageTraits<{qualified(s['scope'], s['name'])}>::support());")
    ident = re.sub(r"\W", "_", target)
    lines += ["", "namespace afford {", f"void register_{ident}(TypeRegistry& registry) {{"] + adds + \
             ["}", "}  // namespace afford", ""]
    write_if_changed(os.path.join(out, f"register_{target}.cpp"), "\n".join(lines))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("mode", choices=["traits", "registry", "check"])
    ap.add_argument("--root", required=True, help="IDL root folder (include paths are relative to it)")
    ap.add_argument("--out", help="output root folder")
    ap.add_argument("--target", help="library target name (registry mode)")
    ap.add_argument("files", nargs="+")
    a = ap.parse_args()
    try:
        if a.mode == "traits":
            for f in a.files:
                gen_traits(a.root, a.out, f)
        elif a.mode == "registry":
            gen_registry(a.root, a.out, a.target, a.files)
        else:
            for f in a.files:
                p, _ = parse(f)
                print(f"{f}: {len(p.structs)} structs, {len(p.enums)} enums")
    except (IdlError, OSError) as e:
        print(f"idl_introspect: error: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
