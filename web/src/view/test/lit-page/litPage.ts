// The page of tests/e2e/lit.spec.ts: each case draws the same meshes twice, once with three.js's
// MeshStandardMaterial under the attitude scene's lights as three.js light objects, once with
// LitMaterial and no lights, and compares the two pictures pixel by pixel.
import {
  BoxGeometry, BufferGeometry, Color, ConeGeometry, CylinderGeometry, DirectionalLight, HemisphereLight,
  Mesh, MeshStandardMaterial, PerspectiveCamera, Scene, Vector3, WebGLRenderer, type Material,
} from 'three';
import { LitMaterial, SCENE_LIGHTS, type LitMaterialSettings } from '../../LitMaterial.ts';

export interface LitCase {
  name: string;
  geometry: 'box' | 'arrow';
  /** The material both pictures use (the standard one with `standard` on top, for a control case). */
  material: LitMaterialSettings;
  standard?: Partial<LitMaterialSettings>;
}

export interface LitResult {
  name: string;
  /** Largest difference of any channel between the two pictures, /255. */
  maxDiff: number;
  /** Share of pixels that differ by more than 2/255. */
  differing: number;
  /** Share of pixels the meshes cover (not the background) in the standard picture. */
  covered: number;
}

const SIZE_PX = 256;
const BACKGROUND = 0xf3f5f8;

function geometries(kind: LitCase['geometry']): BufferGeometry[] {
  if (kind === 'box') return [new BoxGeometry(0.34, 0.09, 0.085)];
  const shaft = new CylinderGeometry(0.012, 0.012, 0.24, 16).translate(0, 0.12, 0);
  const head = new ConeGeometry(0.031, 0.06, 20).translate(0, 0.27, 0);
  return [shaft, head];
}

/** Nine copies of the meshes, each turned another way, so that many normals face the lights and the camera. */
function scene(kind: LitCase['geometry'], material: Material, lit: boolean): Scene {
  const s = new Scene();
  s.background = new Color(BACKGROUND);
  if (lit) {
    s.add(new HemisphereLight(SCENE_LIGHTS.sky, SCENE_LIGHTS.ground, SCENE_LIGHTS.hemiIntensity));
    const sun = new DirectionalLight(SCENE_LIGHTS.sun, SCENE_LIGHTS.sunIntensity);
    sun.position.set(...SCENE_LIGHTS.sunPosition);
    s.add(sun);
  }
  for (let i = 0; i < 9; i++) {
    for (const g of geometries(kind)) {
      const m = new Mesh(g, material);
      m.position.set(((i % 3) - 1) * 0.3, (Math.floor(i / 3) - 1) * 0.3, 0);
      m.rotation.set(0.7 * i, 1.3 * i + 0.4, 0.5 * i);
      s.add(m);
    }
  }
  return s;
}

function draw(renderer: WebGLRenderer, s: Scene, camera: PerspectiveCamera): Uint8Array {
  renderer.render(s, camera);
  const gl = renderer.getContext();
  const px = new Uint8Array(SIZE_PX * SIZE_PX * 4);
  gl.readPixels(0, 0, SIZE_PX, SIZE_PX, gl.RGBA, gl.UNSIGNED_BYTE, px);
  return px;
}

function compare(name: string, a: Uint8Array, b: Uint8Array): LitResult {
  // the background as the canvas holds it (sRGB bytes)
  const bgBytes = [(BACKGROUND >> 16) & 0xff, (BACKGROUND >> 8) & 0xff, BACKGROUND & 0xff];
  let maxDiff = 0;
  let differing = 0;
  let covered = 0;
  for (let p = 0; p < a.length; p += 4) {
    let d = 0;
    let off = 0;
    for (let k = 0; k < 3; k++) {
      d = Math.max(d, Math.abs(a[p + k]! - b[p + k]!));
      off = Math.max(off, Math.abs(a[p + k]! - bgBytes[k]!));
    }
    maxDiff = Math.max(maxDiff, d);
    if (d > 2) differing++;
    if (off > 2) covered++;
  }
  const n = a.length / 4;
  return { name, maxDiff, differing: differing / n, covered: covered / n };
}

/** Draws every case both ways (the renderer as the page makes it on a software GL: no multisampling). */
function run(cases: LitCase[]): LitResult[] {
  const renderer = new WebGLRenderer({ antialias: false });
  renderer.setSize(SIZE_PX, SIZE_PX);
  renderer.setClearColor(BACKGROUND);
  document.body.append(renderer.domElement);
  const camera = new PerspectiveCamera(38, 1, 0.01, 20);
  camera.position.set(0.55, 0.35, 1.1);
  camera.lookAt(new Vector3(0, 0, 0));
  return cases.map((c) => {
    const s = { ...c.material, ...c.standard };
    const opacity = s.opacity ?? 1;
    const standard = new MeshStandardMaterial({
      color: s.color, roughness: s.roughness, metalness: s.metalness ?? 0, transparent: opacity < 1, opacity, depthWrite: opacity >= 1,
    });
    const a = draw(renderer, scene(c.geometry, standard, true), camera);
    const b = draw(renderer, scene(c.geometry, new LitMaterial(c.material), false), camera);
    return compare(c.name, a, b);
  });
}

(window as unknown as { __lit: (cases: LitCase[]) => LitResult[] }).__lit = run;
