// The parts of three.js the rodyn viewer uses, bundled as one script that sets `window.THREE`.
export {
  AmbientLight, ArrowHelper, AxesHelper, BoxGeometry, BufferGeometry, Color, CylinderGeometry,
  DirectionalLight, Float32BufferAttribute, GridHelper, Group, HemisphereLight, Line, LineBasicMaterial,
  LineSegments, Matrix4, Mesh, MeshPhongMaterial, PerspectiveCamera, Quaternion, Scene, SphereGeometry,
  Vector3, WebGLRenderer,
} from 'three';
export { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
