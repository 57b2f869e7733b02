#!/usr/bin/env python3
"""Writes the libFuzzer targets' kept corpus (tests/fuzz/corpus/<target>/): small valid seeds and
the inputs of the bugs that the hostile-input review (issue 25) found, one file each, so that
fuzz_<target>_corpus_test replays them in every build. Deterministic; run it again after changing
it, and commit what it writes. A finding of scripts/fuzz-nightly.sh is kept by copying it into the
target's folder under a name that says what it found.

usage: make_corpus.py OUT_DIR MAP_SEED   (MAP_SEED: a small real .afrm, e.g. from
       afford reachability generate --samples 200 with a tiny grid; see docs/testing.md)
"""
import os
import struct
import sys


def lzf_literals(data):
    """An LZF block of literal runs only (control byte n < 32: n + 1 literal bytes follow)."""
    out = bytearray()
    for i in range(0, len(data), 32):
        chunk = data[i:i + 32]
        out.append(len(chunk) - 1)
        out += chunk
    return bytes(out)


def pcd(fields="x y z", size="4 4 4", typ="F F F", count="1 1 1", width="3", height="1",
        points=None, data="ascii"):
    return ("# .PCD v0.7\nVERSION 0.7\nFIELDS %s\nSIZE %s\nTYPE %s\nCOUNT %s\nWIDTH %s\n"
            "HEIGHT %s\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS %s\nDATA %s\n" %
            (fields, size, typ, count, width, height, points or width, data)).encode()


def cloud_corpus():
    pts = struct.pack("<9f", 0.1, 0.2, 1.0, 0.3, 0.1, 1.2, -0.2, 0.0, 0.9)
    lzf = lzf_literals(pts)
    soa = struct.pack("<3f", 0.1, 0.3, -0.2) + struct.pack("<3f", 0.2, 0.1, 0.0) + \
        struct.pack("<3f", 1.0, 1.2, 0.9)  # PCL's compressed layout: field by field
    soa_lzf = lzf_literals(soa)
    ply_ascii = (b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                 b"property float z\nend_header\n0.1 0.2 1.0\n0.3 0.1 1.2\n-0.2 0 0.9\n")
    ply_bin = (b"ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
               b"property float y\nproperty float z\nend_header\n") + pts
    return {
        "seed_ascii.pcd": pcd() + b"0.1 0.2 1.0\n0.3 0.1 1.2\n-0.2 0 0.9\n",
        "seed_binary.pcd": pcd(data="binary") + pts,
        "seed_compressed.pcd": pcd(data="binary_compressed") +
        struct.pack("<II", len(soa_lzf), len(soa)) + soa_lzf,
        "seed_ascii.ply": ply_ascii,
        "seed_binary.ply": ply_bin,
        # The review's crashes: signs and overflow in the counts (std::stoull took "-1").
        "regress_negative_width.pcd": pcd(width="-1", height="-1", points="1") + b"0 0 1\n",
        "regress_negative_size.pcd": pcd(size="-4 4 4", data="binary") + pts,
        "regress_negative_count.pcd": pcd(count="-1 1 1", data="binary") + pts,
        "regress_overflowing_points.pcd": pcd(width="18446744073709551617", height="1") + b"0 0 1\n",
        "regress_ply_element_past_2_32.ply": ply_ascii.replace(b"vertex 3", b"vertex 4294967301"),
        "regress_ply_unknown_type.ply": ply_ascii.replace(b"property float x", b"property quad x"),
        # Silently accepted: trailing data, a corrupt compressed block, a header line without end.
        "regress_trailing_binary.pcd": pcd(data="binary") + pts + b"\0" * 5000,
        "regress_trailing_ascii.pcd": pcd() + b"0.1 0.2 1.0\n0.3 0.1 1.2\n-0.2 0 0.9\n1 1 1\n",
        "regress_corrupt_lzf.pcd": pcd(data="binary_compressed") +
        struct.pack("<II", len(lzf), len(pts)) + bytes([0xE0, 0xFF, 0x10]) + lzf[3:],
        "regress_lzf_ratio.pcd": pcd(width="1000000", data="binary_compressed") +
        struct.pack("<II", 4, 12000000) + b"\x03abcd",
        "regress_endless_header_line.pcd": b"# " + b"x" * 70000,
    }


def urdf(body):
    return ('<?xml version="1.0"?>\n<robot name="fuzz">\n%s\n</robot>\n' % body).encode()


LINK = ('<link name="%s"><inertial><mass value="%s"/><origin xyz="0 0 0"/><inertia ixx="1" '
        'ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>'
        '<collision><geometry><box size="%s"/></geometry></collision></link>')
JOINT = ('<joint name="%s" type="revolute"><parent link="%s"/><child link="%s"/>'
         '<origin xyz="0 0 0.1"/><axis xyz="%s"/><limit lower="-1" upper="1" effort="1" '
         'velocity="1"/></joint>')


def two_links(mass="1", axis="0 0 1", size="0.1 0.1 0.1"):
    return urdf(LINK % ("base", "2", "0.1 0.1 0.1") + LINK % ("arm", mass, size) +
                JOINT % ("j", "base", "arm", axis))


def urdf_corpus():
    return {
        "seed_two_links.urdf": two_links(),
        "regress_nested_2000_deep.urdf": urdf("<a>" * 2000 + "</a>" * 2000),
        "regress_nan_mass.urdf": two_links(mass="nan"),
        "regress_inf_mass.urdf": two_links(mass="inf"),
        "regress_zero_axis.urdf": two_links(axis="0 0 0"),
        "regress_huge_axis.urdf": two_links(axis="1e308 1e308 0"),
        "regress_negative_box.urdf": two_links(size="-0.1 0.1 0.1"),
        "regress_two_parents.urdf": urdf(
            LINK % ("base", "1", "0.1 0.1 0.1") + LINK % ("b", "1", "0.1 0.1 0.1") +
            LINK % ("c", "1", "0.1 0.1 0.1") + JOINT % ("j1", "base", "c", "0 0 1") +
            JOINT % ("j2", "b", "c", "0 0 1") + JOINT % ("j3", "base", "b", "0 0 1")),
        "regress_cycle.urdf": urdf(
            LINK % ("base", "1", "0.1 0.1 0.1") + LINK % ("a", "1", "0.1 0.1 0.1") +
            LINK % ("b", "1", "0.1 0.1 0.1") + JOINT % ("j1", "a", "b", "0 0 1") +
            JOINT % ("j2", "b", "a", "0 0 1")),
    }


def expression_corpus():
    return {
        "seed_compare.txt": b"x + 1 > 2 && In('idle')",
        "seed_strings.txt": b"'push' + 'ed' == 'pushed' || !(x == 2.5)",
        "seed_arith.txt": b"-(x * 3 - 1) / 2 % 4 >= -x",
        "regress_parens_2000_deep.txt": b"(" * 2000 + b"1" + b")" * 2000,
        "regress_not_2000_deep.txt": b"!" * 2000 + b"true",
        "regress_minus_2000_deep.txt": b"-" * 2000 + b"1",
        "regress_chain_of_2000.txt": b"1 + " * 2000 + b"1",
        "regress_division_by_zero.txt": b"x / 0",
        "regress_unknown_variable.txt": b"y + 1",
    }


def map_fields(seed):
    """Offsets of the grid's min/max (6 doubles) and cell size in a map file's header."""
    pos = 16  # magic, version, header length
    def skip_str(p):
        return p + 4 + struct.unpack_from("<I", seed, p)[0]
    pos = skip_str(pos) + 8          # robot name, urdf hash
    pos = skip_str(skip_str(pos))    # end effector, frame
    pos += 8 + 1                     # stance width, kind
    return pos, pos + 48             # min/max (6 f64), cell (f64)


def map_corpus(seed):
    grid, cell = map_fields(seed)
    def with_doubles(offset, values):
        b = bytearray(seed)
        struct.pack_into("<%dd" % len(values), b, offset, *values)
        return bytes(b)  # the target puts the right checksum on a second pass
    lo = struct.unpack_from("<6d", seed, grid)
    return {
        "seed_tiny.afrm": seed,
        "regress_zero_width_grid.afrm": with_doubles(grid, (0, lo[1], lo[2], 1e-12) + lo[4:]),
        "regress_absurd_bounds.afrm": with_doubles(grid, (-2147483648.0,) + lo[1:]),
        "regress_nan_cell.afrm": with_doubles(cell, (float("nan"),)),
        "regress_truncated.afrm": seed[:len(seed) // 2],
        "regress_bad_magic.afrm": b"NOTAMAP!" + seed[8:],
    }


def main():
    out, map_seed = sys.argv[1], sys.argv[2]
    with open(map_seed, "rb") as f:
        seed = f.read()
    for target, files in (("cloud_headers", cloud_corpus()), ("urdf", urdf_corpus()),
                          ("expression", expression_corpus()), ("map", map_corpus(seed))):
        d = os.path.join(out, target)
        os.makedirs(d, exist_ok=True)
        for name, data in files.items():
            with open(os.path.join(d, name), "wb") as f:
                f.write(data)
        print("%s: %d files" % (target, len(files)))


if __name__ == "__main__":
    main()
