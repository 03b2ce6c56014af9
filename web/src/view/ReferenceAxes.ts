import { BufferGeometry, Float32BufferAttribute, Group, LineDashedMaterial, LineSegments, type Sprite } from 'three';
import { makeLabel } from './makeLabel.ts';

/**
 * The reference frame's x y z axes (the sensor's attitude when the device registered at boot) as
 * grey dashed lines from the parent's origin, labelled x₀ y₀ z₀: where e1 e2 e3 point at rest.
 */
export class ReferenceAxes extends Group {
  private readonly geometry: BufferGeometry;
  private readonly material: LineDashedMaterial;
  private readonly labels: Sprite[] = [];

  constructor(length_m: number, color = 0x7d8794, labelColor = '#5d6673') {
    super();
    this.geometry = new BufferGeometry();
    this.geometry.setAttribute('position', new Float32BufferAttribute([0, 0, 0, length_m, 0, 0, 0, 0, 0, 0, length_m, 0, 0, 0, 0, 0, 0, length_m], 3));
    this.material = new LineDashedMaterial({ color, dashSize: 0.02, gapSize: 0.012 });
    const lines = new LineSegments(this.geometry, this.material);
    lines.computeLineDistances();
    this.add(lines);

    const names = ['x₀', 'y₀', 'z₀'];
    for (let axis = 0; axis < 3; axis++) {
      const label = makeLabel(names[axis], labelColor);
      label.position.setComponent(axis, length_m + 0.03);
      label.scale.multiplyScalar(0.8);
      this.labels.push(label);
      this.add(label);
    }
  }

  /** Frees the GPU resources of the axes. */
  override dispose(): void {
    this.geometry.dispose();
    this.material.dispose();
    for (const label of this.labels) {
      label.material.map?.dispose();
      label.material.dispose();
    }
    this.labels.length = 0;
    super.dispose();
  }
}
