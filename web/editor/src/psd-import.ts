// PSD import (ag-psd): each visible layer of a Photoshop document becomes an image asset
// and a slot showing it where it was in the document, all in one undo step.
//
// - Groups are flattened (a hidden group hides its layers; a group's opacity multiplies
//   into its layers'); hidden and empty layers are skipped.
// - The slots go on the document's first root bone when its setup pose neither rotates,
//   scales nor shears (a new project's "root", as Spine's PSD script uses the root);
//   otherwise on a new root bone at the world origin named after the file. The document's
//   centre lands on that bone's origin, y up, one PSD pixel per world unit.
// - Draw order follows the layers: the bottom layer is drawn first. Slots and images are
//   named after their layers (a number appended where a name is taken).
// - Layer opacity (times fill opacity) becomes the slot colour's alpha; the blend modes the
//   renderer has (normal, multiply, screen, linear dodge as additive) carry over, others
//   draw as normal. Masks, clipping, layer effects and adjustment layers are not applied.
// - The pixels are read as raw image data (no canvas, so no premultiplication loss),
//   trimmed to their non-transparent pixels and written as PNG here (zlib by
//   CompressionStream). A document saved without layers comes in as its composite image.
// - Layers are decoded one at a time with progress in the status bar; a file that cannot be
//   read, or has nothing visible, is an error there and changes nothing.
import type { Editor, EditorBone, EditorChange } from "@gelenk/core";
import type { Layer, Psd } from "ag-psd";
import type { StatusBar } from "./assets.js";
import { freeName } from "./bone-tool.js";
import type { EditSession } from "./session.js";

const PSD_SIGNATURE = "8BPS";
const MAX_NAME = 200;

type Blend = "normal" | "additive" | "multiply" | "screen";
const BLENDS: Partial<Record<NonNullable<Layer["blendMode"]>, Blend>> = {
  normal: "normal",
  "pass through": "normal",
  multiply: "multiply",
  screen: "screen",
  "linear dodge": "additive",
};

/** A file to import as a PSD (by its name or type; the contents are checked on import). */
export function isPsdFile(file: File): boolean {
  return /\.psd$/i.test(file.name) || file.type === "image/vnd.adobe.photoshop";
}

interface VisibleLayer {
  layer: Layer;
  name: string;
  opacity: number;
}

/** The visible pixel layers, bottom first, groups flattened. */
function visibleLayers(layers: readonly Layer[] | undefined, opacity: number, out: VisibleLayer[]): VisibleLayer[] {
  for (const layer of layers ?? []) {
    if (layer.hidden) continue;
    const alpha = opacity * (layer.opacity ?? 1);
    if (layer.children) visibleLayers(layer.children, alpha, out);
    else out.push({ layer, name: layerName(layer.name), opacity: alpha * (layer.fillOpacity ?? 1) });
  }
  return out;
}

/** Whether any layer, shown or not, has pixels (a flattened file has none, or one empty). */
function hasPixels(layers: readonly Layer[] | undefined): boolean {
  return (layers ?? []).some(
    (l) => hasPixels(l.children) || ((l.right ?? 0) > (l.left ?? 0) && (l.bottom ?? 0) > (l.top ?? 0)),
  );
}

function layerName(name: string | undefined): string {
  return [...(name ?? "").trim()].slice(0, MAX_NAME).join("").trim() || "layer";
}

/** A layer's pixels trimmed to where they are not fully transparent, in document pixels. */
interface Pixels {
  left: number;
  top: number;
  width: number;
  height: number;
  rgba: Uint8Array<ArrayBuffer>;
}

function trimmed(layer: Layer, data: ArrayLike<number>, width: number, height: number): Pixels | undefined {
  let [x0, y0, x1, y1] = [width, height, -1, -1];
  for (let y = 0; y < height; y++) {
    for (let x = 0; x < width; x++) {
      if ((data[(y * width + x) * 4 + 3] ?? 0) === 0) continue;
      if (x < x0) x0 = x;
      if (x > x1) x1 = x;
      if (y < y0) y0 = y;
      y1 = y;
    }
  }
  if (x1 < 0) return undefined;
  const [w, h] = [x1 - x0 + 1, y1 - y0 + 1];
  const rgba = new Uint8Array(w * h * 4);
  for (let y = 0; y < h; y++) {
    for (let i = 0; i < w * 4; i++) rgba[y * w * 4 + i] = data[((y0 + y) * width + x0) * 4 + i] ?? 0;
  }
  return { left: (layer.left ?? 0) + x0, top: (layer.top ?? 0) + y0, width: w, height: h, rgba };
}

// --- PNG ---

const CRC_TABLE = Array.from({ length: 256 }, (_, n) => {
  let c = n;
  for (let k = 0; k < 8; k++) c = c & 1 ? 0xedb88320 ^ (c >>> 1) : c >>> 1;
  return c >>> 0;
});

function crc32(bytes: Uint8Array): number {
  let c = 0xffffffff;
  for (const b of bytes) c = (CRC_TABLE[(c ^ b) & 0xff] ?? 0) ^ (c >>> 8);
  return (c ^ 0xffffffff) >>> 0;
}

function chunk(type: string, data: Uint8Array): Uint8Array<ArrayBuffer> {
  const out = new Uint8Array(12 + data.length);
  const view = new DataView(out.buffer);
  view.setUint32(0, data.length);
  for (let i = 0; i < 4; i++) out[4 + i] = type.charCodeAt(i);
  out.set(data, 8);
  view.setUint32(8 + data.length, crc32(out.subarray(4, 8 + data.length)));
  return out;
}

/** An 8-bit RGBA PNG (straight alpha, as PSD layers store it). */
async function encodePng(width: number, height: number, rgba: Uint8Array): Promise<Uint8Array<ArrayBuffer>> {
  const stride = width * 4;
  const raw = new Uint8Array((stride + 1) * height);
  for (let y = 0; y < height; y++) raw.set(rgba.subarray(y * stride, (y + 1) * stride), y * (stride + 1) + 1);
  const zlib = new Blob([raw]).stream().pipeThrough(new CompressionStream("deflate"));
  const idat = new Uint8Array(await new Response(zlib).arrayBuffer());
  const header = new Uint8Array(13);
  const view = new DataView(header.buffer);
  view.setUint32(0, width);
  view.setUint32(4, height);
  header.set([8, 6, 0, 0, 0], 8);
  const signature = new Uint8Array([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]);
  const parts = [signature, chunk("IHDR", header), chunk("IDAT", idat), chunk("IEND", new Uint8Array(0))];
  const png = new Uint8Array(parts.reduce((n, p) => n + p.length, 0));
  let at = 0;
  for (const part of parts) {
    png.set(part, at);
    at += part.length;
  }
  return png;
}

// --- import ---

interface ReadLayer {
  name: string;
  opacity: number;
  blend: Blend | undefined;
  pixels: Pixels;
  png: Uint8Array<ArrayBuffer>;
}

const pause = () => new Promise<void>((resolve) => setTimeout(resolve, 0));
const message = (error: unknown) => (error instanceof Error ? error.message : String(error));

/** Reads the document and each visible layer's pixels, with progress; throws with a reason. */
async function readLayers(
  file: File,
  status: StatusBar,
): Promise<{ psd: Psd; layers: ReadLayer[]; unblended: number }> {
  status.info(`Reading ${file.name}…`);
  const bytes = await file.arrayBuffer();
  if (new TextDecoder().decode(new Uint8Array(bytes, 0, Math.min(4, bytes.byteLength))) !== PSD_SIGNATURE) {
    throw new Error("it is not a Photoshop document");
  }
  const { readPsd, getLayerImageData, getCompositeImageData } = await import("ag-psd");
  await pause();
  // Structure only: each layer's bitmap is decoded below, one at a time.
  const psd = readPsd(bytes, { useRawData: true, skipThumbnail: true });
  if ((psd.bitsPerChannel ?? 8) !== 8) {
    throw new Error(`it has ${psd.bitsPerChannel} bits per channel; save it with 8 (Image › Mode › 8 Bits/Channel)`);
  }
  // A document saved without layers (flattened) is its composite image, as one layer.
  const flat: Layer = {
    name: file.name.replace(/\.[^.]*$/, ""),
    left: 0,
    top: 0,
    right: psd.width,
    bottom: psd.height,
  };
  const visible = visibleLayers(hasPixels(psd.children) ? psd.children : [flat], 1, []);
  const layers: ReadLayer[] = [];
  let unblended = 0;
  for (const [i, item] of visible.entries()) {
    status.info(`Importing layers ${i + 1}/${visible.length}: ${item.name}…`);
    await pause(); // lets the status bar repaint
    const data = item.layer === flat ? getCompositeImageData(psd) : getLayerImageData(item.layer);
    const pixels = data && trimmed(item.layer, data.data, data.width, data.height);
    if (!pixels || item.opacity <= 0) continue;
    const mode = item.layer.blendMode ?? "normal";
    const blend = BLENDS[mode];
    if (!blend) unblended++;
    const png = await encodePng(pixels.width, pixels.height, pixels.rgba);
    layers.push({ name: item.name, opacity: item.opacity, blend, pixels, png });
  }
  return { psd, layers, unblended };
}

function hex2(value: number): string {
  return Math.round(Math.min(1, Math.max(0, value)) * 255)
    .toString(16)
    .padStart(2, "0");
}

/**
 * Imports the visible layers of a PSD as images and slots in one undo step. Reports progress
 * and the result in the status bar; returns the ids of the images created (none when it failed).
 */
export async function importPsd(file: File, session: EditSession, status: StatusBar): Promise<number[]> {
  let read: Awaited<ReturnType<typeof readLayers>>;
  try {
    read = await readLayers(file, status);
  } catch (error) {
    status.error(`Could not import “${file.name}”: ${message(error)}`);
    return [];
  }
  const { psd, layers, unblended } = read;
  if (layers.length === 0) {
    status.error(`Nothing was imported: “${file.name}” has no visible layers with pixels`);
    return [];
  }

  let refusal: string | undefined;
  /** Runs one command of the import; a refused one throws (the reason kept for the message). */
  const must = (call: (editor: Editor) => EditorChange): EditorChange => {
    const change = session.run((e) => {
      try {
        return call(e);
      } catch (error) {
        refusal ??= message(error);
        throw error;
      }
    });
    if (!change) throw new Error(refusal ?? "refused");
    return change;
  };
  const created = (change: EditorChange): number => {
    if (change.created === undefined) throw new Error("nothing was created");
    return change.created;
  };

  // The whole import is synchronous from here: one transaction, nothing interleaves.
  session.begin(`Import ${file.name}`);
  const images: number[] = [];
  let boneName: string;
  try {
    // The first root bone, where it neither turns nor scales the layout; else a new root.
    const root = session.bones().find(isPlainRoot);
    let bone: number;
    if (root) {
      [bone, boneName] = [root.id, root.name];
    } else {
      boneName = freeName(
        layerName(file.name.replace(/\.[^.]*$/, "")),
        session.bones().map((b) => b.name),
      );
      const name = boneName;
      bone = created(must((e) => e.addBone(undefined, name, 0, 0, false, 0, 0)));
    }
    for (const layer of layers) {
      const imageName = freeName(
        layer.name,
        session.editor.images().map((i) => i.name),
      );
      const image = created(must((e) => e.addImage(imageName, layer.png)));
      images.push(image);
      // Document pixels to the bone's space: the document's centre at the origin, y up.
      const { left, top, width, height } = layer.pixels;
      const x = left + width / 2 - psd.width / 2;
      const y = psd.height / 2 - (top + height / 2);
      const slotName = freeName(
        layer.name,
        session.editor.slots().map((s) => s.name),
      );
      const slot = created(must((e) => e.addSlot(bone, slotName, image, x, y, 0)));
      if (layer.opacity < 1) must((e) => e.setSlotColor(slot, `ffffff${hex2(layer.opacity)}`));
      const blend = layer.blend;
      if (blend && blend !== "normal") must((e) => e.setSlotBlend(slot, blend));
    }
  } catch (error) {
    session.cancel();
    status.error(`Could not import “${file.name}”: ${refusal ?? message(error)}; nothing was changed`);
    return [];
  }
  session.commit();
  const count = `${layers.length} layer${layers.length === 1 ? "" : "s"}`;
  const note = unblended > 0 ? ` (${unblended} with blend modes Gelenk lacks, drawn as normal)` : "";
  status.info(`Imported ${count} of ${file.name} onto ${boneName}${note}`);
  return images;
}

/** A root bone whose setup pose keeps the layout as it is (any position). */
function isPlainRoot(b: EditorBone): boolean {
  return (
    b.parent === undefined &&
    b.rotation % 360 === 0 &&
    b.scaleX === 1 &&
    b.scaleY === 1 &&
    b.shearX === 0 &&
    b.shearY === 0
  );
}
