// The three.js page of scripts/bench/first-frame.sh: loads puma560.urdf with urdf-loader, poses
// it as LinkLab's Puma 560 preset starts (its "home" angles), lights it, draws it once.
import { Color, DirectionalLight, GridHelper, HemisphereLight, PerspectiveCamera, Scene, WebGLRenderer } from 'three';
import URDFLoader from 'urdf-loader';

const HOME = [0, Math.PI / 4, -Math.PI, 0, Math.PI / 4, 0];

const renderer = new WebGLRenderer({ antialias: true });
renderer.setPixelRatio(window.devicePixelRatio);
renderer.setSize(window.innerWidth, window.innerHeight);
document.body.appendChild(renderer.domElement);

const scene = new Scene();
scene.background = new Color(0x1e2024);
const camera = new PerspectiveCamera(40, window.innerWidth / window.innerHeight, 0.01, 100);
camera.up.set(0, 0, 1);
camera.position.set(2.2, 1.7, 1.5);
camera.lookAt(0.2, 0, 0.6);
scene.add(new HemisphereLight(0xffffff, 0x404040, 1.6));
const sun = new DirectionalLight(0xffffff, 2.2);
sun.position.set(2, 1.5, 3);
scene.add(sun);
const grid = new GridHelper(2, 20, 0x666666, 0x3a3a3a);
grid.rotation.x = Math.PI / 2; // the floor is z = 0
scene.add(grid);

new URDFLoader().load('puma560.urdf', (robot) => {
  HOME.forEach((q, i) => robot.setJointValue(`joint${i + 1}`, q));
  scene.add(robot);
  renderer.render(scene, camera);
});
