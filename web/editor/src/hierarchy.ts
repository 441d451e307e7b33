// The hierarchy panel: bones nested under their parents, each bone's slots under it.
// Click selects (Shift adds; a slot row selects the slot, for its mesh in the inspector,
// and its bone), double-click or F2 renames in place, dragging a bone onto another makes
// it that bone's child (keeping where it is), the caret folds a branch.
// Names are always set as text, never parsed as HTML.
import type { EditorBone, EditorSlot } from "@gelenk/core";
import { el } from "./dom.js";
import type { OverlayView } from "./overlays.js";
import type { EditSession } from "./session.js";

/** The drag payload of a bone row: the bone's id. */
const BONE_TYPE = "application/x-gelenk-bone";

export function createHierarchy(root: HTMLElement, session: EditSession, view: OverlayView): void {
  const tree = el("ul", { class: "tree", role: "tree", "aria-label": "Bones and slots", id: "hierarchy-tree" });
  root.append(tree);
  const folded = new Set<number>();
  let signature = "";
  let renaming = false;

  const rows = new Map<number, HTMLElement>();
  const slotRows = new Map<number, HTMLElement>();
  /** The bone being dragged onto a new parent (dragover cannot read the drag's data). */
  let dragged: number | undefined;
  const clearDropMark = () => {
    for (const r of tree.querySelectorAll(".drop-into")) r.classList.remove("drop-into");
  };
  const build = () => {
    const bones = session.bones();
    const slots = session.editor.slots();
    // Rebuild only when the tree's shape or names changed (a scrub changes neither).
    const next = JSON.stringify([
      bones.map((b) => [b.id, b.name, b.parent]),
      slots.map((s) => [s.id, s.name, s.bone]),
      [...folded],
    ]);
    if (next === signature || renaming) return;
    signature = next;
    rows.clear();
    slotRows.clear();
    const children = new Map<number | undefined, EditorBone[]>();
    for (const bone of bones) {
      const list = children.get(bone.parent) ?? [];
      list.push(bone);
      children.set(bone.parent, list);
    }
    const slotsOf = new Map<number | undefined, EditorSlot[]>();
    for (const slot of slots) {
      const list = slotsOf.get(slot.bone) ?? [];
      list.push(slot);
      slotsOf.set(slot.bone, list);
    }
    const item = (bone: EditorBone, depth: number): HTMLElement => {
      const kids = children.get(bone.id) ?? [];
      const own = slotsOf.get(bone.id) ?? [];
      const open = !folded.has(bone.id);
      const caret = el("button", {
        type: "button",
        class: "tree-caret",
        tabindex: "-1",
        "aria-label": open ? "Fold" : "Unfold",
        hidden: kids.length + own.length === 0,
      });
      caret.textContent = open ? "▾" : "▸";
      caret.addEventListener("click", (event) => {
        event.stopPropagation();
        if (open) folded.add(bone.id);
        else folded.delete(bone.id);
        build();
      });
      const name = el("span", { class: "tree-name" });
      name.textContent = bone.name;
      const row = el(
        "div",
        { class: "tree-row", tabindex: "0", "data-bone-id": String(bone.id), style: `--depth: ${depth}` },
        caret,
        el("span", { class: "tree-icon bone-icon", "aria-hidden": "true" }),
        name,
      );
      row.addEventListener("click", (event) => session.selectBone(bone.id, event.shiftKey));
      row.draggable = true;
      row.addEventListener("dragstart", (event) => {
        dragged = bone.id;
        event.dataTransfer?.setData(BONE_TYPE, String(bone.id));
        if (event.dataTransfer) event.dataTransfer.effectAllowed = "move";
      });
      row.addEventListener("dragend", () => {
        dragged = undefined;
        clearDropMark();
      });
      row.addEventListener("dragover", (event) => {
        if (dragged === undefined || dragged === bone.id || dragged === bone.parent) return;
        event.preventDefault();
        if (event.dataTransfer) event.dataTransfer.dropEffect = "move";
        clearDropMark();
        row.classList.add("drop-into");
      });
      row.addEventListener("dragleave", () => row.classList.remove("drop-into"));
      row.addEventListener("drop", (event) => {
        const moving = dragged;
        dragged = undefined;
        clearDropMark();
        if (moving === undefined || moving === bone.id) return;
        event.preventDefault();
        // Refused moves (into its own descendant) say why in the status bar.
        session.run((e) => e.reparent(moving, bone.id));
      });
      row.addEventListener("dblclick", () => startRename(row, name, bone));
      row.addEventListener("keydown", (event) => {
        if (event.key === "F2") startRename(row, name, bone);
        else if (event.key === "Enter" || event.key === " ") {
          event.preventDefault();
          session.selectBone(bone.id, event.shiftKey);
        } else if (event.key === "ArrowDown" || event.key === "ArrowUp") {
          event.preventDefault();
          const all = [...tree.querySelectorAll<HTMLElement>(".tree-row")];
          all[all.indexOf(row) + (event.key === "ArrowDown" ? 1 : -1)]?.focus();
        }
      });
      rows.set(bone.id, row);
      const li = el("li", { role: "treeitem", "aria-expanded": String(open) }, row);
      if (open && kids.length + own.length > 0) {
        const group = el("ul", { role: "group" });
        for (const slot of own) group.append(slotItem(slot, depth + 1));
        for (const kid of kids) group.append(item(kid, depth + 1));
        li.append(group);
      }
      return li;
    };
    const slotItem = (slot: EditorSlot, depth: number): HTMLElement => {
      const name = el("span", { class: "tree-name" });
      name.textContent = slot.name;
      const detail = el("span", { class: "tree-detail" });
      detail.textContent = slot.attachment ?? "";
      const row = el(
        "div",
        { class: "tree-row slot-row", tabindex: "0", "data-slot-id": String(slot.id), style: `--depth: ${depth}` },
        el("span", { class: "tree-caret", "aria-hidden": "true" }),
        el("span", { class: "tree-icon slot-icon", "aria-hidden": "true" }),
        name,
        detail,
      );
      // Clicking a slot selects it (for its mesh and weights in the inspector) and its bone;
      // clicking the selected slot again lets it go.
      const pick = () => {
        const again = session.selectedSlot === slot.id;
        session.selectSlot(again ? undefined : slot.id);
        if (!again) session.selectBone(slot.bone);
      };
      row.addEventListener("click", pick);
      row.addEventListener("keydown", (event) => {
        if (event.key === "Enter" || event.key === " ") {
          event.preventDefault();
          pick();
        } else if (event.key === "ArrowDown" || event.key === "ArrowUp") {
          event.preventDefault();
          const all = [...tree.querySelectorAll<HTMLElement>(".tree-row")];
          all[all.indexOf(row) + (event.key === "ArrowDown" ? 1 : -1)]?.focus();
        }
      });
      slotRows.set(slot.id, row);
      return el("li", { role: "treeitem" }, row);
    };
    tree.replaceChildren(...(children.get(undefined) ?? []).map((b) => item(b, 0)));
    mark();
  };

  const startRename = (row: HTMLElement, name: HTMLElement, bone: EditorBone) => {
    if (renaming) return;
    renaming = true;
    const input = el("input", { type: "text", class: "tree-rename", "aria-label": "New name", spellcheck: "false" });
    input.value = bone.name;
    name.replaceWith(input);
    input.focus();
    input.select();
    let done = false;
    const finish = (accept: boolean) => {
      if (done) return;
      done = true;
      renaming = false;
      const value = input.value;
      input.replaceWith(name);
      if (accept && value !== bone.name) session.run((e) => e.renameBone(bone.id, value));
      signature = "";
      build();
      rows.get(bone.id)?.focus();
    };
    input.addEventListener("keydown", (event) => {
      event.stopPropagation();
      if (event.key === "Enter") finish(true);
      if (event.key === "Escape") finish(false);
    });
    input.addEventListener("blur", () => finish(true));
    input.addEventListener("click", (event) => event.stopPropagation());
    row.classList.add("renaming");
    // Selecting text in the field must not drag the row.
    row.draggable = false;
  };

  /** Marks the selected rows (the selection lives in the overlay view). */
  const mark = () => {
    const selected = new Set(view.selection.map((i) => session.bones()[i]?.id));
    for (const [id, row] of rows) {
      const on = selected.has(id);
      row.classList.toggle("selected", on);
      row.setAttribute("aria-selected", String(on));
    }
    for (const [id, row] of slotRows) {
      const on = id === session.selectedSlot;
      row.classList.toggle("selected", on);
      row.setAttribute("aria-selected", String(on));
    }
  };

  session.onChange((change) => {
    if (change === "reset" || change.sections.some((s) => s === "bones" || s === "slots")) build();
  });
  view.onChange(mark);
  session.onSlotSelect(mark);
  build();
}
