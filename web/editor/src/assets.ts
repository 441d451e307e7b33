// The Assets panel: the project's images. PNG files dropped on the panel or the viewport
// (or chosen with Import…) become image assets, all of one drop in one undo step; a file
// that is not a PNG is named in the status bar and changes nothing. Dragging an asset onto
// a bone in the viewport, or "Attach to bone", puts it on the bone as a slot with a region.
// A dropped or chosen .psd brings its visible layers in as images and slots (psd-import.ts).
import type { EditorImage } from "@gelenk/core";
import type { Player } from "@gelenk/player";
import { freeName } from "./bone-tool.js";
import { el } from "./dom.js";
import type { OverlayView } from "./overlays.js";
import { importPsd, isPsdFile } from "./psd-import.js";
import type { EditSession } from "./session.js";

/** The drag payload of an asset row: the image's id. */
export const ASSET_TYPE = "application/x-gelenk-image";
const PNG_SIGNATURE = [0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a];
const PICK_RADIUS = 10;

export interface StatusBar {
  info(message: string): void;
  error(message: string): void;
}

export interface Assets {
  /** Imports the PNG files among `files` (one undo step), then each PSD (one step each). */
  importFiles(files: readonly File[]): Promise<void>;
  /** Puts image `imageId` on the bone `boneId` as a new slot (one undo step). */
  attach(imageId: number, boneId: number): void;
}

function isPng(bytes: Uint8Array): boolean {
  return PNG_SIGNATURE.every((b, i) => bytes[i] === b);
}

function baseName(file: string): string {
  return file.replace(/\.[^.]*$/, "").trim() || "image";
}

export function createAssets(
  root: HTMLElement,
  canvas: HTMLCanvasElement,
  player: Player,
  session: EditSession,
  view: OverlayView,
  status: StatusBar,
  /** Takes a Spine skeleton among the files (with its atlas and images), if there is one. */
  spine?: (files: readonly File[]) => Promise<boolean>,
): Assets {
  const input = el("input", {
    type: "file",
    accept: "image/png,.png,.psd,image/vnd.adobe.photoshop,.json,.atlas,.txt",
    multiple: true,
    hidden: true,
    id: "import-input",
  });
  const importButton = el(
    "button",
    {
      type: "button",
      id: "import",
      class: "panel-action",
      title: "Import PNG or PSD files, or a Spine .json with its .atlas and PNGs (or drop them here)",
    },
    "Import…",
  );
  const title = root.querySelector(".sidebar-title");
  title?.append(importButton);
  const list = el("ul", { class: "assets", id: "assets-list", role: "listbox", "aria-label": "Images" });
  const hint = el("p", { class: "hint drop-hint" }, "Drop PNG or PSD files here or on the viewport.");
  const attachButton = el(
    "button",
    { type: "button", id: "attach", title: "Put the chosen image on the selected bone (or drag it onto a bone)" },
    "Attach to bone",
  );
  root.append(input, list, hint, attachButton);
  /** Thumbnails: object URLs of the images' PNGs, by image id, made when first shown. */
  const thumbs = new Map<number, string>();
  const thumbOf = (id: number): string | undefined => {
    let url = thumbs.get(id);
    if (url === undefined) {
      try {
        url = URL.createObjectURL(new Blob([session.editor.imagePng(id).slice()], { type: "image/png" }));
      } catch {
        return undefined;
      }
      thumbs.set(id, url);
    }
    return url;
  };
  let chosen: number | undefined;

  const images = (): EditorImage[] => session.editor.images();
  const attach = (imageId: number, boneId: number) => {
    const image = images().find((i) => i.id === imageId);
    const bone = session.boneById(boneId);
    if (!image || !bone) return;
    const name = freeName(
      image.name,
      session.editor.slots().map((s) => s.name),
    );
    // Centred along the bone, so a limb's image lies over its bone.
    const change = session.run((e) => e.addSlot(bone.id, name, image.id, bone.length / 2, 0, 0));
    if (change) status.info(`Attached “${image.name}” to ${bone.name}`);
  };

  const build = () => {
    const all = images();
    if (!all.some((i) => i.id === chosen)) chosen = undefined;
    list.replaceChildren(
      ...all.map((image) => {
        const thumb = el("span", { class: "asset-thumb", "aria-hidden": "true" });
        const url = thumbOf(image.id);
        if (url) thumb.style.backgroundImage = `url("${url}")`;
        const name = el("span", { class: "asset-name" });
        name.textContent = image.name;
        const row = el(
          "li",
          {
            class: "asset",
            role: "option",
            tabindex: "0",
            draggable: "true",
            "data-image-id": String(image.id),
            "aria-selected": String(image.id === chosen),
            title: "Drag onto a bone in the viewport to attach",
          },
          thumb,
          name,
        );
        row.addEventListener("click", () => choose(image.id));
        row.addEventListener("keydown", (event) => {
          if (event.key === "Enter") {
            event.preventDefault();
            choose(image.id);
            attachSelected();
          }
        });
        row.addEventListener("dragstart", (event) => {
          choose(image.id);
          event.dataTransfer?.setData(ASSET_TYPE, String(image.id));
          if (event.dataTransfer) event.dataTransfer.effectAllowed = "copy";
        });
        return row;
      }),
    );
    hint.hidden = all.length > 0;
    enable();
  };
  const choose = (id: number) => {
    chosen = id;
    for (const row of list.querySelectorAll<HTMLElement>(".asset")) {
      row.setAttribute("aria-selected", String(row.dataset.imageId === String(id)));
    }
    enable();
  };
  const enable = () => {
    attachButton.disabled = chosen === undefined || !session.selectedBone();
  };
  const attachSelected = () => {
    const bone = session.selectedBone();
    if (chosen === undefined) status.error("Choose an image in Assets first");
    else if (!bone) status.error("Select a bone to attach the image to");
    else attach(chosen, bone.id);
  };
  attachButton.addEventListener("click", attachSelected);

  const importFiles = async (all: readonly File[]) => {
    if (await spine?.(all)) return;
    for (const file of all.filter(isPsdFile)) {
      const layers = await importPsd(file, session, status);
      if (layers.length > 0) {
        chosen = layers.at(-1);
        build();
      }
    }
    const files = all.filter((file) => !isPsdFile(file));
    if (files.length === 0) return;
    const read: { name: string; bytes: Uint8Array }[] = [];
    const refused: string[] = [];
    for (const [i, file] of files.entries()) {
      status.info(`Reading ${i + 1} of ${files.length}: ${file.name}…`);
      const bytes = new Uint8Array(await file.arrayBuffer());
      if (isPng(bytes)) read.push({ name: file.name, bytes });
      else refused.push(`“${file.name}” is not a PNG image`);
    }
    let added = 0;
    if (read.length > 0) {
      session.begin(read.length === 1 ? `Import ${read[0]?.name}` : `Import ${read.length} images`);
      for (const [i, item] of read.entries()) {
        status.info(`Importing ${i + 1} of ${read.length}: ${item.name}…`);
        const name = freeName(
          baseName(item.name),
          images().map((x) => x.name),
        );
        const change = session.run((e) => e.addImage(name, item.bytes));
        if (change?.created !== undefined) {
          added++;
          chosen = change.created;
        } else {
          refused.push(`“${item.name}” could not be read as an image`);
        }
      }
      session.commit();
      build();
    }
    const done = added > 0 ? `Imported ${added} image${added === 1 ? "" : "s"}` : "Nothing was imported";
    if (refused.length > 0) status.error(`${done}: ${refused.join("; ")}`);
    else status.info(done);
  };
  importButton.addEventListener("click", () => input.click());
  input.addEventListener("change", () => {
    const files = [...(input.files ?? [])];
    input.value = "";
    void importFiles(files);
  });

  // Files dropped on the panel itself.
  root.addEventListener("dragover", (event) => {
    if (!event.dataTransfer?.types.includes("Files")) return;
    event.preventDefault();
    root.classList.add("drop-target");
  });
  root.addEventListener("dragleave", () => root.classList.remove("drop-target"));
  root.addEventListener("drop", (event) => {
    root.classList.remove("drop-target");
    const files = [...(event.dataTransfer?.files ?? [])];
    if (files.length === 0) return;
    event.preventDefault();
    void importFiles(files);
  });

  // An asset dragged over the viewport highlights the bone it would go on.
  const boneAt = (event: DragEvent): number | undefined => {
    const rect = canvas.getBoundingClientRect();
    const [x, y] = [event.clientX - rect.left, event.clientY - rect.top];
    const [wx, wy] = player.toWorld(x, y);
    const [ex] = player.toWorld(x + PICK_RADIUS, y);
    const name = player.character.pickBone(wx, wy, Math.abs(ex - wx));
    return name === undefined ? undefined : session.bones().find((b) => b.name === name)?.id;
  };
  canvas.addEventListener("dragover", (event) => {
    if (!event.dataTransfer?.types.includes(ASSET_TYPE)) return;
    event.preventDefault();
    event.dataTransfer.dropEffect = "copy";
    const bone = boneAt(event);
    view.setHover(bone === undefined ? undefined : session.boneById(bone)?.index);
  });
  canvas.addEventListener("dragleave", () => view.setHover(undefined));
  canvas.addEventListener("drop", (event) => {
    const id = event.dataTransfer?.getData(ASSET_TYPE);
    if (!id) return;
    event.preventDefault();
    event.stopPropagation();
    view.setHover(undefined);
    const bone = boneAt(event);
    if (bone === undefined) status.error("Drop the image onto a bone (show Bones to see them)");
    else attach(Number(id), bone);
  });

  session.onChange((change) => {
    // Another document: its image ids are its own.
    if (change === "reset") {
      for (const url of thumbs.values()) URL.revokeObjectURL(url);
      thumbs.clear();
    }
    if (change === "reset" || change.sections.includes("images")) build();
  });
  view.onChange(enable);
  build();
  return { importFiles, attach };
}
