import { CanvasTexture, SRGBColorSpace, Sprite, SpriteMaterial } from 'three';

/** Label height in metres (world units); the width follows the text. */
const LABEL_HEIGHT_M = 0.045;
const CANVAS_HEIGHT_PX = 64;

/**
 * A text sprite that always faces the camera and is drawn over the scene (no depth test), so an
 * axis label is never hidden by the leg. The caller owns the sprite: dispose its material and map.
 */
export function makeLabel(text: string, color: string): Sprite {
  const canvas = document.createElement('canvas');
  const ctx = canvas.getContext('2d');
  const font = `600 ${CANVAS_HEIGHT_PX * 0.7}px system-ui, -apple-system, "Segoe UI", Roboto, sans-serif`;
  let widthPx = CANVAS_HEIGHT_PX;
  if (ctx) {
    ctx.font = font;
    widthPx = Math.ceil(ctx.measureText(text).width + CANVAS_HEIGHT_PX * 0.3);
  }
  canvas.width = widthPx;
  canvas.height = CANVAS_HEIGHT_PX;
  if (ctx) {
    // resizing the canvas reset the context: set the font again
    ctx.font = font;
    ctx.textAlign = 'center';
    ctx.textBaseline = 'middle';
    ctx.lineWidth = CANVAS_HEIGHT_PX * 0.12;
    ctx.strokeStyle = 'rgba(255, 255, 255, 0.9)';
    ctx.strokeText(text, widthPx / 2, CANVAS_HEIGHT_PX / 2);
    ctx.fillStyle = color;
    ctx.fillText(text, widthPx / 2, CANVAS_HEIGHT_PX / 2);
  }
  const map = new CanvasTexture(canvas);
  map.colorSpace = SRGBColorSpace;
  const material = new SpriteMaterial({ map, depthTest: false, depthWrite: false, transparent: true });
  const sprite = new Sprite(material);
  sprite.scale.set((LABEL_HEIGHT_M * widthPx) / CANVAS_HEIGHT_PX, LABEL_HEIGHT_M, 1);
  sprite.renderOrder = 10;
  return sprite;
}
