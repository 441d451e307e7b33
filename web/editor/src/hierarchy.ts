// The hierarchy panel: bones nested under their parents, each bone's slots under it.
// Click selects (Shift adds; a slot row selects the slot, for its mesh in the inspector,
// and its bone), double-click or F2 renames in place, dragging a bone onto another makes
// it that bone's child (keeping where it is), the caret folds a branch.
// Each row has an eye and a lock toggle (editor view state, as Spine's: no undo step): a
// hidden bone hides its slots and every bone below it, a locked one cannot be picked in
// the viewport. Dragging a slot row onto another moves it there in the draw order.
// Names are always set as text, never parsed as HTML.
import type { EditorBone, EditorSlot } from "@gelenk/core";
import { el } from "./dom.js";
import type { OverlayView } from "./overlays.js";
import type { EditSession, ViewKind } from "./session.js";

/** The drag payload of a bone row: the bone's id. */
const BONE_TYPE = "application/x-gelenk-bone";
/** The drag payload of a slot row: the slot's id. */
const SLOT_TYPE = "application/x-gelenk-slot";

/** A row's rename in place: its shown name, the name now, how to set it, and how to focus the row again. */
interface Rename {
  name: HTMLElement;
  current: string;
  apply: (value: string) => void;
  refocus: () => void;
}

/** The eye and lock buttons of a row. */
function viewToggles(session: EditSession, kind: ViewKind, id: number, name: string): HTMLElement {
  const button = (what: "hide" | "lock", title: string) => {
    const b = el("button", {
      type: "button",
      class: `tree-toggle tree-${what}`,
      "data-toggle": what,
      "aria-pressed": "false",
      "aria-label": `${what === "hide" ? "Hide" : "Lock"} ${name}`,
      title,
    });
    b.addEventListener("click", (event) => {
      event.stopPropagation();
      const on = b.getAttribute("aria-pressed") !== "true";
      if (what === "hide") session.setHidden(kind, id, on);
      else session.setLocked(kind, id, on);
    });
    // Neither the row's rename nor its keys act on the toggle.
    b.addEventListener("dblclick", (event) => event.stopPropagation());
    b.addEventListener("keydown", (event) => {
      if (event.key === "Enter" || event.key === " " || event.key === "F2") event.stopPropagation();
    });
    return b;
  };
  const what = kind === "bones" ? "bone (its slots and the bones below it)" : "slot";
  return el(
    "span",
    { class: "tree-toggles" },
    button("hide", `Hide this ${what} in the viewport (view only, not saved or undone)`),
    button("lock", `Lock this ${what}: the viewport does not pick it (view only)`),
  );
}

export function createHierarchy(root: HTMLElement, session: EditSession, view: OverlayView): void {
  const tree = el("ul", { class: "tree", role: "tree", "aria-label": "Bones and slots", id: "hierarchy-tree" });
  root.append(tree);
  const folded = new Set<number>();
  let signature = "";
  let renaming = false;

  const rows = new Map<number, HTMLElement>();
  const slotRows = new Map<number, HTMLElement>();
  /**
   * The bone being dragged onto a new parent, the slot being dragged to another place in
   * the draw order (dragover cannot read the drag's data).
   */
  const dragged: Partial<Record<ViewKind, number>> = {};
  const clearDropMark = () => {
    for (const r of tree.querySelectorAll(".drop-into")) r.classList.remove("drop-into");
  };
  /** Makes `row` (of bone or slot `id`) draggable onto rows of its kind that `accepts`. */
  const dragRow = (
    row: HTMLElement,
    kind: ViewKind,
    id: number,
    accepts: (moving: number) => boolean,
    drop: (moving: number) => void,
  ) => {
    row.draggable = true;
    row.addEventListener("dragstart", (event) => {
      dragged[kind] = id;
      event.dataTransfer?.setData(kind === "bones" ? BONE_TYPE : SLOT_TYPE, String(id));
      if (event.dataTransfer) event.dataTransfer.effectAllowed = "move";
    });
    row.addEventListener("dragend", () => {
      dragged[kind] = undefined;
      clearDropMark();
    });
    row.addEventListener("dragover", (event) => {
      const moving = dragged[kind];
      if (moving === undefined || moving === id || !accepts(moving)) return;
      event.preventDefault();
      if (event.dataTransfer) event.dataTransfer.dropEffect = "move";
      clearDropMark();
      row.classList.add("drop-into");
    });
    row.addEventListener("dragleave", () => row.classList.remove("drop-into"));
    row.addEventListener("drop", (event) => {
      const moving = dragged[kind];
      dragged[kind] = undefined;
      clearDropMark();
      if (moving === undefined || moving === id) return;
      event.preventDefault();
      drop(moving);
    });
  };
  /**
   * A row's keys: double-click or F2 renames it in place (`name`, the shown name, turns
   * into a field), Enter or Space picks it, the arrows move to the next or previous row.
   */
  const rowKeys = (row: HTMLElement, renamed: Rename, pick: (event: KeyboardEvent) => void) => {
    const rename = () => startRename(row, renamed);
    row.addEventListener("dblclick", rename);
    row.addEventListener("keydown", (event) => {
      if (event.key === "F2") rename();
      else if (event.key === "Enter" || event.key === " ") {
        event.preventDefault();
        pick(event);
      } else if (event.key === "ArrowDown" || event.key === "ArrowUp") {
        event.preventDefault();
        const all = [...tree.querySelectorAll<HTMLElement>(".tree-row")];
        all[all.indexOf(row) + (event.key === "ArrowDown" ? 1 : -1)]?.focus();
      }
    });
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
        viewToggles(session, "bones", bone.id, bone.name),
      );
      row.addEventListener("click", (event) => session.selectBone(bone.id, event.shiftKey));
      dragRow(
        row,
        "bones",
        bone.id,
        (moving) => moving !== bone.parent,
        // Refused moves (into its own descendant) say why in the status bar.
        (moving) => session.run((e) => e.reparent(moving, bone.id)),
      );
      rowKeys(
        row,
        {
          name,
          current: bone.name,
          apply: (value) => session.run((e) => e.renameBone(bone.id, value)),
          refocus: () => rows.get(bone.id)?.focus(),
        },
        (event) => session.selectBone(bone.id, event.shiftKey),
      );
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
        viewToggles(session, "slots", slot.id, slot.name),
      );
      // Drop a slot on another: it takes that slot's place in the draw order (one undo step).
      dragRow(
        row,
        "slots",
        slot.id,
        () => true,
        (moving) => {
          const index = session.editor.slots().findIndex((s) => s.id === slot.id);
          if (index < 0) return;
          const name = session.editor.slots().find((s) => s.id === moving)?.name ?? "slot";
          session.begin(`Move ${name} in the draw order`);
          session.run((e) => e.moveSlot(moving, index));
          session.commit();
        },
      );
      // Clicking a slot selects it (for its mesh and weights in the inspector) and its bone;
      // clicking the selected slot again lets it go.
      const pick = () => {
        const again = session.selectedSlot === slot.id;
        session.selectSlot(again ? undefined : slot.id);
        if (!again) session.selectBone(slot.bone);
      };
      row.addEventListener("click", pick);
      rowKeys(
        row,
        {
          name,
          current: slot.name,
          apply: (value) => session.run((e) => e.renameSlot(slot.id, value)),
          refocus: () => slotRows.get(slot.id)?.focus(),
        },
        pick,
      );
      slotRows.set(slot.id, row);
      return el("li", { role: "treeitem" }, row);
    };
    tree.replaceChildren(...(children.get(undefined) ?? []).map((b) => item(b, 0)));
    mark();
    markToggles();
  };

  const startRename = (row: HTMLElement, { name, current, apply, refocus }: Rename) => {
    if (renaming) return;
    renaming = true;
    const input = el("input", { type: "text", class: "tree-rename", "aria-label": "New name", spellcheck: "false" });
    input.value = current;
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
      if (accept && value !== current) apply(value);
      signature = "";
      build();
      refocus();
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

  /** Shows the eye and lock toggles' state; a row hidden or locked through its bone is dimmed. */
  const markToggles = () => {
    const slots = new Map(session.editor.slots().map((s) => [s.id, s]));
    const show = (row: HTMLElement, kind: ViewKind, id: number, hidden: boolean, locked: boolean) => {
      row.querySelector(".tree-hide")?.setAttribute("aria-pressed", String(session.isHidden(kind, id)));
      row.querySelector(".tree-lock")?.setAttribute("aria-pressed", String(session.isLocked(kind, id)));
      row.classList.toggle("view-hidden", hidden);
      row.classList.toggle("view-locked", locked);
    };
    for (const [id, row] of rows) show(row, "bones", id, session.boneHidden(id), session.boneLocked(id));
    for (const [id, row] of slotRows) {
      const slot = slots.get(id);
      if (slot) show(row, "slots", id, session.slotHidden(slot), session.slotLocked(slot));
    }
  };

  session.onChange((change) => {
    if (change === "reset" || change.sections.some((s) => s === "bones" || s === "slots")) build();
  });
  view.onChange(mark);
  session.onSlotSelect(mark);
  session.onViewStateChange(markToggles);
  build();
}
