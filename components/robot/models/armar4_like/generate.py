#!/usr/bin/env python3
"""Writes armar4_like.urdf: afford's bundled humanoid, after ARMAR-4's proportions (about 1.75 m,
70 kg, 31 DOF: 6-DOF legs, 3-DOF torso, 7-DOF arms, 2-DOF head). Run it after changing a figure:

    python3 generate.py > armar4_like.urdf

Frames: z up, x forward, y to the robot's left, all joint axes along a link axis. At q = 0 the
robot stands straight with the arms hanging, soles on the plane z = 0 of the pelvis-less world
(the pelvis origin is 0.95 m above the soles). Masses are a plausible split of 70 kg over the links
(lower limbs 39%, torso with head 29%, arms 20%, pelvis 13%, as anthropometric tables give for a
robot of this build); inertias are those of the links' collision boxes and cylinders with that mass.
"""
import math

LINKS = []
JOINTS = []


def box_inertia(m, x, y, z):
    return (m * (y * y + z * z) / 12, m * (x * x + z * z) / 12, m * (x * x + y * y) / 12)


def cyl_inertia(m, r, h):  # about its centre, axis along z
    side = m * (3 * r * r + h * h) / 12
    return (side, side, m * r * r / 2)


def link(name, mass, com, inertia, collision=None):
    LINKS.append((name, mass, com, inertia, collision))


def joint(name, kind, parent, child, xyz, axis=None, lower=None, upper=None, effort=150, velocity=3.0, rpy=(0, 0, 0)):
    JOINTS.append((name, kind, parent, child, xyz, rpy, axis, lower, upper, effort, velocity))


def limb(name, mass, length, radius):
    """A link hanging down from its joint: a cylinder of the given length along -z."""
    com = (0, 0, -length / 2)
    return dict(name=name, mass=mass, com=com, inertia=cyl_inertia(mass, radius, length),
                collision=("cylinder", (0, 0, -length / 2), (radius, length)))


def add(l):
    link(l["name"], l["mass"], l["com"], l["inertia"], l["collision"])


# Dimensions (m)
HIP_Y, HIP_Z = 0.10, -0.05
THIGH, SHANK, ANKLE_H = 0.42, 0.40, 0.08
TORSO_Z, CHEST_H = 0.08, 0.40
SHOULDER_Y, SHOULDER_Z = 0.21, 0.32
UPPER_ARM, FOREARM, HAND = 0.30, 0.28, 0.18
NECK_Z = CHEST_H

link("pelvis", 9.0, (0, 0, 0), box_inertia(9.0, 0.20, 0.30, 0.16), ("box", (0, 0, 0), (0.20, 0.30, 0.16)))

for side, s in (("l", 1), ("r", -1)):
    link(f"{side}_hip_yaw_link", 1.0, (0, 0, -0.03), box_inertia(1.0, 0.08, 0.08, 0.06))
    link(f"{side}_hip_roll_link", 1.2, (0, 0, 0), box_inertia(1.2, 0.10, 0.08, 0.08))
    add(limb(f"{side}_thigh", 6.0, THIGH, 0.065))
    add(limb(f"{side}_shank", 3.5, SHANK, 0.05))
    link(f"{side}_ankle_link", 0.6, (0, 0, 0), box_inertia(0.6, 0.06, 0.06, 0.05))
    link(f"{side}_foot", 1.4, (0.02, 0, -0.05), box_inertia(1.4, 0.24, 0.11, 0.06),
         ("box", (0.02, 0, -0.05), (0.24, 0.11, 0.06)))
    link(f"{side}_sole", 0.0, (0, 0, 0), (0, 0, 0))
    joint(f"{side}_hip_yaw", "revolute", "pelvis", f"{side}_hip_yaw_link", (0, s * HIP_Y, HIP_Z), (0, 0, 1), -0.8, 0.8, 120)
    joint(f"{side}_hip_roll", "revolute", f"{side}_hip_yaw_link", f"{side}_hip_roll_link", (0, 0, -0.06), (1, 0, 0),
          *((-0.4, 0.6) if s > 0 else (-0.6, 0.4)), 180)
    joint(f"{side}_hip_pitch", "revolute", f"{side}_hip_roll_link", f"{side}_thigh", (0, 0, 0), (0, 1, 0), -2.0, 0.5, 200)
    joint(f"{side}_knee", "revolute", f"{side}_thigh", f"{side}_shank", (0, 0, -THIGH + 0.06), (0, 1, 0), 0.0, 2.4, 200)
    joint(f"{side}_ankle_pitch", "revolute", f"{side}_shank", f"{side}_ankle_link", (0, 0, -SHANK), (0, 1, 0), -0.8, 0.8, 150)
    joint(f"{side}_ankle_roll", "revolute", f"{side}_ankle_link", f"{side}_foot", (0, 0, 0), (1, 0, 0), -0.4, 0.4, 100)
    joint(f"{side}_sole_joint", "fixed", f"{side}_foot", f"{side}_sole", (0, 0, -ANKLE_H))

link("torso_yaw_link", 1.5, (0, 0, 0.03), box_inertia(1.5, 0.12, 0.12, 0.06))
link("torso_pitch_link", 1.5, (0, 0, 0), box_inertia(1.5, 0.12, 0.14, 0.08))
link("chest", 14.0, (0, 0, CHEST_H / 2), box_inertia(14.0, 0.24, 0.36, CHEST_H),
     ("box", (0, 0, CHEST_H / 2), (0.24, 0.36, CHEST_H)))
joint("torso_yaw", "revolute", "pelvis", "torso_yaw_link", (0, 0, TORSO_Z), (0, 0, 1), -1.0, 1.0, 150)
joint("torso_pitch", "revolute", "torso_yaw_link", "torso_pitch_link", (0, 0, 0.04), (0, 1, 0), -0.3, 1.0, 200)
joint("torso_roll", "revolute", "torso_pitch_link", "chest", (0, 0, 0), (1, 0, 0), -0.4, 0.4, 200)

link("neck_link", 0.5, (0, 0, 0.03), box_inertia(0.5, 0.06, 0.06, 0.06))
link("head", 2.5, (0.02, 0, 0.10), box_inertia(2.5, 0.20, 0.18, 0.20), ("box", (0.02, 0, 0.10), (0.20, 0.18, 0.20)))
link("head_camera", 0.0, (0, 0, 0), (0, 0, 0))
joint("neck_yaw", "revolute", "chest", "neck_link", (0, 0, NECK_Z), (0, 0, 1), -1.2, 1.2, 20)
joint("neck_pitch", "revolute", "neck_link", "head", (0, 0, 0.06), (0, 1, 0), -0.5, 0.8, 20)
# An optical camera frame: z forward, x right, y down (rpy turns the head frame into it).
joint("head_camera_joint", "fixed", "head", "head_camera", (0.10, 0, 0.12), rpy=(-math.pi / 2, 0, -math.pi / 2))


def rpy_of(cols):
    """URDF rpy of the rotation whose columns are the given unit vectors."""
    r = [[cols[j][i] for j in range(3)] for i in range(3)]
    pitch = math.asin(max(-1.0, min(1.0, -r[2][0])))
    if abs(r[2][0]) > 1 - 1e-12:  # gimbal lock: roll and yaw share one axis, put it all in roll
        roll = math.atan2(r[0][1], r[1][1]) if r[2][0] < 0 else math.atan2(-r[0][1], r[1][1])
        return (roll, pitch, 0.0)
    roll = math.atan2(r[2][1], r[2][2])
    yaw = math.atan2(r[1][0], r[0][0])
    return (roll, pitch, yaw)


for side, s in (("l", 1), ("r", -1)):
    link(f"{side}_shoulder_pitch_link", 1.0, (0, 0, 0), box_inertia(1.0, 0.08, 0.08, 0.08))
    link(f"{side}_shoulder_roll_link", 1.0, (0, 0, -0.04), box_inertia(1.0, 0.08, 0.08, 0.08))
    add(limb(f"{side}_upper_arm", 2.2, UPPER_ARM, 0.045))
    add(limb(f"{side}_forearm", 1.4, FOREARM, 0.04))
    link(f"{side}_wrist_yaw_link", 0.4, (0, 0, -0.02), box_inertia(0.4, 0.05, 0.05, 0.04))
    link(f"{side}_wrist_pitch_link", 0.4, (0, 0, 0), box_inertia(0.4, 0.05, 0.05, 0.04))
    link(f"{side}_hand", 0.6, (0, 0, -HAND / 2), box_inertia(0.6, 0.09, 0.03, HAND),
         ("box", (0, 0, -HAND / 2), (0.09, 0.03, HAND)))
    link(f"{side}_tcp", 0.0, (0, 0, 0), (0, 0, 0))
    joint(f"{side}_shoulder_pitch", "revolute", "chest", f"{side}_shoulder_pitch_link", (0, s * SHOULDER_Y, SHOULDER_Z),
          (0, 1, 0), -3.0, 1.0, 100)
    joint(f"{side}_shoulder_roll", "revolute", f"{side}_shoulder_pitch_link", f"{side}_shoulder_roll_link", (0, s * 0.04, 0),
          (1, 0, 0), *((-0.2, 2.8) if s > 0 else (-2.8, 0.2)), 100)
    joint(f"{side}_shoulder_yaw", "revolute", f"{side}_shoulder_roll_link", f"{side}_upper_arm", (0, 0, -0.06), (0, 0, 1),
          -1.6, 1.6, 80)
    joint(f"{side}_elbow", "revolute", f"{side}_upper_arm", f"{side}_forearm", (0, 0, -UPPER_ARM), (0, 1, 0), -2.4, 0.0, 80)
    joint(f"{side}_wrist_yaw", "revolute", f"{side}_forearm", f"{side}_wrist_yaw_link", (0, 0, -FOREARM), (0, 0, 1),
          -1.6, 1.6, 30)
    joint(f"{side}_wrist_pitch", "revolute", f"{side}_wrist_yaw_link", f"{side}_wrist_pitch_link", (0, 0, -0.03), (0, 1, 0),
          -0.8, 0.8, 30)
    joint(f"{side}_wrist_roll", "revolute", f"{side}_wrist_pitch_link", f"{side}_hand", (0, 0, 0), (1, 0, 0), -0.6, 0.6, 30)
    # TCP at the palm centre (Fig. 7 convention: z_eef out of the palm into the hand, y_eef the
    # wrap axis, x_eef along the fingers). The left palm faces -y at q = 0, the right one +y.
    cols = [(0, 0, -1), (-1, 0, 0), (0, 1, 0)] if s > 0 else [(0, 0, -1), (1, 0, 0), (0, -1, 0)]
    joint(f"{side}_tcp_joint", "fixed", f"{side}_hand", f"{side}_tcp", (0, -s * 0.015, -0.09), rpy=rpy_of(cols))


def fmt(v):
    return " ".join(f"{x:.12g}" for x in v)


out = ['<?xml version="1.0"?>',
       "<!-- Generated by components/robot/models/armar4_like/generate.py: edit that, not this. -->",
       '<robot name="armar4_like">']
for name, mass, com, inertia, coll in LINKS:
    out.append(f'  <link name="{name}">')
    if mass > 0:
        ixx, iyy, izz = inertia
        out.append(f'    <inertial><origin xyz="{fmt(com)}" rpy="0 0 0"/><mass value="{mass:.6g}"/>'
                   f'<inertia ixx="{ixx:.6g}" ixy="0" ixz="0" iyy="{iyy:.6g}" iyz="0" izz="{izz:.6g}"/></inertial>')
    if coll:
        kind, xyz, dims = coll
        geom = (f'<box size="{fmt(dims)}"/>' if kind == "box" else
                f'<cylinder radius="{dims[0]:.6g}" length="{dims[1]:.6g}"/>')
        out.append(f'    <collision><origin xyz="{fmt(xyz)}" rpy="0 0 0"/><geometry>{geom}</geometry></collision>')
    out.append("  </link>")
for name, kind, parent, child, xyz, rpy, axis, lower, upper, effort, velocity in JOINTS:
    out.append(f'  <joint name="{name}" type="{kind}">')
    out.append(f'    <parent link="{parent}"/><child link="{child}"/><origin xyz="{fmt(xyz)}" rpy="{fmt(rpy)}"/>')
    if kind != "fixed":
        out.append(f'    <axis xyz="{fmt(axis)}"/><limit lower="{lower:.6g}" upper="{upper:.6g}" '
                   f'effort="{effort:.6g}" velocity="{velocity:.6g}"/>')
    out.append("  </joint>")
out.append("</robot>")
print("\n".join(out))
