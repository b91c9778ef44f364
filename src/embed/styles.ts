// Styles of <sinew-player>'s shadow DOM. Themable from outside through CSS custom properties
// (--sinew-accent, --sinew-surface, --sinew-text, --sinew-muted, --sinew-font) and ::part().

export const playerStyles = /* css */ `
:host {
  --sinew-accent: #e9b35a;
  --sinew-surface: rgba(22, 24, 29, 0.82);
  --sinew-surface-solid: #1d2026;
  --sinew-border: rgba(255, 255, 255, 0.08);
  --sinew-text: #e6e8ec;
  --sinew-muted: #8b919c;
  --sinew-font: system-ui, -apple-system, 'Segoe UI', Roboto, Ubuntu, sans-serif;
  display: block;
  position: relative;
  min-width: 200px;
  min-height: 150px;
  width: 640px;
  height: 360px;
  background: #16181d;
  color: var(--sinew-text);
  font: 13px/1.3 var(--sinew-font);
  contain: strict;
  outline: none;
  user-select: none;
  -webkit-user-select: none;
}
:host(:focus-visible) { box-shadow: inset 0 0 0 2px var(--sinew-accent); }
* { box-sizing: border-box; }
.viewport { position: absolute; inset: 0; overflow: hidden; container: player / inline-size; }
canvas { display: block; width: 100%; height: 100%; touch-action: none; cursor: grab; }
canvas:active { cursor: grabbing; }
.overlay { position: absolute; inset: 0; pointer-events: none; }
.overlay > * { pointer-events: auto; }

/* Toolbars: view modes top-left, camera presets top-right. */
.toolbar {
  position: absolute; top: 12px; display: flex; gap: 8px; align-items: center;
}
.toolbar.left { left: 12px; }
.toolbar.right { right: 12px; }
.segmented {
  display: inline-flex; padding: 3px; gap: 2px; border-radius: 9px;
  background: var(--sinew-surface); border: 1px solid var(--sinew-border);
  backdrop-filter: blur(8px);
}
.segmented button {
  font: 500 12px/1 var(--sinew-font); color: var(--sinew-muted); background: transparent;
  border: 0; border-radius: 6px; padding: 6px 10px; cursor: pointer; letter-spacing: 0.01em;
}
.segmented button:hover { color: var(--sinew-text); background: rgba(255, 255, 255, 0.06); }
.segmented button[aria-pressed='true'] { color: #15171b; background: var(--sinew-accent); }
.segmented button:focus-visible, .transport button:focus-visible, .transport select:focus-visible,
.transport input:focus-visible { outline: 2px solid var(--sinew-accent); outline-offset: 1px; }

/* Transport bar along the bottom edge. */
.transport {
  position: absolute; left: 0; right: 0; bottom: 0; height: 48px;
  display: flex; align-items: center; gap: 10px; padding: 0 12px;
  background: linear-gradient(to top, rgba(14, 15, 18, 0.94), rgba(14, 15, 18, 0.78));
  border-top: 1px solid var(--sinew-border);
  backdrop-filter: blur(8px);
}
.transport button {
  display: inline-grid; place-items: center; width: 32px; height: 32px; padding: 0;
  border: 0; border-radius: 8px; background: transparent; color: var(--sinew-text); cursor: pointer;
}
.transport button:hover { background: rgba(255, 255, 255, 0.08); }
.transport button.play { width: 36px; height: 36px; background: var(--sinew-accent); color: #15171b; border-radius: 50%; }
.transport button.play:hover { filter: brightness(1.08); background: var(--sinew-accent); }
.transport button[aria-pressed='true'] { color: var(--sinew-accent); }
.transport button[aria-pressed='false'] { color: var(--sinew-muted); }
.transport svg { width: 18px; height: 18px; fill: currentColor; }
.time {
  font: 500 12px/1 ui-monospace, 'SF Mono', 'Cascadia Mono', Menlo, Consolas, monospace;
  font-variant-numeric: tabular-nums; color: var(--sinew-text); white-space: nowrap;
}
.time .total, .frame { color: var(--sinew-muted); }
.frame { font: 12px/1 ui-monospace, Menlo, Consolas, monospace; font-variant-numeric: tabular-nums; white-space: nowrap; min-width: 11ch; text-align: right; }
.scrub { flex: 1; min-width: 60px; }
input[type='range'] {
  -webkit-appearance: none; appearance: none; width: 100%; height: 20px; background: transparent; cursor: pointer; margin: 0;
}
input[type='range']::-webkit-slider-runnable-track {
  height: 4px; border-radius: 2px;
  background: linear-gradient(to right, var(--sinew-accent) 0 var(--progress, 0%), rgba(255, 255, 255, 0.16) var(--progress, 0%) 100%);
}
input[type='range']::-webkit-slider-thumb {
  -webkit-appearance: none; width: 14px; height: 14px; margin-top: -5px; border-radius: 50%;
  background: #fff; border: 0; box-shadow: 0 1px 3px rgba(0, 0, 0, 0.5);
}
input[type='range']::-moz-range-track { height: 4px; border-radius: 2px; background: rgba(255, 255, 255, 0.16); }
input[type='range']::-moz-range-progress { height: 4px; border-radius: 2px; background: var(--sinew-accent); }
input[type='range']::-moz-range-thumb { width: 14px; height: 14px; border-radius: 50%; background: #fff; border: 0; }
select {
  font: 500 12px/1 var(--sinew-font); color: var(--sinew-text); background: rgba(255, 255, 255, 0.06);
  border: 1px solid var(--sinew-border); border-radius: 7px; padding: 6px 8px; cursor: pointer;
}
select option { background: var(--sinew-surface-solid); color: var(--sinew-text); }

.status {
  position: absolute; left: 50%; top: 14px; transform: translateX(-50%);
  padding: 6px 12px; border-radius: 999px; background: var(--sinew-surface); border: 1px solid var(--sinew-border);
  color: var(--sinew-muted); font-size: 12px; display: none;
}
.status[data-show='true'] { display: block; }
[hidden] { display: none !important; }

/* Compact: the player's own width decides (a widget in a column, an iframe), not the window's. */
.compact-select { display: none; }
@container player (max-width: 700px) {
  .segmented { display: none; }
  .compact-select { display: block; background: var(--sinew-surface); backdrop-filter: blur(8px); }
  .toolbar { top: 8px; }
  .toolbar.left { left: 8px; }
  .toolbar.right { right: 8px; }
  .frame, .speed-label { display: none; }
  .transport { gap: 6px; padding: 0 8px; }
}
@container player (max-width: 420px) {
  .transport { height: 40px; gap: 4px; padding: 0 6px; }
  .transport button { width: 28px; height: 28px; }
  .transport button.play { width: 30px; height: 30px; }
  .transport .step, .time .total { display: none; }
  .transport select { padding: 4px 4px; }
}
@container player (max-width: 300px) {
  .transport select, .transport button.loop { display: none; }
}
`;
