// Export (File ▸ Export…): the dialog, and a hook for end-to-end tests that renders one
// frame of the open document exactly as the frame exports do, at a camera the test gives
// (to compare it with the player's picture of the exported file).
import { type Editor, loadEditorCore } from "@gelenk/core";
import { createExportDialog, type ExportDialog, type ExportDialogOptions } from "./export-dialog.js";
import { type Clear, FrameRenderer, pngBytes, type View } from "./frames.js";

export type { ExportDialog } from "./export-dialog.js";

/** One frame to render: the animation at `time` seconds, cloth at rest on that pose. */
export interface FrameRequest {
  animation: string;
  time: number;
  width: number;
  height: number;
  view: View;
  clear: Clear;
}

declare global {
  interface Window {
    /** The export's test hook: a frame of the open document as a base64 PNG (straight alpha). */
    gelenkExport?: { renderFrame(request: FrameRequest): Promise<string> };
  }
}

async function renderFrame(editor: Editor, request: FrameRequest): Promise<string> {
  const frames = await FrameRenderer.create(await loadEditorCore(), editor.project());
  try {
    const { character } = frames;
    character.setAnimation(request.animation, true);
    character.setTime(request.time);
    character.update();
    character.resetCloth();
    character.update();
    frames.resize(request.width, request.height);
    const png = await pngBytes(frames.render(request.view, request.clear));
    let text = "";
    for (let i = 0; i < png.length; i += 0x8000) text += String.fromCharCode(...png.subarray(i, i + 0x8000));
    return btoa(text);
  } finally {
    frames.dispose();
  }
}

/** The Export dialog for the File menu. */
export function createExport(options: ExportDialogOptions): ExportDialog {
  window.gelenkExport = { renderFrame: (request) => renderFrame(options.editor(), request) };
  return createExportDialog(options);
}
