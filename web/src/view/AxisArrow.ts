import { ConeGeometry, CylinderGeometry, Group, Mesh, Vector3, type ColorRepresentation, type Sprite } from 'three';
import { LitMaterial } from './LitMaterial.ts';

const _up = new Vector3(0, 1, 0);

export interface AxisArrowSettings {
  /** Unit direction in the parent's frame. */
  direction: Vector3;
  length_m: number;
  color: ColorRepresentation;
  /** The label past the tip (makeLabels); the arrow owns it from here and disposes it. */
  label: Sprite;
  /** Shaft radius; the head is 2.6 times wider. */
  radius_m: number;
  /** Below 1: a see-through arrow (a second, "ghost" attitude beside the main one). Default 1. */
  opacity?: number;
}

/** A solid arrow from the parent's origin along a fixed direction, with a label past its tip. */
export class AxisArrow extends Group {
  private readonly disposables: { dispose(): void }[] = [];

  constructor(s: AxisArrowSettings) {
    super();
    const headLength_m = Math.min(0.06, s.length_m * 0.22);
    const shaftLength_m = s.length_m - headLength_m;
    const opacity = s.opacity ?? 1;
    const material = new LitMaterial({ color: s.color, roughness: 0.45, metalness: 0.05, opacity });

    // built along +Y, then the whole group is turned onto the direction
    const shaftGeometry = new CylinderGeometry(s.radius_m, s.radius_m, shaftLength_m, 16);
    shaftGeometry.translate(0, shaftLength_m / 2, 0);
    const headGeometry = new ConeGeometry(s.radius_m * 2.6, headLength_m, 20);
    headGeometry.translate(0, shaftLength_m + headLength_m / 2, 0);
    this.add(new Mesh(shaftGeometry, material), new Mesh(headGeometry, material));

    const label = s.label;
    label.position.set(0, s.length_m + 0.035, 0);
    this.add(label);

    this.quaternion.setFromUnitVectors(_up, s.direction);
    this.disposables.push(shaftGeometry, headGeometry, material, label.material, label.material.map!);
  }

  /** Frees the GPU resources of this arrow. */
  override dispose(): void {
    for (const d of this.disposables) d.dispose();
    this.disposables.length = 0;
    super.dispose();
  }
}
