// The parts of three.js the rodyn viewer uses (assets/viewer/viewer.js), bundled by build.sh into
// one classic script that defines the global `THREE`.
export {
  BoxGeometry, Color, CylinderGeometry, DirectionalLight, GridHelper, Group, HemisphereLight, Mesh,
  MeshPhongMaterial, PerspectiveCamera, Scene, SphereGeometry, Vector3, WebGLRenderer,
} from 'three';
export { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
