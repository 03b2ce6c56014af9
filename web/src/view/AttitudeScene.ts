import {
  Color,
  GridHelper,
  Group,
  Matrix4,
  PerspectiveCamera,
  Quaternion,
  Scene,
  Vector3,
  WebGLRenderer,
} from 'three';
import type { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { AxisArrow } from './AxisArrow.ts';
import { LegModel, type LegSize } from './LegModel.ts';
import { makeLabels } from './makeLabel.ts';
import { REFERENCE_LABELS, ReferenceAxes } from './ReferenceAxes.ts';
import { isSoftwareRenderer, rendererName } from './softwareGl.ts';

/** Fixed axis colours: e1 red, e2 green, e3 blue (style.css gives the legend the same). */
export const AXIS_COLORS = ['#d93025', '#188038', '#1a66d9'] as const;

const AXIS_LABELS = ['e1', 'e2', 'e3'] as const;
const BACKGROUND = 0xf3f5f8;
/** Vertical field of view on a landscape canvas; a portrait one keeps the same horizontal field. */
const FOV_DEG = 38;
const FOV_MAX_DEG = 75;
const ARROW_LENGTH_M = 0.3;
const CAMERA_TARGET = new Vector3(0, -0.06, 0);
const CAMERA_HOME = new Vector3(1.0, 0.32, 1.18);
const CAMERA_DISTANCE_M = CAMERA_HOME.distanceTo(CAMERA_TARGET);
/** The display frame assumed until animation frames have measured it (60 Hz), and the range a measurement may take. */
const FRAME_DEFAULT_MS = 1000 / 60;
const FRAME_MIN_MS = 1000 / 240;
const FRAME_MAX_MS = 1000 / 30;

/**
 * Camera presets: the world direction from the target to the camera. World +Y is reference x₀
 * (up the shank at rest), +Z reference y₀ (forward), +X reference z₀. "top" leans 0.001 toward the
 * front so that "forward" is down on screen and the orbit has a defined azimuth.
 */
export const CAMERA_PRESETS = {
  front: [0, 0, 1],
  side: [1, 0, 0],
  top: [0, 1, 0.001],
} as const satisfies Record<string, readonly [number, number, number]>;
export type CameraPreset = keyof typeof CAMERA_PRESETS;

// scratch, so that setting an attitude and drawing allocate nothing
const _m = new Matrix4();
const _q = new Quaternion();

/** The attributes WebGLRenderer asks for (it keeps alpha on the context), multisampled. */
const CONTEXT_ATTRIBUTES: WebGLContextAttributes = {
  alpha: true,
  depth: true,
  stencil: false,
  antialias: true,
  premultipliedAlpha: true,
  preserveDrawingBuffer: false,
  powerPreference: 'default',
  failIfMajorPerformanceCaveat: false,
};

/**
 * A renderer that multisamples on a GPU only (softwareGl.ts: why). A bare multisampled context
 * tells which: on a GPU the renderer takes it over, on a software rasteriser it is dropped for
 * one without, before three.js has set up anything on it (its set-up is the dear part).
 */
function makeRenderer(): WebGLRenderer {
  const canvas = document.createElement('canvas');
  const gl = canvas.getContext('webgl2', CONTEXT_ATTRIBUTES);
  if (gl && !isSoftwareRenderer(rendererName(gl))) return new WebGLRenderer({ canvas, context: gl, antialias: true });
  gl?.getExtension('WEBGL_lose_context')?.loseContext();
  return new WebGLRenderer({ antialias: false });
}

/**
 * The sensor's attitude in 3D: e1 e2 e3 arrows, the leg boxes, the reference axes and a floor grid.
 *
 * Reference coordinates map to three.js world coordinates by a fixed rotation: reference x (the
 * shank's direction at boot, "up") is world +Y, reference y (forward) is world +Z (toward the
 * default camera) and reference z is world +X. The scene draws only when the attitude changed,
 * the camera moved or the canvas was resized: on the next animation frame, or at once through
 * present() when new samples arrive.
 */
export class AttitudeScene {
  readonly canvas: HTMLCanvasElement;
  private readonly container: HTMLElement;
  private readonly renderer: WebGLRenderer;
  private readonly scene = new Scene();
  private readonly camera = new PerspectiveCamera(FOV_DEG, 1, 0.01, 20);
  /** Orbit, zoom and pan: loaded after the first frame (enableControls()). */
  private controls: OrbitControls | null = null;
  /** Where the camera looks (the controls' target once they are loaded). */
  private readonly target = new Vector3();
  private readonly body = new Group();
  private readonly arrows: AxisArrow[] = [];
  /** A second attitude drawn as see-through arrows (e.g. a reconstruction beside the device's); hidden by default. */
  private readonly ghost = new Group();
  private readonly ghostE123 = new Float64Array([1, 0, 0, 0, 1, 0, 0, 0, 1]);
  private ghostDirty = false;
  private readonly leg: LegModel;
  private readonly reference: ReferenceAxes;
  private readonly grid = new GridHelper(2, 20, 0xaab3bf, 0xd9dee5);
  private readonly resizeObserver: ResizeObserver;
  /** The attitude to show, column-major E123 in reference coordinates. */
  private readonly e123 = new Float64Array([1, 0, 0, 0, 1, 0, 0, 0, 1]);
  private attitudeDirty = true;
  /** Something changed since the last draw: the attitude, the camera, the leg or the context. */
  private needsDraw = true;
  private frameId = 0;
  /** performance.now() at the end of the last draw. */
  private lastDraw_ms = Number.NEGATIVE_INFINITY;
  /** The display's frame interval, measured from consecutive animation frames. */
  private frame_ms = FRAME_DEFAULT_MS;
  private lastFrameTs = Number.NaN;
  /** The canvas's size in CSS px at the last resize (0 before the first). */
  private width_px = 0;
  private height_px = 0;
  /**
   * Called after each draw (an animation frame's or present()'s) with performance.now() at its
   * start and end (the page's timing for the bench); null by default.
   */
  onDrawn: ((start_ms: number, end_ms: number) => void) | null = null;
  private disposed = false;

  /** Creates the canvas inside `container`, drawn on the next animation frame; throws when WebGL is unavailable. */
  constructor(container: HTMLElement, options: { legSize?: Partial<LegSize> } = {}) {
    this.container = container;
    this.leg = new LegModel(options.legSize);
    this.renderer = makeRenderer();
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
    this.renderer.setClearColor(BACKGROUND);
    this.canvas = this.renderer.domElement;
    this.canvas.setAttribute('aria-label', 'Sensor attitude in 3D: drag to orbit, pinch or scroll to zoom');
    this.canvas.setAttribute('role', 'img');
    container.appendChild(this.canvas);

    this.scene.background = new Color(BACKGROUND);
    // the lights (a sky/ground hemisphere and a sun) are LitMaterial's, the one lit material here

    this.grid.position.y = -this.leg.soleBelowSensor_m();
    this.scene.add(this.grid);

    // the six labels of the first frame in one texture (one upload): e1 e2 e3, then x₀ y₀ z₀
    const labels = makeLabels([...AXIS_LABELS.map((text, axis) => ({ text, color: AXIS_COLORS[axis] })), ...REFERENCE_LABELS]);
    this.reference = new ReferenceAxes(0.42, labels.slice(3));

    // reference frame -> world: x -> +Y, y -> +Z, z -> +X (a proper rotation)
    const frame = new Group();
    frame.quaternion.setFromRotationMatrix(_m.set(0, 0, 1, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 1));
    frame.add(this.reference, this.body, this.ghost);
    this.scene.add(frame);

    for (let axis = 0; axis < 3; axis++) {
      const arrow = new AxisArrow({
        direction: new Vector3().setComponent(axis, 1),
        length_m: ARROW_LENGTH_M,
        color: AXIS_COLORS[axis],
        label: labels[axis],
        radius_m: 0.006,
      });
      this.arrows.push(arrow);
      this.body.add(arrow);
    }
    this.body.add(this.leg);
    // the ghost's arrows are made when it is first shown (setGhostAttitude)
    this.ghost.visible = false;

    this.resetView();

    this.canvas.addEventListener('webglcontextlost', this.onContextLost);
    this.canvas.addEventListener('webglcontextrestored', this.requestRender);
    this.resizeObserver = new ResizeObserver(this.resize);
    this.resizeObserver.observe(container);
    // sized now, drawn by the animation frame resetView() asked for: before the canvas is first
    // shown, and with the attitude set by then (a share link's first sample), so only once
    this.fit();
  }

  /**
   * Shows an attitude: E123 as 9 direction cosines, column-major (e1x e1y e1z e2x ... e3z), each
   * column a sensor axis in reference coordinates. The values are copied; non-finite input is ignored.
   */
  setAttitude(e123: ArrayLike<number>): void {
    let changed = false;
    for (let i = 0; i < 9; i++) {
      if (!Number.isFinite(e123[i])) return;
      if (e123[i] !== this.e123[i]) changed = true;
    }
    if (!changed) return;
    for (let i = 0; i < 9; i++) this.e123[i] = e123[i];
    this.attitudeDirty = true;
    this.requestRender();
  }

  /**
   * Shows a second attitude as see-through arrows labelled e1′ e2′ e3′ (same layout as
   * setAttitude), or hides them with null. Copied; non-finite input is ignored.
   */
  setGhostAttitude(e123: ArrayLike<number> | null): void {
    if (e123 === null) {
      if (this.ghost.visible) {
        this.ghost.visible = false;
        this.requestRender();
      }
      return;
    }
    for (let i = 0; i < 9; i++) if (!Number.isFinite(e123[i])) return;
    if (this.ghost.children.length === 0) this.makeGhost();
    for (let i = 0; i < 9; i++) this.ghostE123[i] = e123[i];
    this.ghost.visible = true;
    this.ghostDirty = true;
    this.attitudeDirty = true;
    this.requestRender();
  }

  /** Loads and attaches the orbit controls (drag to orbit, pinch or scroll to zoom, right-drag to pan). */
  async enableControls(): Promise<void> {
    if (this.controls || this.disposed) return;
    const { OrbitControls } = await import('three/examples/jsm/controls/OrbitControls.js');
    if (this.controls || this.disposed) return;
    const controls = new OrbitControls(this.camera, this.canvas);
    controls.target = this.target;
    controls.enableDamping = true;
    controls.dampingFactor = 0.12;
    controls.minDistance = 0.35;
    controls.maxDistance = 4;
    controls.addEventListener('change', this.requestRender);
    this.controls = controls;
    this.aim();
  }

  /** Puts the camera back where it started. */
  resetView(): void {
    this.camera.position.copy(CAMERA_HOME);
    this.target.copy(CAMERA_TARGET);
    this.aim();
    this.requestRender();
  }

  /** Moves the camera to a preset direction (CAMERA_PRESETS) at the home distance, aimed at the home target. */
  setCameraPreset(preset: CameraPreset): void {
    const d = CAMERA_PRESETS[preset];
    this.camera.position.set(d[0], d[1], d[2]).normalize().multiplyScalar(CAMERA_DISTANCE_M).add(CAMERA_TARGET);
    this.target.copy(CAMERA_TARGET);
    this.aim();
    this.requestRender();
  }

  /** The camera's position and its orbit target in world coordinates: [px, py, pz, tx, ty, tz]. */
  cameraPose(): number[] {
    const p = this.camera.position;
    const t = this.target;
    return [p.x, p.y, p.z, t.x, t.y, t.z];
  }

  /** Sets the shank and foot lengths (clamped to LEG_LIMITS); the floor grid follows the sole. */
  setLegSize(size: Partial<LegSize>): void {
    this.leg.setSize(size);
    this.grid.position.y = -this.leg.soleBelowSensor_m();
    this.requestRender();
  }

  /** The leg sizes in force and the drawn boxes' extents along e1 e2 e3 (metres). */
  legBoxes(): LegSize & { shank_m: number[]; foot_m: number[] } {
    return { ...this.leg.getSize(), ...this.leg.boxes() };
  }

  /** Schedules one draw on the next animation frame (at most one is pending). */
  readonly requestRender = (): void => {
    this.needsDraw = true;
    if (this.frameId === 0 && !this.disposed) this.frameId = requestAnimationFrame(this.tick);
  };

  /**
   * Draws a new attitude now, so that it reaches the screen at the next vsync rather than a
   * frame later: a sample that arrives just after an animation frame's callback would otherwise
   * wait for the next one. At most about one draw per display frame: within a frame of the last
   * draw, the pending animation frame draws it. Call once after a batch of setAttitude().
   */
  present(): void {
    if (this.disposed || !this.attitudeDirty) return;
    const start_ms = performance.now();
    if (start_ms - this.lastDraw_ms < this.frame_ms) return;
    this.draw(start_ms);
  }

  /** Draws now. */
  render(): void {
    if (this.disposed) return;
    if (this.attitudeDirty) {
      const e = this.e123;
      // Matrix4.set takes rows; E123 is stored by columns
      _m.set(e[0], e[3], e[6], 0, e[1], e[4], e[7], 0, e[2], e[5], e[8], 0, 0, 0, 0, 1);
      _q.setFromRotationMatrix(_m).normalize();
      this.body.quaternion.copy(_q);
      if (this.ghostDirty) {
        const g = this.ghostE123;
        _m.set(g[0], g[3], g[6], 0, g[1], g[4], g[7], 0, g[2], g[5], g[8], 0, 0, 0, 0, 1);
        this.ghost.quaternion.setFromRotationMatrix(_m).normalize();
        this.ghostDirty = false;
      }
      this.attitudeDirty = false;
    }
    this.renderer.render(this.scene, this.camera);
    this.needsDraw = false;
  }

  private draw(start_ms: number): void {
    this.render();
    this.lastDraw_ms = performance.now();
    this.onDrawn?.(start_ms, this.lastDraw_ms);
  }

  private readonly tick = (ts: number): void => {
    this.frameId = 0;
    const start_ms = performance.now();
    // consecutive frames measure the display (a gap means the loop was idle, not a slow display)
    const dt = ts - this.lastFrameTs;
    if (dt >= FRAME_MIN_MS && dt <= FRAME_MAX_MS) this.frame_ms += 0.1 * (dt - this.frame_ms);
    this.lastFrameTs = ts;
    // while damping settles, update() moves the camera and its 'change' asks for the next frame
    this.controls?.update();
    // present() may have drawn everything since this frame was asked for
    if (this.needsDraw) this.draw(start_ms);
  };

  /** The ghost's see-through arrows, e1′ e2′ e3′. */
  private makeGhost(): void {
    const labels = makeLabels(AXIS_LABELS.map((text, axis) => ({ text: `${text}′`, color: AXIS_COLORS[axis] })));
    for (let axis = 0; axis < 3; axis++) {
      const arrow = new AxisArrow({
        direction: new Vector3().setComponent(axis, 1),
        length_m: ARROW_LENGTH_M * 1.12,
        color: AXIS_COLORS[axis],
        label: labels[axis],
        radius_m: 0.004,
        opacity: 0.4,
      });
      this.arrows.push(arrow);
      this.ghost.add(arrow);
    }
  }

  /** Points the camera at the target (through the controls once they are loaded). */
  private aim(): void {
    if (this.controls) this.controls.update();
    else this.camera.lookAt(this.target);
  }

  private readonly resize = (): void => {
    // draw at once: a resized canvas is blank until the next draw
    if (this.fit()) this.render();
  };

  /** Sizes the canvas and the camera to the container; false when its size has not changed (e.g. the observer's first call). */
  private fit(): boolean {
    const width = Math.max(1, this.container.clientWidth);
    const height = Math.max(1, this.container.clientHeight);
    if (width === this.width_px && height === this.height_px) return false;
    this.width_px = width;
    this.height_px = height;
    this.renderer.setSize(width, height);
    const aspect = width / height;
    const halfFov_rad = (FOV_DEG * Math.PI) / 360;
    this.camera.aspect = aspect;
    this.camera.fov = aspect >= 1 ? FOV_DEG : Math.min(FOV_MAX_DEG, (360 / Math.PI) * Math.atan(Math.tan(halfFov_rad) / aspect));
    this.camera.updateProjectionMatrix();
    return true;
  }

  private readonly onContextLost = (event: Event): void => {
    // let the browser restore the context; 'webglcontextrestored' then redraws
    event.preventDefault();
  };

  /** Stops drawing and frees the renderer, the controls and every GPU resource. */
  dispose(): void {
    if (this.disposed) return;
    this.disposed = true;
    if (this.frameId !== 0) cancelAnimationFrame(this.frameId);
    this.frameId = 0;
    this.resizeObserver.disconnect();
    this.controls?.removeEventListener('change', this.requestRender);
    this.controls?.dispose();
    this.canvas.removeEventListener('webglcontextlost', this.onContextLost);
    this.canvas.removeEventListener('webglcontextrestored', this.requestRender);
    for (const arrow of this.arrows) arrow.dispose();
    this.leg.dispose();
    this.reference.dispose();
    this.grid.dispose();
    this.renderer.dispose();
    this.canvas.remove();
  }
}
