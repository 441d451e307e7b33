// Where a bone edit goes: outside animate mode it changes the setup pose (`setBone`); in
// animate mode it becomes keys at the playhead (auto-key), or waits as the pending pose
// (auto-key off) until K keys it or the playhead moves. The inspector, the transform tool
// and the gizmo all edit through `setBoneValue` and read through `boneValues`.
import type { Editor, EditorBone } from "@gelenk/core";
import type { EditSession } from "../session.js";
import { readAnimation, writeAnimation } from "./doc.js";
import { type AnimationJson, type BoneProperty, type KeyValue, setKey } from "./model.js";
import { animateState, type Pose, type PoseProperty } from "./state.js";

/** The message shown when an edit waits for K. */
export const AUTO_KEY_OFF = "Auto-key is off: press K to key";

const TIMELINE: Record<PoseProperty, BoneProperty> = {
  x: "translate",
  y: "translate",
  rotation: "rotate",
  scaleX: "scale",
  scaleY: "scale",
  shearX: "shear",
  shearY: "shear",
};

function setupPose(bone: EditorBone): Pose {
  return {
    x: bone.x,
    y: bone.y,
    rotation: bone.rotation,
    scaleX: bone.scaleX,
    scaleY: bone.scaleY,
    shearX: bone.shearX,
    shearY: bone.shearY,
  };
}

/** The bone's local transform as the viewport shows it now (the runtime's pose: mixer, then IK). */
export function posedValues(session: EditSession, bone: EditorBone): Pose {
  const local = session.character.boneLocal(bone.name);
  if (!local || local.length < 7) return setupPose(bone);
  const [x = 0, y = 0, rotation = 0, scaleX = 1, scaleY = 1, shearX = 0, shearY = 0] = local;
  return { x, y, rotation, scaleX, scaleY, shearX, shearY };
}

/** What the inspector and the drags start from: the posed values in animate mode, else the setup pose. */
export function boneValues(session: EditSession, bone: EditorBone): Pose {
  return animateState.active ? posedValues(session, bone) : setupPose(bone);
}

/** The key value (an offset from setup) that makes the bone show `pose` for one timeline. */
function offset(property: BoneProperty, setup: Pose, pose: Pose): KeyValue | undefined {
  switch (property) {
    case "rotate":
      return { x: pose.rotation - setup.rotation, y: 0 };
    case "translate":
      return { x: pose.x - setup.x, y: pose.y - setup.y };
    case "shear":
      return { x: pose.shearX - setup.shearX, y: pose.shearY - setup.shearY };
    case "scale":
      // Scale keys multiply: a zero setup scale cannot be keyed to anything else.
      if (setup.scaleX === 0 || setup.scaleY === 0) return undefined;
      return { x: pose.scaleX / setup.scaleX, y: pose.scaleY / setup.scaleY };
  }
}

/** Rounds float noise of the f32 pose away (keys are written as the user typed them). */
const tidy = (v: number) => Number(v.toFixed(6));

/**
 * The animation with keys at `time` for the bone's `timelines`, so that it shows `pose`
 * there; undefined when a scale cannot be keyed.
 */
export function keyPose(
  animation: AnimationJson,
  bone: EditorBone,
  pose: Pose,
  timelines: readonly BoneProperty[],
  time: number,
): AnimationJson | undefined {
  let out = animation;
  const setup = setupPose(bone);
  for (const property of timelines) {
    const value = offset(property, setup, pose);
    if (!value) return undefined;
    out = setKey(out, bone.name, property, time, { x: tidy(value.x), y: tidy(value.y) });
  }
  return out;
}

/** The animation with the pending pose keyed at the playhead (for the viewport's copy and for K). */
function withPending(session: EditSession, animation: AnimationJson): AnimationJson {
  let out = animation;
  for (const [name, values] of animateState.pending) {
    const bone = session.bones().find((b) => b.name === name);
    if (!bone) continue;
    const pose = { ...posedWithoutPending(session, bone, name), ...values };
    const timelines = [...new Set(Object.keys(values).map((p) => TIMELINE[p as PoseProperty]))];
    out = keyPose(out, bone, pose, timelines, animateState.time) ?? out;
  }
  return out;
}

/** The pending pose's base: what was posed when the first pending edit of the bone was made. */
const pendingBase = new Map<string, Pose>();
function posedWithoutPending(session: EditSession, bone: EditorBone, name: string): Pose {
  return pendingBase.get(name) ?? posedValues(session, bone);
}

/** The copy of the document the viewport shows while a pose is pending (session.setViewEdit). */
function showPending(session: EditSession): (copy: Editor) => boolean {
  return (copy) => {
    const name = animateState.animation;
    const animation = name === undefined ? undefined : readAnimation(session.editor, name);
    if (!animation || animateState.pending.size === 0) return false;
    try {
      copy.setAnimation(JSON.stringify(withPending(session, animation)));
      return true;
    } catch {
      return false;
    }
  };
}

/** Forgets the pending pose (the playhead moved, or it was keyed); the viewport shows the document again. */
export function dropPending(session: EditSession): void {
  if (animateState.pending.size === 0) return;
  animateState.pending.clear();
  pendingBase.clear();
  session.setViewEdit(undefined);
}

/** Where `setBoneValue` reports (the status bar; set by the timeline panel). */
let sink: { info(text: string): void; error(text: string): void } | undefined;
export function setEditStatus(status: { info(text: string): void; error(text: string): void }): void {
  sink = status;
}
function report(result: EditResult): EditResult {
  if (result.message) (result.error ? sink?.error : sink?.info)?.(result.message);
  return result;
}

export interface EditResult {
  /** A message for the status bar (an error when `error`). */
  message?: string;
  error?: boolean;
}

/**
 * Sets one property of a bone's local transform: the setup pose outside animate mode, a
 * key at the playhead in animate mode (auto-key), or the pending pose (auto-key off).
 */
export function setBoneValue(
  session: EditSession,
  bone: EditorBone,
  property: PoseProperty,
  value: number,
): EditResult {
  if (!animateState.active) {
    session.run((e) => e.setBone(bone.id, property, value));
    return {};
  }
  const name = animateState.animation;
  const animation = name === undefined ? undefined : readAnimation(session.editor, name);
  if (!animation) return report({ message: "Animate: create or choose an animation first", error: true });
  if (!animateState.autoKey) {
    if (!pendingBase.has(bone.name)) pendingBase.set(bone.name, posedValues(session, bone));
    animateState.pending.set(bone.name, { ...animateState.pending.get(bone.name), [property]: value });
    session.setViewEdit(showPending(session));
    animateState.changed();
    return report({ message: AUTO_KEY_OFF });
  }
  const pose = { ...posedValues(session, bone), [property]: value };
  const keyed = keyPose(animation, bone, pose, [TIMELINE[property]], animateState.time);
  if (!keyed) return report({ message: `${bone.name}: a zero setup scale cannot be keyed`, error: true });
  writeAnimation(session, keyed);
  return {};
}

/**
 * K: keys the bones' rotate, translate, scale and shear at the playhead with what they
 * show now (the pending pose included); one undo step.
 */
export function keyBones(session: EditSession, bones: readonly EditorBone[]): EditResult {
  const name = animateState.animation;
  const animation = name === undefined ? undefined : readAnimation(session.editor, name);
  if (!animateState.active || !animation) return { message: "K keys in animate mode, on an animation", error: true };
  if (bones.length === 0) return { message: "K: select the bones to key first", error: true };
  let out = animation;
  for (const bone of bones) {
    out =
      keyPose(out, bone, posedValues(session, bone), ["rotate", "translate", "scale", "shear"], animateState.time) ??
      out;
  }
  animateState.pending.clear();
  pendingBase.clear();
  session.setViewEdit(undefined);
  session.begin(`Key ${bones.map((b) => b.name).join(", ")}`);
  writeAnimation(session, out);
  session.commit();
  return {
    message: `Keyed ${bones.length === 1 ? bones[0]?.name : `${bones.length} bones`} at frame ${animateState.frame}`,
  };
}
