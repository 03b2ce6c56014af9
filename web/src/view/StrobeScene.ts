import {
  BoxGeometry,
  Color,
  DirectionalLight,
  EdgesGeometry,
  Group,
  HemisphereLight,
  LineBasicMaterial,
  LineSegments,
  Matrix4,
  Mesh,
  MeshStandardMaterial,
  PerspectiveCamera,
  Scene,
  Vector3,
  WebGLRenderer,
  type Sprite,
} from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { LEG, SOLE_BELOW_SENSOR_M } from './LegModel.ts';
import { makeLabel } from './makeLabel.ts';

/** One row of the strobe: a step's leg attitudes, frame by frame, and its label. */
export interface StrobeStrip {
  /** Drawn at the row's left, e.g. "Bout 1, step 5: twist 9.8°". Text, never HTML. */
  label: string;
  /**
   * 9 direction cosines per frame, column-major: the leg frame (x up the shank, y forward, z
   * medio-lateral) in display coordinates, x up. Identity draws the leg upright, foot forward.
   */
  attitudes: Float64Array;
}

const BACKGROUND = 0xf3f5f8;
const FOV_DEG = 30;
/** Spacing of the frames along a row and of the rows, metres. */
const FRAME_SPACING_M = 0.18;
const ROW_SPACING_M = 0.75;
/** The top face: a thin slab on the shank's top, in the paper's blue. */
const TOP_COLOR = 0x1a66d9;
const TOP_THICKNESS_M = 0.006;
/** Frames built per animation frame (each is a handful of meshes over shared geometry). */
const FRAMES_PER_TICK = 6;
/** The camera looks from the front (world +Z), this far above the horizontal. */
const CAMERA_ELEVATION_DEG = 38;

const _m = new Matrix4();
const _base = new Matrix4().set(0, 0, 1, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 1);

/**
 * The strobe view of the paper's Figs. 6 and 7: the shank box along the leg's long axis with the
 * foot box below it, drawn at a series of instants from toe-off (left) to landing (right), one row
 * per bout, so two ways of walking sit side by side. The shank's top face is blue: a leg that
 * swings straight tips it away from the camera (it disappears), a twisting one tilts it sideways.
 * The boxes are LegModel's default shank and foot (LEG in LegModel.ts), without the sensor case.
 * Orbitable; draws only when something changed.
 *
 * Display coordinates map to three.js world as in AttitudeScene: x (up) is world +Y, y (forward)
 * world +Z (toward the default camera), z world +X.
 */
export class StrobeScene {
  readonly canvas: HTMLCanvasElement;
  private readonly container: HTMLElement;
  private readonly renderer: WebGLRenderer;
  private readonly scene = new Scene();
  private readonly camera = new PerspectiveCamera(FOV_DEG, 1, 0.05, 50);
  private readonly controls: OrbitControls;
  private readonly rows = new Group();
  private readonly resizeObserver: ResizeObserver;
  private readonly shankGeometry: BoxGeometry;
  private readonly footGeometry: BoxGeometry;
  private readonly topGeometry: BoxGeometry;
  private readonly edges: EdgesGeometry[] = [];
  private readonly edgeMaterial = new LineBasicMaterial({ color: 0x1f2329, transparent: true, opacity: 0.45 });
  private readonly topMaterial = new MeshStandardMaterial({ color: TOP_COLOR, roughness: 0.6 });
  private readonly shoe = new MeshStandardMaterial({ color: 0x5b6472, roughness: 0.7 });
  /** Skin shades from the first frame (light) to the last (darker), so the order reads at a glance. */
  private readonly skins: MeshStandardMaterial[] = [];
  private readonly labels: Sprite[] = [];
  private readonly shankCentre = new Vector3();
  private readonly footCentre = new Vector3();
  private readonly topCentre = new Vector3();
  private frames = 0;
  private build = 0;
  private frameId = 0;
  private width_m = 1;
  /** Rows on screen (at least 1, for the camera's fit). */
  private rowCount = 1;
  private disposed = false;

  /** Creates the canvas inside `container`; throws when WebGL is unavailable. */
  constructor(container: HTMLElement) {
    this.container = container;
    this.renderer = new WebGLRenderer({ antialias: true, preserveDrawingBuffer: false });
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
    this.renderer.setClearColor(BACKGROUND);
    this.canvas = this.renderer.domElement;
    this.canvas.setAttribute('role', 'img');
    container.appendChild(this.canvas);
    this.scene.background = new Color(BACKGROUND);
    this.scene.add(new HemisphereLight(0xffffff, 0x9aa3ad, 2.0));
    const sun = new DirectionalLight(0xffffff, 2.2);
    sun.position.set(0.6, 2.4, 1.6);
    this.scene.add(sun);
    this.scene.add(this.rows);

    // LegModel's layout: the shank behind the sensor (toward -y), the foot below it from the heel forward
    const shank_m = LEG.shankLength_m;
    const shankY_m = -(LEG.shankDepth_m / 2 + LEG.sensor_m[1] / 2);
    const heelY_m = shankY_m - LEG.shankDepth_m / 2 - LEG.heelBehind_m;
    this.shankGeometry = new BoxGeometry(shank_m, LEG.shankDepth_m, LEG.shankWidth_m);
    this.footGeometry = new BoxGeometry(LEG.footHeight_m, LEG.footLength_m, LEG.footWidth_m);
    this.topGeometry = new BoxGeometry(TOP_THICKNESS_M, LEG.shankDepth_m * 0.98, LEG.shankWidth_m * 0.98);
    this.shankCentre.set(-shank_m / 2, shankY_m, 0);
    this.footCentre.set(-shank_m - LEG.footHeight_m / 2, heelY_m + LEG.footLength_m / 2, 0);
    this.topCentre.set(TOP_THICKNESS_M / 2, shankY_m, 0);
    for (const g of [this.shankGeometry, this.footGeometry]) this.edges.push(new EdgesGeometry(g));

    this.controls = new OrbitControls(this.camera, this.canvas);
    this.controls.enableDamping = true;
    this.controls.dampingFactor = 0.12;
    this.controls.addEventListener('change', this.requestRender);
    this.resizeObserver = new ResizeObserver(this.resize);
    this.resizeObserver.observe(container);
    this.resize();
  }

  /** Frames on screen now (all rows). */
  get frameCount(): number {
    return this.frames;
  }

  /**
   * Replaces the rows. Builds a few frames per animation frame, so a long strobe never holds the
   * page for more than a frame; reports progress 0..1. A later call, dispose() or the signal ends
   * an unfinished build (its promise resolves; the rows built so far stay until replaced).
   */
  async setStrips(strips: readonly StrobeStrip[], onProgress?: (fraction: number) => void, signal?: AbortSignal): Promise<void> {
    const build = ++this.build;
    this.clearRows();
    const total = strips.reduce((n, s) => n + Math.floor(s.attitudes.length / 9), 0);
    const perRow = Math.max(1, ...strips.map((s) => Math.floor(s.attitudes.length / 9)));
    this.ensureSkins(perRow);
    this.width_m = perRow * FRAME_SPACING_M + 0.3;
    this.rowCount = Math.max(1, strips.length);
    this.resetView();
    let done = 0;
    for (let r = 0; r < strips.length; r++) {
      const row = new Group();
      row.position.set(0, -r * ROW_SPACING_M, 0);
      this.rows.add(row);
      const label = makeLabel(strips[r].label, '#1d2530');
      label.scale.multiplyScalar(1.6);
      label.position.set(-((perRow - 1) * FRAME_SPACING_M) / 2 - 0.1, 0.16, 0);
      label.center.set(0, 0.5);
      this.labels.push(label);
      row.add(label);
      const n = Math.floor(strips[r].attitudes.length / 9);
      for (let k = 0; k < n; k++) {
        if (k % FRAMES_PER_TICK === 0 && done > 0) {
          this.requestRender();
          await new Promise((resolve) => requestAnimationFrame(resolve));
          if (build !== this.build || this.disposed || signal?.aborted) return;
        }
        row.add(this.makeFrame(strips[r].attitudes, k, (k - (perRow - 1) / 2) * FRAME_SPACING_M));
        if (done === 0) {
          // compile the shaders off the main thread where the browser can, before the first draw
          await this.renderer.compileAsync(this.scene, this.camera);
          if (build !== this.build || this.disposed || signal?.aborted) return;
        }
        this.frames++;
        done++;
        onProgress?.(done / total);
      }
    }
    this.requestRender();
  }

  /** Puts the camera back: from the front and above, every row in view. */
  resetView(): void {
    // the rows' extent: labels above the first, the last row's soles below
    const top_m = 0.2;
    const bottom_m = -(this.rowCount - 1) * ROW_SPACING_M - SOLE_BELOW_SENSOR_M;
    const target = new Vector3(0, (top_m + bottom_m) / 2, 0);
    const aspect = this.camera.aspect || 1;
    const halfV = (FOV_DEG * Math.PI) / 360;
    const halfH = Math.atan(Math.tan(halfV) * aspect);
    const dist = 1.08 * Math.max(this.width_m / 2 / Math.tan(halfH), (top_m - bottom_m) / 2 / Math.tan(halfV));
    const el = (CAMERA_ELEVATION_DEG * Math.PI) / 180;
    this.camera.position.set(0, target.y + dist * Math.sin(el), dist * Math.cos(el));
    this.controls.target.copy(target);
    this.controls.minDistance = dist * 0.2;
    this.controls.maxDistance = dist * 3;
    this.controls.update();
    this.requestRender();
  }

  /** Draws now. */
  render(): void {
    if (this.disposed) return;
    this.renderer.render(this.scene, this.camera);
  }

  /** Schedules one draw on the next animation frame (at most one is pending). */
  readonly requestRender = (): void => {
    if (this.frameId === 0 && !this.disposed) this.frameId = requestAnimationFrame(this.tick);
  };

  /** Stops drawing and frees the renderer, the controls and every GPU resource. */
  dispose(): void {
    if (this.disposed) return;
    this.disposed = true;
    this.build++;
    if (this.frameId !== 0) cancelAnimationFrame(this.frameId);
    this.resizeObserver.disconnect();
    this.controls.removeEventListener('change', this.requestRender);
    this.controls.dispose();
    this.clearRows();
    for (const g of [this.shankGeometry, this.footGeometry, this.topGeometry, ...this.edges]) g.dispose();
    for (const m of [this.edgeMaterial, this.topMaterial, this.shoe, ...this.skins]) m.dispose();
    this.renderer.dispose();
    this.canvas.remove();
  }

  private makeFrame(att: Float64Array, k: number, x_m: number): Group {
    const body = new Group();
    const o = 9 * k;
    // Matrix4.set takes rows; the attitude is stored by columns
    _m.set(att[o], att[o + 3], att[o + 6], 0, att[o + 1], att[o + 4], att[o + 7], 0, att[o + 2], att[o + 5], att[o + 8], 0, 0, 0, 0, 1);
    body.quaternion.setFromRotationMatrix(_m.premultiply(_base)).normalize();
    body.position.set(x_m, 0, 0);
    const skin = this.skins[Math.min(k, this.skins.length - 1)];
    body.add(this.box(this.shankGeometry, skin, this.shankCentre, this.edges[0]));
    body.add(this.box(this.footGeometry, this.shoe, this.footCentre, this.edges[1]));
    body.add(this.box(this.topGeometry, this.topMaterial, this.topCentre, null));
    return body;
  }

  private box(geometry: BoxGeometry, material: MeshStandardMaterial, centre: Vector3, edges: EdgesGeometry | null): Group {
    const g = new Group();
    g.position.copy(centre);
    g.add(new Mesh(geometry, material));
    if (edges) g.add(new LineSegments(edges, this.edgeMaterial));
    return g;
  }

  private ensureSkins(n: number): void {
    const light = new Color(0xeadccb);
    const dark = new Color(0xb89a7c);
    while (this.skins.length < n) this.skins.push(new MeshStandardMaterial({ roughness: 0.85 }));
    this.skins.forEach((m, k) => m.color.copy(light).lerp(dark, n > 1 ? Math.min(1, k / (n - 1)) : 0));
  }

  private clearRows(): void {
    for (const l of this.labels) {
      l.material.map?.dispose();
      l.material.dispose();
    }
    this.labels.length = 0;
    this.rows.clear();
    this.frames = 0;
  }

  private readonly tick = (): void => {
    this.frameId = 0;
    // while damping settles, update() moves the camera and its 'change' asks for the next frame
    this.controls.update();
    this.render();
  };

  private readonly resize = (): void => {
    const width = Math.max(1, this.container.clientWidth);
    const height = Math.max(1, this.container.clientHeight);
    this.renderer.setSize(width, height);
    this.camera.aspect = width / height;
    this.camera.updateProjectionMatrix();
    this.resetView();
    this.render();
  };
}
