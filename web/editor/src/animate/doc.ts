// The document's animations through the editor's animation commands (`setAnimation`,
// `renameAnimation`, `deleteAnimation`, `addEvent`, `animation`, `eventNames`), read and
// written as the JSON of docs/format.md.
import type { Editor, EditorChange } from "@gelenk/core";
import type { EditSession } from "../session.js";
import type { AnimationJson } from "./model.js";

/** The document's animation names, in file order. */
export function animationNames(session: EditSession): string[] {
  return session.animationNames();
}

/** One animation's JSON (the caller's own copy: edits go through the pure functions of model.ts). */
export function readAnimation(editor: Editor, name: string): AnimationJson | undefined {
  const json = editor.animation(name);
  return json === undefined ? undefined : (JSON.parse(json) as AnimationJson);
}

export function eventNames(editor: Editor): string[] {
  return editor.eventNames();
}

/** Writes an animation (one undo step, or part of an open transaction). */
export function writeAnimation(session: EditSession, animation: AnimationJson): EditorChange | undefined {
  return session.run((e) => e.setAnimation(JSON.stringify(animation)));
}

/** Writes an animation as one undo step named `label` (never inside an open transaction). */
export function writeStep(session: EditSession, label: string, animation: AnimationJson): EditorChange | undefined {
  session.begin(label);
  const change = writeAnimation(session, animation);
  session.commit();
  return change;
}

export function renameAnimation(session: EditSession, name: string, newName: string): EditorChange | undefined {
  return session.run((e) => e.renameAnimation(name, newName));
}

export function deleteAnimation(session: EditSession, name: string): EditorChange | undefined {
  return session.run((e) => e.deleteAnimation(name));
}

export function addEvent(session: EditSession, name: string): EditorChange | undefined {
  return session.run((e) => e.addEvent(name));
}
