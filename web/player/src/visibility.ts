// Whether a player's canvas can be seen: on screen (IntersectionObserver) and in a
// visible tab (visibilitychange). Players stop their frame loop while it cannot.

export interface VisibilityWatch {
  /** Whether the element can be seen now. */
  readonly visible: boolean;
  stop(): void;
}

/** Watches `element`; calls `changed(visible)` when that flips. */
export function watchVisibility(element: Element, changed: (visible: boolean) => void): VisibilityWatch {
  // Assume on screen until the observer's first report, so the first frame is not delayed.
  let onScreen = true;
  let tabShown = document.visibilityState !== "hidden";
  let visible = onScreen && tabShown;
  const update = () => {
    const now = onScreen && tabShown;
    if (now === visible) return;
    visible = now;
    changed(now);
  };
  const onVisibilityChange = () => {
    tabShown = document.visibilityState !== "hidden";
    update();
  };
  document.addEventListener("visibilitychange", onVisibilityChange);
  // A margin, so a player scrolled into view is already running when it appears.
  const observer =
    typeof IntersectionObserver === "function"
      ? new IntersectionObserver(
          (entries) => {
            const last = entries[entries.length - 1];
            if (!last) return;
            onScreen = last.isIntersecting;
            update();
          },
          { rootMargin: "64px" },
        )
      : undefined;
  observer?.observe(element);
  return {
    get visible() {
      return visible;
    },
    stop() {
      observer?.disconnect();
      document.removeEventListener("visibilitychange", onVisibilityChange);
    },
  };
}
