// Animate mode: the toolbar's Animate toggle (one of three exclusive views with the
// preview and the setup pose). The viewport shows the timeline's animation alone on layer
// 0 at the playhead, paused unless the timeline plays; edits become keys (bone-edit.ts).
import type { Character, Editor } from "@gelenk/core";
import type { Player } from "@gelenk/player";
import { el } from "../dom.js";
import type { EditSession } from "../session.js";
import { dropPending } from "./bone-edit.js";
import { animationNames, readAnimation } from "./doc.js";
import { type AnimationJson, allKeys, durationOf, fpsOf, sameKey, snapTime } from "./model.js";
import { animateState } from "./state.js";

export interface AnimateModeOptions {
  session: EditSession;
  player: Player;
  /** The toolbar's play toggle (its label follows the timeline's playback in animate mode). */
  playToggle: HTMLButtonElement;
  /** Turns the setup pose off (the three views are exclusive). */
  leaveSetup(): void;
  /** The preview stops while animate mode shows, and plays on as before after. */
  pausePreview(): void;
  resumePreview(): void;
  /** The mode changed (the status line). */
  onModeChange(): void;
}

export interface AnimateMode {
  readonly button: HTMLButtonElement;
  readonly active: boolean;
  enter(): void;
  leave(): void;
  togglePlay(): void;
  /** Moves the playhead (snapped to frames); the pending pose is dropped. */
  seek(seconds: number): void;
  /** The timeline's animation as in the document now. */
  animation(): AnimationJson | undefined;
  /** Puts another animation on the timeline. */
  choose(name: string | undefined): void;
}

export function createAnimateMode(options: AnimateModeOptions): AnimateMode {
  const { session, player, playToggle } = options;
  const button = el("button", {
    type: "button",
    id: "animate-toggle",
    "aria-pressed": "false",
    title: "Animate: edits become keys at the timeline's playhead",
  });
  button.textContent = "Animate";

  // Read once per document version (the panels ask on every playhead move); callers
  // treat it as read-only and edit through model.ts, which copies.
  let cached:
    | { editor: Editor; version: number; name: string | undefined; animation: AnimationJson | undefined }
    | undefined;
  const current = () => {
    const name = animateState.animation;
    const { editor } = session;
    if (cached?.editor !== editor || cached.version !== editor.version || cached.name !== name) {
      const animation = name === undefined ? undefined : readAnimation(editor, name);
      cached = { editor, version: editor.version, name, animation };
    }
    return cached.animation;
  };
  const duration = () => {
    const a = current();
    return a ? durationOf(a) : 0;
  };
  /** Reads the animation's frame rate and keeps the choice valid after a change. */
  const sync = () => {
    const names = animationNames(session);
    const name = animateState.animation;
    if (name === undefined || !names.includes(name)) animateState.set({ animation: names[0] });
    const a = current();
    animateState.set({ fps: a ? fpsOf(a) : 30 });
    // Keys that went away (undo, delete) are no longer selected.
    const keys = a ? allKeys(a) : [];
    animateState.selection = animateState.selection.filter((s) => keys.some((k) => sameKey(k, s)));
  };

  const pose = (character: Character) => {
    sync();
    const name = animateState.animation;
    if (name === undefined || !player.project.animationNames().includes(name)) return;
    // Paused, the animation does not loop: its last frame shows as itself, not as frame 0.
    character.setAnimation(name, animateState.playing && animateState.loop);
    character.setTime(animateState.time);
  };

  const label = () => {
    playToggle.textContent = animateState.playing ? "Pause" : "Play";
  };

  /** The play range in seconds: the in and out frames, or the whole animation. */
  const range = (): [number, number] => {
    const d = duration();
    const fps = animateState.fps;
    const from = Math.min(Math.max(0, (animateState.rangeIn ?? 0) / fps), d);
    const to = Math.max(from, Math.min(d, animateState.rangeOut === undefined ? d : animateState.rangeOut / fps));
    return [from, to];
  };
  let previewSpeed = 1;
  const setPlaying = (on: boolean) => {
    if (on === animateState.playing) return;
    animateState.playing = on;
    if (on) {
      const [from, to] = range();
      if (animateState.time >= to - 1e-6 || animateState.time < from) animateState.set({ time: from });
      dropPending(session);
      player.speed = animateState.speed;
      player.play();
    } else {
      player.pause();
      animateState.set({ time: snapTime(wrapped(session.character.time), animateState.fps) });
    }
    session.refreshView();
    label();
    animateState.changed();
  };

  const wrapped = (t: number) => {
    const d = duration();
    if (d <= 0) return 0;
    return animateState.loop ? t % d : Math.min(t, d);
  };

  // While the timeline plays, the playhead follows the character.
  const follow = () => {
    if (animateState.active && animateState.playing) {
      const [from, to] = range();
      const t = wrapped(session.character.time);
      const whole = from <= 0 && to >= duration();
      if (!animateState.loop && (session.character.time >= to || t >= to)) {
        session.character.setTime(to);
        animateState.set({ time: to });
        setPlaying(false);
      } else if (!whole && (t >= to || t < from)) {
        // The play range loops on its own: back to the in frame.
        const back = to > from ? from + ((((t - from) % (to - from)) + (to - from)) % (to - from)) : from;
        session.character.setTime(back);
        animateState.set({ time: back });
        animateState.changed();
      } else {
        animateState.set({ time: t });
        animateState.changed();
      }
    }
    requestAnimationFrame(follow);
  };
  requestAnimationFrame(follow);

  const mode: AnimateMode = {
    button,
    get active() {
      return animateState.active;
    },
    enter() {
      if (animateState.active) return;
      options.leaveSetup();
      options.pausePreview();
      previewSpeed = player.speed;
      animateState.set({ active: true });
      animateState.playing = false;
      player.pause();
      sync();
      session.setAnimateMode(pose);
      button.setAttribute("aria-pressed", "true");
      label();
      animateState.changed();
      options.onModeChange();
    },
    leave() {
      if (!animateState.active) return;
      animateState.playing = false;
      dropPending(session);
      animateState.set({ active: false });
      button.setAttribute("aria-pressed", "false");
      session.setAnimateMode(undefined);
      player.speed = previewSpeed;
      options.resumePreview();
      animateState.changed();
      options.onModeChange();
    },
    togglePlay() {
      setPlaying(!animateState.playing);
    },
    seek(seconds) {
      const t = Math.min(snapTime(seconds, animateState.fps), Math.max(duration(), 0));
      if (animateState.playing) setPlaying(false);
      animateState.set({ time: t });
      if (animateState.pending.size > 0) dropPending(session);
      else {
        session.character.setTime(t);
        session.character.update();
      }
      animateState.changed();
    },
    animation: current,
    choose(name) {
      if (animateState.playing) setPlaying(false);
      dropPending(session);
      animateState.set({ animation: name, time: 0 });
      if (animateState.active) session.refreshView();
      else sync();
      animateState.changed();
    },
  };
  button.addEventListener("click", () => (animateState.active ? mode.leave() : mode.enter()));
  session.onChange(() => {
    sync();
    animateState.changed();
  });
  return mode;
}
