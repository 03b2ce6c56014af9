import { BoxGeometry, EdgesGeometry, Group, LineBasicMaterial, LineSegments, Mesh, MeshStandardMaterial } from 'three';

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

/** Distance from the sensor down to the sole, along -e1: where the floor grid sits at rest. */
export const SOLE_BELOW_SENSOR_M = LEG.shankLength_m + LEG.footHeight_m;

/** Sensor case, shank and foot boxes in sensor coordinates (x = e1, y = e2, z = e3). */
export class LegModel extends Group {
  private readonly disposables: { dispose(): void }[] = [];

  constructor() {
    super();
    const skin = new MeshStandardMaterial({ color: 0xd9c6b0, roughness: 0.85 });
    const shoe = new MeshStandardMaterial({ color: 0x5b6472, roughness: 0.7 });
    const caseMaterial = new MeshStandardMaterial({ color: 0x2b2f36, roughness: 0.35, metalness: 0.2 });
    const edgeMaterial = new LineBasicMaterial({ color: 0x1f2329, transparent: true, opacity: 0.35 });
    this.disposables.push(skin, shoe, caseMaterial, edgeMaterial);

    // the shank is behind the sensor (toward -e2), so the sensor sits on the shin
    const shankCentreY_m = -(LEG.shankDepth_m / 2 + LEG.sensor_m[1] / 2);
    this.addBox([LEG.shankLength_m, LEG.shankDepth_m, LEG.shankWidth_m], [-LEG.shankLength_m / 2, shankCentreY_m, 0], skin, edgeMaterial);

    const heelY_m = shankCentreY_m - LEG.shankDepth_m / 2 - LEG.heelBehind_m;
    this.addBox(
      [LEG.footHeight_m, LEG.footLength_m, LEG.footWidth_m],
      [-LEG.shankLength_m - LEG.footHeight_m / 2, heelY_m + LEG.footLength_m / 2, 0],
      shoe,
      edgeMaterial,
    );

    this.addBox([...LEG.sensor_m], [0, 0, 0], caseMaterial, edgeMaterial);
  }

  private addBox(size_m: readonly number[], centre_m: readonly number[], material: MeshStandardMaterial, edgeMaterial: LineBasicMaterial): void {
    const geometry = new BoxGeometry(size_m[0], size_m[1], size_m[2]);
    const edges = new EdgesGeometry(geometry);
    const mesh = new Mesh(geometry, material);
    const outline = new LineSegments(edges, edgeMaterial);
    mesh.position.set(centre_m[0], centre_m[1], centre_m[2]);
    outline.position.copy(mesh.position);
    this.add(mesh, outline);
    this.disposables.push(geometry, edges);
  }

  /** Frees the GPU resources of the model. */
  override dispose(): void {
    for (const d of this.disposables) d.dispose();
    this.disposables.length = 0;
    super.dispose();
  }
}
