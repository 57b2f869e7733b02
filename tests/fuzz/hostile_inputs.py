#!/usr/bin/env python3
"""Hostile inputs against the CLI and the processes (issue 25): malformed point clouds, URDFs, map
files, statecharts, scenarios, special files as inputs and outputs, and absurd numbers. Each case is
made here (a corpus generator: nothing is stored), run under a timeout and a memory limit, and
must end as it is marked:

- invalid: a clear error: exit 1, 64, 65, 70 or 78 (never 0, never a signal, never a timeout),
  and, where the case names a file, the message names it;
- valid: exit 0 within the timeout (inputs near the bounds that must still pass: a 50,000-link
  URDF, a chart of 100,000 states);
- stopped: SIGTERM while the process loads ends it within 1 s, not by the signal.

Files given as outputs must be left as they were (a device stays a device).

    hostile_inputs.py BIN_DIR [--only SUBSTRING] [--list] [--keep DIR]

Exit 0 when every case ends as marked; 1 with a line per failing case otherwise.
"""
import argparse
import fcntl
import os
import re
import resource
import shutil
import signal
import stat
import struct
import subprocess
import sys
import tempfile
import time

TIMEOUT_S = 30  # per case: the slowest valid case takes ~3 s idle
MEMORY_BYTES = 4 << 30  # RLIMIT_AS of each run: a reader without bounds dies here, not the machine
ERROR_CODES = {1, 64, 65, 70, 73, 78}

ROBOT_URDF_HEAD = '<?xml version="1.0"?>\n<robot name="fuzz">\n'
LINK = ('<link name="{n}"><inertial><mass value="{m}"/>'
        '<inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>{c}</link>\n')
JOINT = ('<joint name="j{n}" type="revolute"><parent link="{p}"/><child link="{c}"/>'
         '<origin xyz="0 0 0.1"/><axis xyz="{a}"/>'
         '<limit lower="-1" upper="1" effort="1" velocity="1"/></joint>\n')


STOP_WITHIN_S = 1.0  # a process told to stop (SIGTERM) while it loads ends within this


def valid_at_most_input(text):
    """`afford perceive`'s "N points (W x H), M valid": M <= N."""
    m = re.search(r"(\d+) points \(\d+ x \d+\), (\d+) valid", text)
    if not m:
        return "no 'N points (W x H), M valid' line"
    if int(m.group(2)) > int(m.group(1)):
        return "%s valid of %s input points" % (m.group(2), m.group(1))
    return None


class Case:
    def __init__(self, name, argv, expect, names=None, check=None, timeout=TIMEOUT_S,
                 stop_after=None, out_check=None):
        self.name, self.argv, self.expect = name, argv, expect
        self.out_check = out_check
        self.names = names  # a file the error message must name
        self.check = check  # after the run: a function returning an error text or None
        self.timeout = timeout
        self.stop_after = stop_after  # expect "stopped": SIGTERM this long after the start


# ---------------------------------------------------------------------------------- generators

def pcd(width, height, points, size="4 4 4", count="1 1 1", data="binary", body=b"\0" * 12):
    head = ("# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE %s\nTYPE F F F\nCOUNT %s\nWIDTH %s\n"
            "HEIGHT %s\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS %s\nDATA %s\n"
            % (size, count, width, height, points, data))
    return head.encode() + body


def ply(count, props="property float x\nproperty float y\nproperty float z\n",
        fmt="binary_little_endian", body=b"\0" * 12):
    return ("ply\nformat %s 1.0\nelement vertex %s\n%send_header\n" % (fmt, count, props)).encode() + body


def urdf_chain(n, mass="1", axis="0 0 1", collision=""):
    parts = [ROBOT_URDF_HEAD]
    for i in range(n):
        parts.append(LINK.format(n="l%d" % i, m=mass, c=collision))
    for i in range(1, n):
        parts.append(JOINT.format(n=i, p="l%d" % (i - 1), c="l%d" % i, a=axis))
    parts.append("</robot>\n")
    return "".join(parts).encode()


def urdf_nested(depth):
    return (ROBOT_URDF_HEAD + LINK.format(n="base", m="1", c="") + "<a>" * depth + "</a>" * depth
            + "</robot>\n").encode()


def scxml(body, datamodel=""):
    return ('<?xml version="1.0"?>\n<scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0" '
            'initial="s0" name="fuzz">%s%s</scxml>\n' % (datamodel, body)).encode()


def map_with_grid(template, lo, hi):
    """The map file `template` with its grid bounds replaced (the checksum made valid again)."""
    buf = bytearray(open(template, "rb").read())
    pos = 16
    for _ in range(1):  # robot name
        n = struct.unpack_from("<I", buf, pos)[0]
        pos += 4 + n
    pos += 8  # urdf hash
    for _ in range(2):  # end effector, frame
        n = struct.unpack_from("<I", buf, pos)[0]
        pos += 4 + n
    pos += 8 + 1  # stance width, kind
    struct.pack_into("<3d", buf, pos, *lo)
    struct.pack_into("<3d", buf, pos + 24, *hi)
    h = 1469598103934665603  # the map format's FNV-1a basis (reachability/src/map.cpp)
    for b in buf[:-8]:
        h = ((h ^ b) * 1099511628211) & 0xFFFFFFFFFFFFFFFF
    struct.pack_into("<Q", buf, len(buf) - 8, h)
    return bytes(buf)


# ---------------------------------------------------------------------------------- the cases

def cases(bin_dir, d):
    afford = os.path.join(bin_dir, "afford")
    out = []

    def write(name, data):
        p = os.path.join(d, name)
        with open(p, "wb") as f:
            f.write(data)
        return p

    def link(name, target):
        p = os.path.join(d, name)
        os.symlink(target, p)
        return p

    # Point clouds: header counts that std::stoull wrapped, PLY counts past 2^32, sizes that lie.
    for key, args in [("width", ("-1", "1", "1")), ("height", ("1", "-1", "1")),
                      ("points", ("1", "1", "-1"))]:
        p = write("neg-%s.pcd" % key, pcd(*args))
        out.append(Case("pcd negative " + key, [afford, "perceive", p], "invalid", names=p))
    p = write("neg-size.pcd", pcd(1, 1, 1, size="4 -4 4"))
    out.append(Case("pcd negative SIZE", [afford, "perceive", p], "invalid", names=p))
    p = write("neg-count.pcd", pcd(1, 1, 1, count="1 -1 1"))
    out.append(Case("pcd negative COUNT", [afford, "perceive", p], "invalid", names=p))
    p = write("size3.pcd", pcd(1, 1, 1, size="3 4 4"))
    out.append(Case("pcd SIZE 3", [afford, "perceive", p], "invalid", names=p))
    p = write("huge.pcd", pcd(4294967296, 4294967296, 0))
    out.append(Case("pcd 2^32 x 2^32", [afford, "perceive", p], "invalid", names=p))
    p = write("trunc.pcd", pcd(100, 1, 100))
    out.append(Case("pcd truncated binary", [afford, "perceive", p], "invalid", names=p))
    p = write("big-vertex.ply", ply(4294967301))
    out.append(Case("ply element vertex 2^32+5", [afford, "perceive", p], "invalid", names=p))
    p = write("ply-type.ply", ply(1, props="property float x\nproperty quad y\nproperty float z\n"))
    out.append(Case("ply unknown property type", [afford, "perceive", p], "invalid", names=p))
    p = write("ply-trunc.ply", ply(1000))
    out.append(Case("ply truncated binary", [afford, "perceive", p], "invalid", names=p))
    p = write("ply-noend.ply", b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n")
    out.append(Case("ply without end_header", [afford, "perceive", p], "invalid", names=p))
    p = link("zero.pcd", "/dev/zero")
    out.append(Case("/dev/zero as a cloud", [afford, "perceive", p], "invalid", names=p))
    # Passed silently: trailing data (PCL pads binary files to a page: real ones end 3.9 KB after
    # the last point), a corrupt LZF block, an ascii body longer than its POINTS.
    p = write("trailing.pcd", pcd(1, 1, 1, body=b"\0" * (12 + 5000)))
    out.append(Case("pcd trailing binary data", [afford, "perceive", p], "invalid", names=p))
    p = write("trailing-ascii.pcd", pcd(1, 1, 1, data="ascii", body=b"0 0 1\n1 1 1\n"))
    out.append(Case("pcd trailing ascii lines", [afford, "perceive", p], "invalid", names=p))
    lzf = bytes([0xE0, 0xFF, 0x10]) + bytes([8]) + b"\0" * 9  # a back reference before the start
    p = write("bad-lzf.pcd", pcd(1, 1, 1, data="binary_compressed",
                                 body=struct.pack("<II", len(lzf), 12) + lzf))
    out.append(Case("pcd corrupt compressed data", [afford, "perceive", p], "invalid", names=p))
    # An unorganized cloud: at most its own points are valid (its range image reported more).
    rows = b"".join(b"%.3f %.3f 1.5\n" % (0.01 * (i % 20), 0.01 * (i // 20)) for i in range(400))
    p = write("unorganized.pcd", pcd(400, 1, 400, data="ascii", body=rows))
    out.append(Case("unorganized cloud: valid <= input", [afford, "perceive", p], "valid",
                    out_check=valid_at_most_input))

    # URDFs: nesting that overflowed the parser's stack, a long chain (was quadratic), bad numbers.
    robot = [afford, "robot", "info"]
    p = write("nested.urdf", urdf_nested(40000))
    out.append(Case("urdf nested 40000 deep", robot + [p], "invalid", names=p))
    p = write("chain.urdf", urdf_chain(50000))
    out.append(Case("urdf chain of 50000 links", robot + [p], "valid", timeout=20))
    # Two parents of one link, a cycle beside the tree, an inertial urdfdom could not read.
    two = urdf_chain(3).replace(b"</robot>", JOINT.format(n=9, p="l0", c="l2", a="0 0 1").encode() +
                                b"</robot>")
    p = write("two-parents.urdf", two)
    out.append(Case("urdf link with two parents", robot + [p], "invalid", names=p))
    cyc = urdf_chain(2).replace(b"</robot>", (LINK.format(n="a", m="1", c="") +
                                               LINK.format(n="b", m="1", c="") +
                                               JOINT.format(n=7, p="a", c="b", a="0 0 1") +
                                               JOINT.format(n=8, p="b", c="a", a="0 0 1") +
                                               "</robot>").encode())
    p = write("cycle.urdf", cyc)
    out.append(Case("urdf cycle beside the tree", robot + [p], "invalid", names=p))
    p = write("nan-mass-origin.urdf", urdf_chain(3, mass="nan").replace(
        b"<mass", b'<origin xyz="0 0 0"/><mass'))
    out.append(Case("urdf nan mass after an origin", robot + [p], "invalid", names=p))
    for what, kw in [("nan mass", {"mass": "nan"}), ("inf mass", {"mass": "inf"}),
                     ("zero axis", {"axis": "0 0 0"}), ("huge axis", {"axis": "1e200 1e200 0"}),
                     ("negative box", {"collision": '<collision><geometry><box size="-1 1 1"/>'
                                                    '</geometry></collision>'})]:
        p = write("bad-%s.urdf" % what.replace(" ", "-"), urdf_chain(3, **kw))
        out.append(Case("urdf " + what, robot + [p], "invalid", names=p))
    # SIGTERM while a component loads (a 100,000-link URDF: seconds of parsing) ends it at once.
    p = write("chain100k.urdf", urdf_chain(100000))
    desc = write("chain100k.yaml", b"robot: fuzz\nurdf: chain100k.urdf\nend_effectors: {}\n")
    out.append(Case("SIGTERM while loading a URDF", [os.path.join(bin_dir, "afford-sim-robot"),
                                                     "--set", "robot=" + desc], "stopped",
                    stop_after=1.0))
    p = link("zero.urdf", "/dev/zero")
    out.append(Case("/dev/zero as a URDF", robot + [p], "invalid", names=p))
    big = os.path.join(d, "big.urdf")
    with open(big, "wb") as f:
        f.truncate(40 << 20)  # sparse: 40 MB of nothing, over the URDF size limit
    out.append(Case("a 40 MB URDF", robot + [big], "invalid", names=big))

    # Statecharts: expressions nested or chained past the engine's bounds, an eventless loop, a
    # delay whose nanoseconds overflow (afford statechart check: load and validate, no DDS).
    check = [afford, "statechart", "check"]
    for what, expr in [("parentheses", "(" * 2000 + "1" + ")" * 2000), ("not", "!" * 2000 + "true"),
                       ("minus", "-" * 2000 + "1"), ("chain", "1" + " + 1" * 60000)]:
        p = write("expr-%s.scxml" % what, scxml(
            '<state id="s0"><transition cond="%s" target="s1"/></state><final id="s1"/>' % expr))
        out.append(Case("scxml expression " + what, check + [p], "invalid", names=p))
    p = write("delay.scxml", scxml('<state id="s0"><onentry><send event="e" delay="10000000000s"/>'
                                   '</onentry></state>'))
    out.append(Case("scxml delay 1e10 s", check + [p], "invalid", names=p))
    p = write("loop.scxml", scxml('<state id="s0"><transition target="s1"/></state>'
                                  '<state id="s1"><transition target="s0"/></state>'))
    out.append(Case("scxml eventless loop", check + ["--run", p], "invalid", names=p))
    states = "".join('<state id="s%d"><transition event="e" target="s%d"/></state>' % (i, i + 1)
                     for i in range(100000)) + '<final id="s100000"/>'
    p = write("states.scxml", scxml(states))
    out.append(Case("scxml of 100000 states", check + [p], "valid", timeout=20))
    p = link("zero.scxml", "/dev/zero")
    out.append(Case("/dev/zero as a chart", check + [p], "invalid", names=p))

    # Maps: headers with a valid checksum and absurd grids.
    template = os.path.join(d, "tiny.afrm")
    models = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "components",
                          "robot", "models", "armar4_like", "armar4_like.yaml")
    other = os.path.join(d, "tiny-2.afrm")  # another seed: the two merge
    for seed, f in (("1", template), ("2", other)):
        subprocess.run([afford, "reachability", "generate", "--robot", models, "--eef",
                        "right_hand", "--coarse", "--samples", "2000", "--seed", seed, "-q", "-o",
                        f], check=True, stdout=subprocess.DEVNULL, timeout=120)
    for what, lo, hi in [("zero-width", (0, -1, 0), (1e-12, 1, 2)),
                         ("absurd", (-2147483648.0, -1, 0), (1, 1, 2))]:
        p = write("map-%s.afrm" % what, map_with_grid(template, lo, hi))
        out.append(Case("map %s grid: info" % what, [afford, "reachability", "info", p], "invalid",
                        names=p))
        out.append(Case("map %s grid: slice" % what, [afford, "reachability", "slice", p, "-o",
                                                      os.path.join(d, "s.png")], "invalid",
                        names=p))
    p = link("zero.afrm", "/dev/zero")
    out.append(Case("/dev/zero as a map", [afford, "reachability", "info", p], "invalid", names=p))
    out.append(Case("generate --samples -1",
                    [afford, "reachability", "generate", "--robot", models, "--eef", "right_hand",
                     "--coarse", "--samples", "-1", "-o", os.path.join(d, "neg.afrm")], "invalid"))

    out.append(Case("generate --stance-width nan",
                    [afford, "reachability", "generate", "--robot", models, "--eef", "right_hand",
                     "--coarse", "--stance-width", "nan", "-o", os.path.join(d, "nan.afrm")],
                    "invalid"))
    out.append(Case("fuse --op weighted --weights 1e308",
                    [afford, "reachability", "fuse", "--op", "weighted", "--weights", "1e308",
                     "1e308", template, other, "-o", os.path.join(d, "w.afrm")], "invalid"))

    # Outputs: a device, a symlink or a FIFO is never replaced; a failed write is no success.
    merge = [afford, "reachability", "merge", template, other, "-o"]
    out.append(Case("merge -o /dev/full", merge + ["/dev/full"], "invalid",
                    check=lambda: None if stat.S_ISCHR(os.lstat("/dev/full").st_mode)
                    else "/dev/full is no longer a character device"))
    target = write("victim.txt", b"keep me\n")
    sl = link("out-link.afrm", target)
    out.append(Case("merge -o a symlink", merge + [sl], "invalid",
                    check=lambda: None if open(target, "rb").read() == b"keep me\n"
                    else "the symlink's target was overwritten"))
    fifo = os.path.join(d, "out.fifo")
    os.mkfifo(fifo)
    out.append(Case("merge -o a FIFO", merge + [fifo], "invalid",
                    check=lambda: None if stat.S_ISFIFO(os.lstat(fifo).st_mode)
                    else "the FIFO was replaced"))
    out.append(Case("slice -o /dev/full", [afford, "reachability", "slice", template, "-o",
                                           "/dev/full"], "invalid"))
    ok = os.path.join(d, "merged.afrm")
    out.append(Case("merge -o a new file", merge + [ok], "valid",
                    check=lambda: None if os.path.getsize(ok) > 0 else "no map written"))

    # Scenarios: restart bounds, durations (`scenario status` validates the file first).
    status = [afford, "scenario", "status"]
    for what, line in [("backoff 1e-9 s", "backoff_s: [1e-9, 1e-9]"),
                       ("backoff 1e308 s", "backoff_s: [1e308, 1e308]"),
                       ("a million restarts", "max_restarts: 1000000"),
                       ("restarts 1e308", "max_restarts: 1e308"),
                       ("task: maybe", "task: maybe")]:
        p = write("scn-%s.yaml" % what.replace(" ", "-"), (
            "scenario: fuzz\ncomponents:\n  - name: a\n    executable: afford-example-talker\n"
            "    restart: always\n    %s\n" % line).encode())
        out.append(Case("scenario " + what, status + [p, "--wait", "0"], "invalid", names=p))
    p = write("scn-ok.yaml", b"scenario: fuzz\ncomponents:\n  - name: a\n"
                             b"    executable: afford-example-talker\n")
    out.append(Case("scenario status --wait nan", status + [p, "--wait", "nan"], "invalid"))
    out.append(Case("topic hz --window -1", [afford, "topic", "hz", "x", "--window", "-1"],
                    "invalid"))

    # Numbers: joint values and gravity that overflow, thresholds that are NaN.
    urdf = os.path.join(os.path.dirname(models), "armar4_like.urdf")
    # A description without an end effector's link: yaml-cpp said "invalid node; first invalid
    # key: "link"", naming no file.
    with open(models) as f:
        desc = f.read().replace("    link: l_tcp", "    #", 1)
    p = write("no-link.yaml", desc.replace("urdf: armar4_like.urdf", "urdf: " + urdf).encode())
    out.append(Case("description without an end effector's link",
                    [afford, "robot", "info", urdf, "-d", p], "invalid", names=p))
    out.append(Case("fk --q joint=1e308", [afford, "robot", "fk", urdf, "-d", models, "--q",
                                           "neck_pitch=1e308", "--frame", "head_camera"],
                    "invalid"))
    cloud = os.path.join(d, "ok.pcd")
    scenes = os.path.join(os.path.dirname(models), "..", "..", "..", "sim", "scenes")
    subprocess.run([afford, "sim", "render", os.path.join(scenes, "staircase.yaml"), "--camera",
                    "front_1m", "-o", cloud], check=True, stdout=subprocess.DEVNULL, timeout=60)
    out.append(Case("perceive --sigma nan", [afford, "perceive", cloud, "--sigma", "nan"],
                    "invalid"))
    out.append(Case("perceive a valid cloud", [afford, "perceive", cloud], "valid"))

    # Scenes and descriptions: special files, duplicate keys.
    p = link("zero.yaml", "/dev/zero")
    out.append(Case("/dev/zero as a scene", [afford, "sim", "info", p], "invalid", names=p))
    p = write("dup.yaml", b"name: a\nname: b\nobjects: []\ncameras: []\n")
    out.append(Case("scene with a duplicate key", [afford, "sim", "info", p], "invalid", names=p))
    return out


# ---------------------------------------------------------------------------------- the runner

SANITIZED = False  # --sanitized: AddressSanitizer maps terabytes of shadow, so RLIMIT_AS cannot hold


def limit_memory():
    if not SANITIZED:
        resource.setrlimit(resource.RLIMIT_AS, (MEMORY_BYTES, MEMORY_BYTES))
    resource.setrlimit(resource.RLIMIT_CORE, (0, 0))


SANITIZER_EXIT = 86  # a sanitizer's report exits with this: not an error code, so a case fails


def sanitizer_env(env):
    """Under AddressSanitizer the same bound as its own limit on the resident set, and a report's
    exit code that no case accepts (ASan's default, 1, is one of ERROR_CODES)."""
    if not SANITIZED:
        return env
    def more(name, opts):
        old = env.get(name, "")
        return (old + ":" if old else "") + opts
    return dict(env, ASAN_OPTIONS=more("ASAN_OPTIONS", "hard_rss_limit_mb=%d:exitcode=%d" % (
        MEMORY_BYTES >> 20, SANITIZER_EXIT)),
        UBSAN_OPTIONS=more("UBSAN_OPTIONS", "exitcode=%d" % SANITIZER_EXIT))


def run_stopped(case, env):
    """Starts the case, sends SIGTERM after stop_after s: it must end within STOP_WITHIN_S, not
    by the signal, and say that it stopped before or while loading."""
    t0 = time.monotonic()
    p = subprocess.Popen(case.argv, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                         preexec_fn=limit_memory, env=env, start_new_session=True)
    time.sleep(case.stop_after)
    p.send_signal(signal.SIGTERM)
    t1 = time.monotonic()
    try:
        out, _ = p.communicate(timeout=STOP_WITHIN_S)
    except subprocess.TimeoutExpired:
        p.kill()
        p.communicate()
        return "still running %.1f s after SIGTERM" % STOP_WITHIN_S, time.monotonic() - t0
    text = out.decode(errors="replace")
    if p.returncode < 0:
        return "killed by signal %d" % -p.returncode, time.monotonic() - t0
    if "stopped while loading" not in text and "stopped before configuring" not in text:
        return "did not stop while loading (exit %d): %s" % (p.returncode, text.strip()[-200:]), \
            time.monotonic() - t0
    return None, t1 - t0 + (time.monotonic() - t1)


def run(case, env):
    if case.stop_after is not None:
        return run_stopped(case, env)
    t0 = time.monotonic()
    try:
        p = subprocess.run(case.argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           timeout=case.timeout, preexec_fn=limit_memory, env=env,
                           start_new_session=True)
    except subprocess.TimeoutExpired:
        return "timed out after %d s" % case.timeout, time.monotonic() - t0
    dt = time.monotonic() - t0
    text = (p.stdout + p.stderr).decode(errors="replace")
    last = text.strip().splitlines()[-1] if text.strip() else ""
    if p.returncode < 0:
        return "killed by signal %d: %s" % (-p.returncode, last), dt
    if case.expect == "valid" and p.returncode != 0:
        return "exit %d on a valid input: %s" % (p.returncode, last), dt
    if case.expect == "invalid":
        if p.returncode == 0:
            return "exit 0 on an invalid input: %s" % last, dt
        if p.returncode not in ERROR_CODES:
            return "exit %d (not an error code): %s" % (p.returncode, last), dt
        if case.names and os.path.basename(case.names) not in text:
            return "the message does not name %s: %s" % (os.path.basename(case.names), last), dt
    for why in (case.check() if case.check else None,
                case.out_check(text) if case.out_check else None):
        if why:
            return why, dt
    return None, dt


def claim_domain():
    """A DDS domain of this run's own (the lock files tests/e2e/lib.sh uses), held until exit."""
    for d in range(100, 233):
        f = open("/tmp/afford-test-domain-%d.lock" % d, "w")
        try:
            fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
            return d, f
        except OSError:
            f.close()
    sys.exit("no free DDS domain id")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("bin_dir")
    ap.add_argument("--only", default="")
    ap.add_argument("--list", action="store_true")
    ap.add_argument("--keep", help="make the corpus in DIR and keep it")
    ap.add_argument("--sanitized", default="",
                    help="the build's AFFORD_SANITIZE (address: the memory bound is ASan's)")
    a = ap.parse_args()
    global SANITIZED
    SANITIZED = "address" in a.sanitized
    d = a.keep or tempfile.mkdtemp(prefix="afford-fuzz-")
    os.makedirs(d, exist_ok=True)
    domain, _lock = claim_domain()
    env = sanitizer_env(dict(os.environ, AFFORD_DOMAIN=str(domain)))
    failed = 0
    try:
        all_cases = [c for c in cases(a.bin_dir, d) if a.only in c.name]
        if a.list:
            for c in all_cases:
                print("%-8s %s" % (c.expect, c.name))
            return 0
        for c in all_cases:
            why, dt = run(c, env)
            print("%-4s %5.1f s  %-8s %s%s" % ("ok" if not why else "FAIL", dt, c.expect, c.name,
                                                "" if not why else ": " + why))
            failed += bool(why)
        print("%d cases, %d failed" % (len(all_cases), failed))
    finally:
        if not a.keep:
            shutil.rmtree(d, ignore_errors=True)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
