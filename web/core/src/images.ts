// The player's builds leave PNG decoding to the browser: faster than decoding in wasm, and
// no PNG decoder in the download. The editor's builds decode in the core (mesh generation
// needs the pixels), so there is nothing to do for them.
import type { Project } from "./bindings.js";

/**
 * Decodes the images the project's build left undecoded (`project.undecodedImages()`),
 * premultiplied and without colour conversion as the renderer expects, and hands them to
 * the project; call before `renderer.setProject(project)`. Works in a worker too. Rejects
 * naming the first image the browser cannot decode.
 */
export async function decodeImages(project: Project): Promise<void> {
  const decoded = Array.from(project.undecodedImages(), async (index) => {
    // A copy out of wasm memory, so a plain ArrayBuffer.
    const png = (project.imagePng(index) ?? new Uint8Array()) as Uint8Array<ArrayBuffer>;
    try {
      const bitmap = await createImageBitmap(new Blob([png], { type: "image/png" }), {
        premultiplyAlpha: "premultiply",
        colorSpaceConversion: "none",
      });
      return { index, bitmap };
    } catch {
      throw new Error(`image '${project.imageName(index)}' is not a PNG the browser can decode`);
    }
  });
  for (const { index, bitmap } of await Promise.all(decoded)) project.setImageBitmap(index, bitmap);
}
