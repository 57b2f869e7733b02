#!/usr/bin/env python3
"""ctest readme_test: the README's "Using it" block, run line by line as a new user would.

From a folder of its own (links to the checkout's build, components, scenarios and statecharts:
nothing is written into the checkout), on the DDS domain AFFORD_DOMAIN of this test (the README's
`export AFFORD_DOMAIN=42` becomes it), one bash shell runs every line in order; each line's output
and exit status are checked against what the README says it does (EXPECTED below). A README line
without an entry fails the test, so that the two cannot drift apart. Afterwards no process of this
domain may still run.

Run shorter than written: the map's `--minutes 5` as `--minutes 0.2` (the same code path, the end
line says the time ended it). The CAN lines expect what the README says for a kernel without
SocketCAN (the driver exits 69, saying why) where this kernel has no vcan0.

    readme_test.py SOURCE_DIR BUILD_DIR WORK_DIR
"""
import os
import re
import shlex
import subprocess
import sys

SCALE = int(os.environ.get("AFFORD_TEST_TIME_SCALE", "1"))
SHORTER = {"--minutes 5": "--minutes 0.2"}


def has_vcan0():
    return os.path.exists("/sys/class/net/vcan0")


CAN = has_vcan0()

# (a text the line contains, the exit statuses it may end with, a pattern its output must match,
# files it must leave). Output of a line started with & is read at the end (what it printed while
# it ran). Each text matches exactly one README line.
EXPECTED = [
    ("export AFFORD_DOMAIN=", {0}, None, []),
    ("afford-example-talker --set", {0}, r"active on DDS domain", []),
    ("topic echo afford/examples/pose", {0}, r"position", []),
    ("afford component list", {0}, r"talker\s+afford-example-talker", []),
    ("afford component describe", {0}, r"afford/examples/pose\s+afford::msg::", []),
    ("kill $talker", {0}, None, []),
    ("afford doctor", {0}, r"0 failed", []),
    ("afford --help", {0}, r"afford-perception", []),
    ("M=components/robot/models/armar4_like", {0}, None, []),
    ("afford robot info", {0}, r"31", []),
    ("reachability generate", {0}, r"ended: .*minutes", ["rh.afrm"]),
    ("reachability slice", {0}, r"wrote slice\.png", ["slice.png"]),
    ("afford sim render", {0}, r"gravity", ["table.pcd"]),
    ("afford perceive table.pcd", {0}, r"plane", []),
    ("afford-sim-camera --set scene", {0}, r"active on DDS domain", []),
    ("afford-perception &", {0}, r"active on DDS domain", []),
    ("topic echo afford/perception/primitives", {0}, r"primitives:", []),
    ("afford param set afford-perception", {0}, r"segmentation\.cylinders = false \(was true\)", []),
    ("kill $cam $perc", {0}, None, []),
    ("afford-ft-sim", {0}, r"active on DDS domain" if CAN else r"SocketCAN", []),
    ("afford-ft-driver", {0}, r"active on DDS domain" if CAN else r"SocketCAN", []),
    ("topic echo afford/ft/status", {0} if CAN else {1, 69}, r"wrench|state" if CAN else None, []),
    ("kill $ftsim $ft", {0} if CAN else {0, 1}, None, []),
    ("scenario start scenarios/staircase.yaml", {0}, r"grasp_and_step.*solved", []),
    ("scenario start --detach scenarios/table.yaml", {0}, r"runs in the background", []),
    ("scenario status scenarios/table.yaml", {0}, r"perception\s+\S+\s+alive", []),
    ("afford-memory &", {0}, r"active on DDS domain", []),
    ("afford robot look", {0}, r"view", []),
    ("afford memory list", {0}, r"belief: [1-9]\d* surfaces", []),
    ("afford-verify --params", {0}, r"active on DDS domain", []),
    ("afford verify ", {69}, r"MISSING\s+wrench", []),
    ("statechart send stop", {0}, None, []),
    ("kill $verify $memory", {0}, None, []),
    ("scenario stop scenarios/table.yaml", {0}, r"stopped", []),
]


def using_it_block(readme):
    """The lines of the first sh code block after '## Using it', comment-only lines dropped."""
    text = open(readme).read()
    start = text.index("## Using it")
    block = re.search(r"```sh\n(.*?)```", text[start:], re.S).group(1)
    return [l for l in block.splitlines() if l.strip() and not l.lstrip().startswith("#")]


def entry_of(line):
    hits = [e for e in EXPECTED if e[0] in line]
    if len(hits) != 1:
        sys.exit(f"FAIL: README line {line!r} matches {len(hits)} expectations (must be 1)")
    return hits[0]


def script_of(lines, work, domain):
    """One bash script: each line, its output to N.log, its exit status to N.rc."""
    out = ["set +e", f"cd {shlex.quote(work)}"]
    for i, line in enumerate(lines):
        for a, b in SHORTER.items():
            line = line.replace(a, b)
        line = re.sub(r"export AFFORD_DOMAIN=\d+", f"export AFFORD_DOMAIN={domain}", line)
        out.append(f"echo '== {i}: '{shlex.quote(line)}")
        out.append(f"{{ {line}\n}} >{i}.log 2>&1; echo $? >{i}.rc")
    out.append("wait")  # every background line's process has been killed by the README by now
    return "\n".join(out) + "\n"


def processes_of(domain):
    """Processes (pid, command) whose environment says AFFORD_DOMAIN=domain, this one aside."""
    found = []
    for pid in filter(str.isdigit, os.listdir("/proc")):
        if int(pid) in (os.getpid(), os.getppid()):
            continue
        try:
            env = open(f"/proc/{pid}/environ", "rb").read().split(b"\0")
            cmd = open(f"/proc/{pid}/cmdline", "rb").read().replace(b"\0", b" ").decode()
        except OSError:
            continue
        if f"AFFORD_DOMAIN={domain}".encode() in env and "readme_test" not in cmd:
            found.append((pid, cmd))
    return found


def main():
    src, build, work = sys.argv[1:4]
    domain = os.environ["AFFORD_DOMAIN"]
    for name, target in (("build", build), ("components", f"{src}/components"),
                         ("scenarios", f"{src}/scenarios"), ("statecharts", f"{src}/statecharts")):
        os.symlink(target, os.path.join(work, name))
    lines = using_it_block(f"{src}/README.md")
    entries = [entry_of(l) for l in lines]
    unused = [e[0] for e in EXPECTED if e not in entries]
    if unused:
        sys.exit(f"FAIL: expectations for lines the README no longer has: {unused}")
    script = script_of(lines, work, domain)
    try:
        r = subprocess.run(["bash", "-c", script], timeout=900 * SCALE, text=True,
                           capture_output=True)
        print(r.stdout, end="")
    except subprocess.TimeoutExpired as e:
        print((e.stdout or b"").decode() if isinstance(e.stdout, bytes) else (e.stdout or ""))
        sys.exit("FAIL: the README's lines did not end within the time")
    failures = check(lines, entries, work)
    left = processes_of(domain)
    for pid, cmd in left:
        failures.append(f"still running after the README's lines: {pid} {cmd}")
        os.kill(int(pid), 9)
    for f in failures:
        print("FAIL:", f)
    sys.exit(1 if failures else 0)


def check(lines, entries, work):
    failures = []
    for i, (line, (_, rcs, pattern, files)) in enumerate(zip(lines, entries)):
        log = open(os.path.join(work, f"{i}.log"), errors="replace").read()
        rc = int(open(os.path.join(work, f"{i}.rc")).read())
        ok = rc in rcs and (pattern is None or re.search(pattern, log, re.M))
        missing = [f for f in files if not os.path.isfile(os.path.join(work, f))]
        tail = "\n".join(log.splitlines()[-6:])
        print(f"line {i}: {'ok  ' if ok and not missing else 'FAIL'} (exit {rc}) {line.strip()}")
        for l in log.splitlines()[-3:]:
            print(f"    | {l[:150]}")
        if not ok:
            failures.append(f"{line.strip()!r}: exit {rc} (wanted {sorted(rcs)}), output must "
                            f"match {pattern!r}; its last lines:\n{tail}")
        if missing:
            failures.append(f"{line.strip()!r}: left no {missing}")
    return failures


if __name__ == "__main__":
    main()
