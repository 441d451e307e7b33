// How the character is framed in its canvas: the camera the player passes to `render`.

/**
 * "contain": the whole character (setup pose and every animation) fits inside the padding;
 * "cover": it fills the canvas, cropped on the longer side; "none": one world unit is one
 * CSS pixel, centred.
 */
export type Fit = "contain" | "cover" | "none";

export const FITS: readonly Fit[] = ["contain", "cover", "none"];

export function isFit(value: string): value is Fit {
  return (FITS as readonly string[]).includes(value);
}

/** The world point at the canvas's centre and the zoom in drawing-buffer pixels per unit. */
export interface View {
  centerX: number;
  centerY: number;
  pixelsPerUnit: number;
}

/**
 * Frames `bounds` ([minX, minY, maxX, maxY], world units) in a `width × height` drawing
 * buffer with `padding` device pixels kept free (contain and cover) at `dpr` device pixels per CSS pixel.
 */
export function fitView(
  bounds: ArrayLike<number>,
  fit: Fit,
  width: number,
  height: number,
  padding: number,
  dpr: number,
): View {
  const [minX, minY, maxX, maxY] = [bounds[0], bounds[1], bounds[2], bounds[3]];
  const centerX = (minX + maxX) / 2;
  const centerY = (minY + maxY) / 2;
  if (fit === "none") return { centerX, centerY, pixelsPerUnit: dpr };
  const scaleX = (width - 2 * padding) / Math.max(1e-6, maxX - minX);
  const scaleY = (height - 2 * padding) / Math.max(1e-6, maxY - minY);
  const scale = fit === "cover" ? Math.max(scaleX, scaleY) : Math.min(scaleX, scaleY);
  return { centerX, centerY, pixelsPerUnit: Math.max(1e-6, scale) };
}
