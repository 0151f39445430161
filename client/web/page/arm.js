// The arm in 3D from the URDF (three.js + urdf-loader): the true pose, thick and
// see-through, and inside it, thin and solid, the pose the motor encoders give (the two
// differ by milliradians, so one drawn beside the other would hide it). The URDFs have no
// meshes: each link is drawn as a rod from its frame to the next joint, with a ball at
// each joint.
import * as THREE from "three";
import URDFLoader from "urdf-loader";

function decorate(robot, color, jointColor, opacity, radius) {
  const rod = new THREE.MeshStandardMaterial({ color, transparent: opacity < 1, opacity });
  const ball = new THREE.MeshStandardMaterial({ color: jointColor, transparent: opacity < 1, opacity });
  for (const joint of Object.values(robot.joints)) {
    const parent = joint.parent;
    const length = joint.position.length();
    if (length > 1e-6) {
      const geometry = new THREE.CylinderGeometry(radius, radius, length, 12);
      const mesh = new THREE.Mesh(geometry, rod);
      mesh.position.copy(joint.position).multiplyScalar(0.5);
      mesh.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), joint.position.clone().normalize());
      parent.add(mesh);
    }
    const sphere = new THREE.Mesh(new THREE.SphereGeometry(1.6 * radius, 16, 12), ball);
    joint.add(sphere);
  }
}

export class ArmView {
  constructor(element) {
    this.element = element;
    this.frames = 0;  // frames drawn with a new pose
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(0xfafafa);
    this.camera = new THREE.PerspectiveCamera(45, element.clientWidth / element.clientHeight, 0.01, 20);
    this.camera.position.set(1.3, 0.9, 1.1);
    this.camera.lookAt(0.25, 0.25, 0);
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x666666, 2.0));
    const sun = new THREE.DirectionalLight(0xffffff, 1.5);
    sun.position.set(2, 3, 1);
    this.scene.add(sun);
    const grid = new THREE.GridHelper(2, 20, 0x999999, 0xdddddd);
    this.scene.add(grid);
    this.world = new THREE.Group();
    this.world.rotation.x = -Math.PI / 2;  // URDF z up, three.js y up
    this.scene.add(this.world);
    this.renderer = new THREE.WebGLRenderer({ antialias: false });
    this.renderer.setSize(element.clientWidth, element.clientHeight);
    element.appendChild(this.renderer.domElement);
    this.truth = null;
    this.encoder = null;
    this.pending = null;
  }

  load(description) {
    for (const r of [this.truth, this.encoder]) if (r) this.world.remove(r);
    const loader = new URDFLoader();
    this.truth = loader.parse(description.urdf);
    this.encoder = loader.parse(description.urdf);
    decorate(this.truth, 0x1565c0, 0x0d47a1, 0.35, 0.018);  // blue, thick, see-through
    decorate(this.encoder, 0xef6c00, 0xe65100, 1.0, 0.008);  // orange, thin, solid: inside
    this.world.add(this.truth, this.encoder);
    this.jointNames = description.joint_names;
    this.render();
  }

  // Poses to show at the next frame (only the newest is drawn).
  set(qTrue, qEncoder) {
    this.pending = { qTrue, qEncoder };
  }

  draw() {
    if (!this.pending || !this.truth) return;
    const { qTrue, qEncoder } = this.pending;
    this.pending = null;
    this.jointNames.forEach((name, i) => {
      if (qTrue[i] !== undefined) this.truth.setJointValue(name, qTrue[i]);
      if (qEncoder && qEncoder[i] !== undefined) this.encoder.setJointValue(name, qEncoder[i]);
    });
    this.encoder.visible = !!qEncoder;
    this.render();
    this.frames++;
  }

  render() {
    this.renderer.render(this.scene, this.camera);
  }
}
