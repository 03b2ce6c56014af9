import { BoxGeometry, BufferGeometry, Float32BufferAttribute, Group, LineBasicMaterial, LineSegments, Mesh } from 'three';
import { LitMaterial } from './LitMaterial.ts';

/**
 * Leg dimensions in metres. The sensor sits on the front of the shin with its x axis (e1) pointing
 * up the shank toward the knee and its y axis (e2) pointing forward, so the shank runs from the
 * sensor down along -e1 to the ankle and the foot points along +e2.
 */
export const LEG = {
  /** Sensor case, as in the paper: 55 mm along e1, 20 mm along e2 (thickness), 40 mm along e3. */
  sensor_m: [0.055, 0.02, 0.04],
  /** Shank from the sensor down to the ankle, and its cross-section (e2 depth, e3 width). */
  shankLength_m: 0.34,
  shankDepth_m: 0.09,
  shankWidth_m: 0.085,
  /** Foot: length along e2, height along e1, width along e3; the heel is this far behind the shank. */
  footLength_m: 0.26,
  footHeight_m: 0.065,
  footWidth_m: 0.1,
  heelBehind_m: 0.045,
} as const;

/** Distance from the sensor down to the sole, along -e1: where the floor grid sits at rest (default shank). */
export const SOLE_BELOW_SENSOR_M = LEG.shankLength_m + LEG.footHeight_m;

/** The sizes the UI sets: shank (sensor to ankle) and foot (heel to toe), in metres. */
export interface LegSize {
  shankLength_m: number;
  footLength_m: number;
}

/** Sane bounds of the UI's sizes (a child's leg to a tall adult's), and the defaults. */
export const LEG_LIMITS = {
  shankLength_m: { min: 0.15, max: 0.6, default: LEG.shankLength_m },
  footLength_m: { min: 0.1, max: 0.35, default: LEG.footLength_m },
} as const;

function clamp(x: number, lim: { min: number; max: number; default: number }): number {
  if (!Number.isFinite(x)) return lim.default;
  return Math.min(lim.max, Math.max(lim.min, x));
}

/**
 * The 12 edges of a box of `size_m` centred on the origin, as line segments: what EdgesGeometry
 * finds in a BoxGeometry, built directly (EdgesGeometry hashes every triangle, a cost at start-up).
 */
function boxEdges(size_m: readonly number[]): BufferGeometry {
  const h = [size_m[0] / 2, size_m[1] / 2, size_m[2] / 2];
  const corner = (i: number): number[] => [i & 1 ? h[0] : -h[0], i & 2 ? h[1] : -h[1], i & 4 ? h[2] : -h[2]];
  const points: number[] = [];
  // corners i and i | bit differ along one axis: each such pair is an edge
  for (let i = 0; i < 8; i++) {
    for (const bit of [1, 2, 4]) if ((i & bit) === 0) points.push(...corner(i), ...corner(i | bit));
  }
  const geometry = new BufferGeometry();
  geometry.setAttribute('position', new Float32BufferAttribute(points, 3));
  return geometry;
}

/** Sensor case, shank and foot boxes in sensor coordinates (x = e1, y = e2, z = e3). */
export class LegModel extends Group {
  private readonly materials: { dispose(): void }[] = [];
  private readonly geometries: { dispose(): void }[] = [];
  private readonly skin = new LitMaterial({ color: 0xd9c6b0, roughness: 0.85 });
  private readonly shoe = new LitMaterial({ color: 0x5b6472, roughness: 0.7 });
  private readonly caseMaterial = new LitMaterial({ color: 0x2b2f36, roughness: 0.35, metalness: 0.2 });
  private readonly edgeMaterial = new LineBasicMaterial({ color: 0x1f2329, transparent: true, opacity: 0.35 });
  private readonly size: LegSize = { shankLength_m: LEG.shankLength_m, footLength_m: LEG.footLength_m };
  /** The drawn shank and foot boxes, [e1 e2 e3] extents in metres, read back from their geometry. */
  private shankMesh: Mesh<BoxGeometry> | null = null;
  private footMesh: Mesh<BoxGeometry> | null = null;

  constructor(size?: Partial<LegSize>) {
    super();
    this.materials.push(this.skin, this.shoe, this.caseMaterial, this.edgeMaterial);
    this.setSize(size ?? {});
  }

  /** The sizes in force (clamped to LEG_LIMITS). */
  getSize(): LegSize {
    return { ...this.size };
  }

  /** Distance from the sensor down to the sole along -e1 for the sizes in force. */
  soleBelowSensor_m(): number {
    return this.size.shankLength_m + LEG.footHeight_m;
  }

  /** Extents of the drawn boxes along e1 e2 e3, from their geometry: what the GPU draws. */
  boxes(): { shank_m: number[]; foot_m: number[] } {
    const ext = (m: Mesh<BoxGeometry> | null): number[] => {
      if (!m) return [0, 0, 0];
      const p = m.geometry.parameters;
      return [p.width, p.height, p.depth];
    };
    return { shank_m: ext(this.shankMesh), foot_m: ext(this.footMesh) };
  }

  /** Rebuilds the boxes for new sizes (a UI change, not per sample); values are clamped. */
  setSize(size: Partial<LegSize>): void {
    this.size.shankLength_m = clamp(size.shankLength_m ?? this.size.shankLength_m, LEG_LIMITS.shankLength_m);
    this.size.footLength_m = clamp(size.footLength_m ?? this.size.footLength_m, LEG_LIMITS.footLength_m);
    this.clearBoxes();
    const shank_m = this.size.shankLength_m;
    const foot_m = this.size.footLength_m;

    // the shank is behind the sensor (toward -e2), so the sensor sits on the shin
    const shankCentreY_m = -(LEG.shankDepth_m / 2 + LEG.sensor_m[1] / 2);
    this.shankMesh = this.addBox([shank_m, LEG.shankDepth_m, LEG.shankWidth_m], [-shank_m / 2, shankCentreY_m, 0], this.skin);

    const heelY_m = shankCentreY_m - LEG.shankDepth_m / 2 - LEG.heelBehind_m;
    this.footMesh = this.addBox(
      [LEG.footHeight_m, foot_m, LEG.footWidth_m],
      [-shank_m - LEG.footHeight_m / 2, heelY_m + foot_m / 2, 0],
      this.shoe,
    );

    this.addBox([...LEG.sensor_m], [0, 0, 0], this.caseMaterial);
  }

  private addBox(size_m: readonly number[], centre_m: readonly number[], material: LitMaterial): Mesh<BoxGeometry> {
    const geometry = new BoxGeometry(size_m[0], size_m[1], size_m[2]);
    const edges = boxEdges(size_m);
    const mesh = new Mesh(geometry, material);
    const outline = new LineSegments(edges, this.edgeMaterial);
    mesh.position.set(centre_m[0], centre_m[1], centre_m[2]);
    outline.position.copy(mesh.position);
    this.add(mesh, outline);
    this.geometries.push(geometry, edges);
    return mesh;
  }

  private clearBoxes(): void {
    this.clear();
    for (const g of this.geometries) g.dispose();
    this.geometries.length = 0;
    this.shankMesh = null;
    this.footMesh = null;
  }

  /** Frees the GPU resources of the model. */
  override dispose(): void {
    this.clearBoxes();
    for (const m of this.materials) m.dispose();
    this.materials.length = 0;
    super.dispose();
  }
}
