// The help overlay (`?`): every keyboard shortcut, from the same table the tooltips use.
import { el } from "./dom.js";
import { REDO_KEYS, UNDO_KEYS } from "./history.js";
import { shortcut } from "./keys.js";

const mac = /Mac|iPhone|iPad/.test(navigator.platform);
const MOD = mac ? "⌘" : "Ctrl+";

/** The shortcuts, grouped; tooltips name the same keys. */
export const SHORTCUTS: readonly { group: string; keys: readonly [string, string][] }[] = [
  {
    group: "Tools",
    keys: [
      ["V", "Select tool: click a bone to select it (Shift adds)"],
      ["Drag", "Setup pose: drag a selected bone to move it (Shift: whole units; Escape puts it back)"],
      [`${MOD}drag`, "Setup pose: rotate the selected bone about its origin (Shift: 15° steps)"],
      ["Drag on empty space", "Box select the bones the box touches (Shift adds)"],
      ["Gizmo square", "Setup pose: drag to move the selected bone (Shift: whole units)"],
      ["Gizmo ring", "Setup pose: drag to rotate (Shift: 15° steps)"],
      ["Ring squares", "Setup pose: drag to scale along the bone or across it (Shift: 0.1 steps)"],
      ["Alt + ring square", "Setup pose: drag to shear that axis (Shift: 15° steps)"],
      ["Escape", "Cancel the drag (the bone goes back)"],
      ["M", "Mirror the selected bones and those below them, left ↔ right in the names"],
      ["B", "Bone tool: drag from the selected bone to draw a child"],
      ["Delete", "Delete the selected bone"],
      ["F2", "Rename the focused bone or slot in the hierarchy"],
      ["Drag a slot", "Hierarchy: drop it on another slot to take that place in the draw order"],
      ["◉ ⊡", "Hierarchy: hide a bone (with its slots and the bones below) or a slot, lock it against picking"],
    ],
  },
  {
    group: "Mesh vertices and cloth",
    keys: [
      ["Click, box", "Edit vertices: select vertices (Shift adds or removes)"],
      ["Drag", "Edit vertices: move the selected vertices (Escape puts them back; Edit UVs: only the UVs)"],
      ["Alt + click", "Edit vertices: add a vertex inside the mesh"],
      ["Delete", "Edit vertices: remove the selected vertices"],
      ["Alt + drag", "Paint pins: unpin (or pin, in Unpin mode)"],
    ],
  },
  {
    group: "Animate mode (timeline)",
    keys: [
      ["Animate", "Toolbar: edits become keys at the playhead (auto-key), the viewport shows the timeline's animation"],
      ["K", "Key the selected bones' rotate, translate, scale and shear at the playhead"],
      [", .", "Previous / next frame"],
      ["Space", "Play / pause the timeline"],
      ["Click, Shift+click", "Dopesheet: select a key (Shift adds); drag on empty space for a box"],
      ["Drag a key", "Move the selected keys in time, snapped to frames (Escape puts them back)"],
      ["Delete", "Delete the selected keys (or the selected event)"],
      [`${MOD}C`, "Copy the selected keys (none: the selected bones' keys at the playhead)"],
      [`${MOD}V`, "Paste at the playhead onto the selected bones"],
      [`Shift+${MOD}V`, "Paste mirrored: onto the left ↔ right bones, rotation and shear negated, x negated"],
    ],
  },
  {
    group: "Constraints",
    keys: [["Add IK", "Select the chain's bones, then Shift-click the target last: 1 bone aims, 2 two-bone, 3+ CCD"]],
  },
  {
    group: "View",
    keys: [
      ["Wheel", "Zoom to the pointer"],
      ["Middle drag", "Pan"],
      ["Space + drag", "Pan"],
      ["F", "Fit the character in the view"],
      ["G", "Show or hide the grid"],
      ["Space", "Play / pause the preview"],
      ["Splitters", "Drag a sidebar's edge, or focus it and press ← → (Shift: bigger steps), to resize it"],
    ],
  },
  {
    group: "Edit",
    keys: [
      [UNDO_KEYS, "Undo"],
      [REDO_KEYS, "Redo"],
      [`${MOD}O`, "Open a .gelenk project"],
      [`${MOD}S`, "Save the project"],
      ["?", "Show this help"],
    ],
  },
];

export const OPEN_KEYS = `${MOD}O`;
export const SAVE_KEYS = `${MOD}S`;

export interface Help {
  toggle(): void;
}

export function createHelp(): Help {
  const close = el("button", { type: "button", class: "dialog-close", "aria-label": "Close" }, "×");
  const title = el("h2", { class: "dialog-title" }, "Keyboard shortcuts");
  const groups = SHORTCUTS.map(({ group, keys }) =>
    el(
      "section",
      { class: "help-group" },
      el("h3", {}, group),
      el("dl", {}, ...keys.flatMap(([key, what]) => [el("dt", {}, el("kbd", {}, key)), el("dd", {}, what)])),
    ),
  );
  const dialog = el(
    "dialog",
    { class: "dialog help", id: "help", "aria-labelledby": "help-title" },
    el("div", { class: "dialog-head" }, title, close),
    el("div", { class: "help-groups" }, ...groups),
  );
  title.id = "help-title";
  document.body.append(dialog);
  close.addEventListener("click", () => dialog.close());
  // A click on the backdrop (outside the box) closes it too.
  dialog.addEventListener("click", (event) => {
    if (event.target === dialog) dialog.close();
  });
  const toggle = () => {
    if (dialog.open) dialog.close();
    else dialog.showModal();
  };
  window.addEventListener("keydown", (event) => {
    if (event.key === "?" && shortcut(event)) {
      event.preventDefault();
      toggle();
    }
  });
  return { toggle };
}
