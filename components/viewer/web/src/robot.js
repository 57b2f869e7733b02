// The robot from its URDF (urdf-loader, collision shapes: the bundled models have no visual
// meshes), posed by afford/robot/state, and IK solutions as ghosts of it. The URDF's root floats:
// the robot is placed so that its anchor link (the left sole, where the simulator and the IK keep
// the robot planted) is where the state says that end effector is.
import * as THREE from "three";
import URDFLoader from "urdf-loader";
import { matrixOf, times } from "./poses.js";

const kRobotColor = 0xb8bec8;
const kGhostColor = 0x2a9d8f;
const kGhostOpacity = 0.35;

export class Robot {
  // description: the viewer's /robot.json {name, urdf, end_effectors: {name: link}, anchor}
  constructor(description) {
    const loader = new URDFLoader();
    loader.parseVisual = false;
    loader.parseCollision = true;
    this.description = description;
    this.model = loader.parse(description.urdf);
    paint(this.model, new THREE.MeshLambertMaterial({ color: kRobotColor }));
    this.model.matrixAutoUpdate = false;
    const anchor = description.end_effectors[description.anchor];
    if (!anchor) throw new Error(`robot.json: no end effector '${description.anchor}' to stand on`);
    this.anchorLink = anchor.link;
    this.X_EL_anchor = matrixOf(anchor.X_LE).invert();
  }

  // afford::msg::RobotState -> the model's joints and its place in the world. Returns false when
  // the state has no pose of the anchor end effector.
  setState(state) {
    state.joint_names.forEach((n, i) => this.model.joints[n]?.setJointValue(state.positions[i]));
    const anchor = state.end_effectors.find((e) => e.name === this.description.anchor);
    if (!anchor) return false;
    this.X_W_anchorLink = times(matrixOf(anchor.X_WE), this.X_EL_anchor);
    place(this.model, this.anchorLink, this.X_W_anchorLink);
    return true;
  }

  // X_WE: an end effector's TCP in the world in the current state (null: unknown name).
  endEffectorPose(name) {
    const ee = this.description.end_effectors[name];
    const link = ee && this.model.links[ee.link];
    if (!link) return null;
    this.model.updateMatrixWorld(true);
    return times(link.matrixWorld, matrixOf(ee.X_LE));
  }

  // An IK solution (afford::msg::IkReply) as a translucent copy of the robot with the left sole
  // where it is now (the IK keeps the anchor foot planted).
  ghost(reply) {
    if (!this.X_W_anchorLink) return null;
    const g = this.model.clone(true);
    g.userData.sharesGeometry = true;
    paint(g, new THREE.MeshLambertMaterial({
      color: kGhostColor, transparent: true, opacity: kGhostOpacity, depthWrite: false,
    }));
    reply.joint_names.forEach((n, i) => g.joints[n]?.setJointValue(reply.q[i]));
    g.matrixAutoUpdate = false;
    place(g, this.anchorLink, this.X_W_anchorLink);
    return g;
  }
}

// X_W_root so that link's pose is X_W_link: X_W_root = X_W_link * inverse(X_root_link).
function place(model, linkName, X_W_link) {
  const link = model.links[linkName];
  if (!link) return;
  model.matrix.identity();
  model.updateMatrixWorld(true);
  const X_root_link = link.matrixWorld.clone();  // the model's matrix is the identity here
  model.matrix.copy(times(X_W_link, X_root_link.invert()));
  model.matrixWorldNeedsUpdate = true;
}

function paint(model, material) {
  model.traverse((c) => {
    if (!c.isMesh) return;
    c.material = material;
    c.visible = true;
  });
  model.traverse((c) => {
    if (c.isURDFCollider) c.visible = true;
  });
}
