#!/usr/bin/env python3
"""The IDL introspection generator refuses what it cannot represent, naming file and line."""
import os
import subprocess
import sys
import tempfile

script = sys.argv[1]
failed = 0
cases = [
    ("module m { union U switch (long) { case 1: long a; }; };", "not supported", ":1"),
    ("module m {\nstruct S {\n  @optional long a;\n};\n};", "@optional", ":3"),
    ("module m { struct S { long component; }; };", "IDL keyword", ":1"),
    ("module m { struct S { long a }; };", "expected ;", ":1"),
    ("module m { struct S : Base { long a; }; };", "inheritance", ":1"),
    ("module m { struct S { }; };", "no members", ":1"),
]
with tempfile.TemporaryDirectory() as d:
    for text, expect, line in cases:
        path = os.path.join(d, "t.idl")
        with open(path, "w") as f:
            f.write(text)
        r = subprocess.run([sys.executable, script, "check", "--root", d, path], capture_output=True, text=True)
        ok = r.returncode != 0 and expect in r.stderr and (path + line) in r.stderr
        print(("ok  " if ok else "FAIL"), repr(text[:40]), "->", r.stderr.strip())
        failed += not ok
    good = os.path.join(d, "good.idl")
    with open(good, "w") as f:
        f.write('#include "x.idl"\nmodule m { const long N = 4; enum E { A, B };\n'
                'struct S { @key string name; sequence<double, N> v; long long big; double m[3][2]; E e; }; };')
    r = subprocess.run([sys.executable, script, "check", "--root", d, good], capture_output=True, text=True)
    ok = r.returncode == 0 and "1 structs, 1 enums" in r.stdout
    print(("ok  " if ok else "FAIL"), "supported subset ->", r.stdout.strip(), r.stderr.strip())
    failed += not ok
total = len(cases) + 1
print(f"{total - failed} passed, {failed} failed")
sys.exit(1 if failed else 0)
