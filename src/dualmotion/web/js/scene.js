// The three.js world: renderer, scene (ground grid, lights) and the one camera
// the main view renders with. The canvas is sized in CSS pixels and the
// camera's aspect follows them, so the matrix we send to the server maps a
// world point to exactly the CSS pixel the pointer reports for it; the device
// pixel ratio only changes how many physical pixels the renderer fills.
//
//   const view = createScene(canvas);
//   view.render();                       // main view
//   view.renderInset(rect, camera, scene) // a second viewport (reference player)

import * as THREE from 'three';

const BACKGROUND = 0xf3f4f7;
const FOV = 50; // degrees, vertical (horizontal on portrait screens)

// The ground grid is drawn by a shader on one large plane rather than as
// GL lines: software renderers (SwiftShader) drop whole lines that cross the
// camera plane, and a shader grid also fades and anti-aliases for free.
const GRID_SHADER = {
  vertexShader: `
    varying vec3 vWorld;
    void main() {
      vec4 world = modelMatrix * vec4(position, 1.0);
      vWorld = world.xyz;
      gl_Position = projectionMatrix * viewMatrix * world;
    }`,
  fragmentShader: `
    uniform vec3 lineColor;
    varying vec3 vWorld;
    float grid(vec2 p, float spacing) {
      vec2 c = p / spacing;
      vec2 d = abs(fract(c - 0.5) - 0.5) / fwidth(c);
      return 1.0 - min(min(d.x, d.y), 1.0);
    }
    void main() {
      float fine = grid(vWorld.xz, 1.0) * 0.22;
      float coarse = grid(vWorld.xz, 5.0) * 0.5;
      float fade = 1.0 - smoothstep(12.0, 38.0, distance(cameraPosition.xz, vWorld.xz));
      gl_FragColor = vec4(lineColor, max(fine, coarse) * fade);
    }`,
};

function groundGrid() {
  const group = new THREE.Group();
  const material = new THREE.ShaderMaterial({
    ...GRID_SHADER,
    uniforms: { lineColor: { value: new THREE.Color(0x8d97a8) } },
    transparent: true,
    depthWrite: false,
    extensions: { derivatives: true },
  });
  const plane = new THREE.Mesh(new THREE.PlaneGeometry(120, 120).rotateX(-Math.PI / 2), material);
  plane.renderOrder = -1;
  group.add(plane);
  // The world's +X (red) and +Z (blue) axes on the ground orient the user.
  for (const [dir, color] of [[[1, 0, 0], 0xd9534f], [[0, 0, 1], 0x4a6fd1]]) {
    const geometry = new THREE.BufferGeometry().setFromPoints([new THREE.Vector3(0, 0.002, 0), new THREE.Vector3(...dir)]);
    group.add(new THREE.Line(geometry, new THREE.LineBasicMaterial({ color, transparent: true, opacity: 0.7 })));
  }
  return group;
}

export function createScene(canvas) {
  const ratio = Math.min(window.devicePixelRatio || 1, 2);
  // At two device pixels per CSS pixel edges are smooth already; multisampling would only cost.
  const renderer = new THREE.WebGLRenderer({ canvas, antialias: ratio < 2 });
  renderer.setPixelRatio(ratio);
  renderer.setClearColor(BACKGROUND);
  renderer.autoClear = false;

  const scene = new THREE.Scene();
  scene.add(new THREE.HemisphereLight(0xffffff, 0xb9c0cc, 2.2));
  const sun = new THREE.DirectionalLight(0xffffff, 1.6);
  sun.position.set(3, 6, 4);
  scene.add(sun);
  scene.add(groundGrid());

  const camera = new THREE.PerspectiveCamera(FOV, 1, 0.05, 200);
  camera.matrixAutoUpdate = false;

  const size = { width: 1, height: 1 };

  function resize() {
    const width = Math.max(1, canvas.clientWidth);
    const height = Math.max(1, canvas.clientHeight);
    if (width === size.width && height === size.height) return false;
    size.width = width;
    size.height = height;
    renderer.setSize(width, height, false);
    camera.aspect = width / height;
    // Portrait screens keep a usable width of view rather than a fixed height of it.
    camera.fov = camera.aspect < 1 ? THREE.MathUtils.radToDeg(2 * Math.atan(Math.tan(THREE.MathUtils.degToRad(FOV / 2)) / camera.aspect)) : FOV;
    camera.fov = Math.min(camera.fov, 80);
    camera.updateProjectionMatrix();
    return true;
  }

  function render() {
    renderer.setViewport(0, 0, size.width, size.height);
    renderer.setScissorTest(false);
    renderer.clear();
    renderer.render(scene, camera);
  }

  // `rect` is in CSS pixels relative to the canvas, y down.
  function renderInset(rect, insetCamera) {
    const y = size.height - rect.top - rect.height;
    renderer.setViewport(rect.left, y, rect.width, rect.height);
    renderer.setScissor(rect.left, y, rect.width, rect.height);
    renderer.setScissorTest(true);
    renderer.clear();
    renderer.render(scene, insetCamera);
    renderer.setScissorTest(false);
  }

  return { renderer, scene, camera, size, resize, render, renderInset };
}

// The camera as the server wants it (spec: column-major view-projection plus
// the canvas's CSS size). `view` is the inverse camera pose the matrix uses:
// the world camera's for the global stage, the body-frame one for the local.
export function cameraJson(camera, view, size) {
  const m = new THREE.Matrix4().multiplyMatrices(camera.projectionMatrix, view);
  return { view_projection: Array.from(m.elements), width: size.width, height: size.height };
}
