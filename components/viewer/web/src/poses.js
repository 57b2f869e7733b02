// Poses of the project's messages as three.js matrices. Frames are named as in docs/notation.md:
// X_AB is frame B in frame A; W world, S stance, C camera (the cloud's frame), P a primitive.
import * as THREE from "three";

const kUnitScale = new THREE.Vector3(1, 1, 1);

// afford::msg::Pose {position, orientation (x, y, z, w)} -> Matrix4.
export function matrixOf(pose) {
  const p = pose.position;
  const q = pose.orientation;
  return new THREE.Matrix4().compose(
    new THREE.Vector3(p.x, p.y, p.z),
    new THREE.Quaternion(q.x, q.y, q.z, q.w).normalize(),
    kUnitScale,
  );
}

// A ⋅ B.
export const times = (a, b) => new THREE.Matrix4().multiplyMatrices(a, b);

// A Primitives message's X_WC (the cloud's frame in the world), or null when it has no robot pose.
export function X_WC_of(primitives) {
  if (!primitives.has_robot_pose) return null;
  return times(matrixOf(primitives.X_WS), matrixOf(primitives.X_SC));
}

// The key that ties a cloud, its primitives and its hypotheses together: the source cloud's stamp.
export const stampKey = (header) => `${header.frame_id}@${header.stamp.sec}.${header.stamp.nanosec}`;

export const stampMs = (header) => header.stamp.sec * 1e3 + header.stamp.nanosec / 1e6;
