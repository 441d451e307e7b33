// Delete (or Backspace) deletes the selected bone; when it has children, the editor asks
// whether they go with it or move to its parent (keeping where they are).
import { ask } from "./dialog.js";
import { shortcut } from "./keys.js";
import type { EditSession } from "./session.js";

export function attachDeleteBone(session: EditSession): void {
  const remove = async () => {
    const bone = session.selectedBone();
    if (!bone) return;
    const children = session.bones().filter((b) => b.parent === bone.id).length;
    let withChildren = false;
    if (children > 0) {
      const answer = await ask(
        `Delete ${bone.name}?`,
        `${bone.name} has ${children === 1 ? "a child bone" : `${children} child bones`}. Delete ${children === 1 ? "it" : "them"} too, or keep ${children === 1 ? "it" : "them"} in place under ${bone.name}'s parent?`,
        [
          { value: "cancel", label: "Cancel" },
          { value: "keep", label: "Keep children" },
          { value: "all", label: "Delete all", primary: true },
        ],
      );
      if (answer === undefined || answer === "cancel") return;
      withChildren = answer === "all";
    }
    session.run((e) => e.deleteBone(bone.id, withChildren));
  };
  window.addEventListener("keydown", (event) => {
    if ((event.key === "Delete" || event.key === "Backspace") && shortcut(event) && !event.shiftKey) {
      if (document.querySelector("dialog[open]")) return;
      event.preventDefault();
      void remove();
    }
  });
}
