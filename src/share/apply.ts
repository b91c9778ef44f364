// Share links on a live <sinew-player>: load what a link names and show it as the link says
// (applyShareUrl), keep the address in step with the view (bindShareState), and make the link of what
// is shown (currentShareUrl). Used by the app (src/ui/app.ts) and by embed.html alike.
//
// The URL model itself is in ./state.ts (pure); loading hosted files in ./fetch-clip.ts;
// self-contained clips in ../formats/pack.ts. docs/share-links.md describes links for users.
//
// Semantics chosen here (and documented in docs/share-links.md):
// - `t` present = paused at that time; no `t` = playing (the app autoplays). So the address carries
//   `t` only while paused, and is not rewritten while playing (no replaceState per frame, ever).
// - Every address write is history.replaceState (no history entries: Back leaves the page), at most
//   one per `delayMs` (250 ms), and only after something changed once the link was applied.
// - Keys the link leaves out leave the player as it is; a bad value is reported and skipped.

import { toErrorDetail } from '../embed/clip.ts';
import type { ClipInputWithOrigin, FigureOrigin } from '../embed/features/clip-data.ts';
import type { SinewPlayer } from '../embed/sinew-player.ts';
import { isPackError, unpackClip } from '../formats/pack.ts';
import type { Orbit } from '../render/index.ts';
import { NEUTRAL_SHAPE, SHAPE_KEYS } from '../skin/shape.ts';
import { BUNDLED_CLIPS, bundledClipUrls } from './clips.ts';
import { fetchClipPair, isClipFetchError, type PairProgress } from './fetch-clip.ts';
import {
  type BundledSource,
  type ClipSource,
  DEFAULT_COLOR_MODES,
  formatShareUrl,
  type HistoryLike,
  type HostedSource,
  type LocationLike,
  parseShareUrl,
  type ShareState,
  ShareStateSync,
} from './state.ts';

/** One problem met while applying a link. Plain text: show it with textContent. */
export interface ShareApplyError {
  /** 'link' (a bad query or fragment value), 'fetch' (ClipFetchError), 'data' (PackError), or the player's error type ('parse', 'mismatch', 'input'). */
  type: string;
  /** ClipFetchError kind, PackError code, ParseError code, or the link key for 'link'. */
  code: string;
  /** File name the problem is about ('' when none). */
  file: string;
  /** 1-based line in that file, 0 when not about a line. */
  line: number;
  message: string;
  /** True when the player already reported it with its own `error` event (do not show it twice). */
  reported: boolean;
}

export interface ShareLoadProgress {
  /** Bytes received so far, over every file the link names. */
  loaded: number;
  /** Total bytes once every file's size is known, else undefined. */
  total: number | undefined;
  /** File names being fetched, for a label. */
  files: string[];
}

export interface ApplyShareOptions {
  onProgress?: (progress: ShareLoadProgress) => void;
  /**
   * Loaded when the link names no clip, or when none of them could be loaded (so the player is never
   * left blank). Default: nothing.
   */
  fallback?: ClipInputWithOrigin[] | null;
  /** Base URL that bundled clip paths resolve against (the app's directory). Default: the document's. */
  baseHref?: string;
  fetch?: typeof globalThis.fetch;
  signal?: AbortSignal;
  maxBytes?: number;
}

export interface ShareApplyResult {
  errors: ShareApplyError[];
  /** Figures loaded from the link (0 when it named none, or none loaded). */
  loaded: number;
  /** Whether `fallback` was loaded. */
  usedFallback: boolean;
  /** The state the link asked for (after dropping bad values). */
  state: ShareState;
}

/**
 * The muscle colour / selection API of the player (./features/muscles.ts), checked for at run time
 * so these functions also drive a player built without it. `sel` is the plotted (highlighted)
 * muscles: `name` for figure 0, `k:name` for figure k, as the element's `plot` attribute writes them.
 */
interface MuscleStateApi {
  muscleColor?: string;
  plot?: Array<{ figure: number; name: string }>;
}

function muscleApi(player: SinewPlayer): MuscleStateApi {
  return player;
}

function hasColor(player: SinewPlayer): boolean {
  return typeof muscleApi(player).muscleColor === 'string';
}

function hasSelection(player: SinewPlayer): boolean {
  return Array.isArray(muscleApi(player).plot);
}

function selectionIds(player: SinewPlayer): string[] {
  return (muscleApi(player).plot ?? []).map((p) => (p.figure === 0 ? p.name : `${p.figure}:${p.name}`));
}

function selectionFromIds(ids: readonly string[]): Array<{ figure: number; name: string }> {
  return ids.map((id) => {
    const m = /^(\d+):(.+)$/.exec(id);
    return m ? { figure: Number(m[1]), name: m[2] } : { figure: 0, name: id };
  });
}

/** The app's base directory: where `clips/...` of the bundled clips resolve. */
export function defaultBaseHref(): string {
  return new URL('./', document.baseURI).href;
}

function colorModesOf(): readonly string[] {
  return DEFAULT_COLOR_MODES; // the muscle feature's MUSCLE_COLOR_MODES: off, length, velocity
}

function parseOptions(player: SinewPlayer, baseHref: string) {
  return { baseHref, colorModes: colorModesOf(), viewModes: player.viewModes.map((m) => m.id) };
}

function fileNameOf(url: string): string {
  try {
    const path = new URL(url).pathname;
    return decodeURIComponent(path.slice(path.lastIndexOf('/') + 1)) || url;
  } catch {
    return url;
  }
}

function sourceLabel(source: ClipSource): string {
  return source.kind === 'packed'
    ? 'the clip in the link'
    : source.kind === 'bundled'
      ? source.name
      : fileNameOf(source.amc);
}

interface PreparedInput {
  input: ClipInputWithOrigin;
  /** Names the player's error detail may carry for this clip. */
  files: string[];
}

/**
 * A `fetch` that asks the network once per URL however many clips name it (one ASF shared by many
 * AMCs): `uses` says how many requests each URL will get; the first ones receive clones of the one
 * response, the last the response itself (so nothing keeps an unread copy). The request follows the
 * link's own signal, not one pair's, so one clip failing does not cancel a file another clip shares.
 */
function fetchOncePerUrl(
  fetchFn: typeof globalThis.fetch,
  uses: Map<string, number>,
  signal: AbortSignal | undefined,
): typeof globalThis.fetch {
  const responses = new Map<string, Promise<Response>>();
  return (input, init) => {
    const url = input instanceof Request ? input.url : String(input);
    const left = uses.get(url) ?? 0;
    if (left <= 1 && !responses.has(url)) return fetchFn(input, init); // named once
    let response = responses.get(url);
    if (!response) {
      response = fetchFn(input, { ...init, signal });
      responses.set(url, response);
    }
    uses.set(url, left - 1);
    return left > 1 ? response.then((r) => r.clone()) : response;
  };
}

/** How many times each URL is named by the hosted sources (as ASF or AMC). */
function urlUses(hosted: ReadonlyArray<HostedSource | BundledSource>): Map<string, number> {
  const uses = new Map<string, number>();
  for (const s of hosted) for (const url of [s.asf, s.amc]) uses.set(url, (uses.get(url) ?? 0) + 1);
  return uses;
}

/** Fetch (with progress) or unpack every source; failures become errors, in link order. */
async function prepareSources(
  sources: ClipSource[],
  options: ApplyShareOptions,
  errors: ShareApplyError[],
): Promise<PreparedInput[]> {
  const hosted = sources.filter((s): s is HostedSource | BundledSource => s.kind !== 'packed');
  const progress = new Map<ClipSource, PairProgress>();
  const files = hosted.flatMap((s) => [fileNameOf(s.asf), fileNameOf(s.amc)]);
  const report = (): void => {
    if (!options.onProgress) return;
    let loaded = 0;
    let total: number | undefined = 0;
    for (const s of hosted) {
      const p = progress.get(s);
      loaded += p?.loaded ?? 0;
      total = p?.total === undefined || total === undefined ? undefined : total + p.total;
    }
    options.onProgress({ loaded, total, files });
  };
  if (hosted.length > 0) report();
  const fetchOnce = fetchOncePerUrl(
    options.fetch ?? globalThis.fetch.bind(globalThis),
    urlUses(hosted),
    options.signal,
  );
  const prepared = await Promise.all(
    sources.map(async (source): Promise<PreparedInput | null> => {
      if (source.kind === 'packed') {
        try {
          const clip = await unpackClip(source.data);
          return {
            input: {
              asf: { name: clip.asf.fileName, text: clip.asfText },
              // The decoded frames as they are (no AMC text printed and parsed again).
              amc: { name: clip.amc.fileName, motion: clip.amc },
              origin: { kind: 'data', data: source.data },
            },
            files: [clip.asf.fileName, clip.amc.fileName],
          };
        } catch (e) {
          const message = isPackError(e)
            ? e.message
            : `shared link: the clip could not be read (${e instanceof Error ? e.message : String(e)})`;
          errors.push({
            type: 'data',
            code: isPackError(e) ? e.code : 'corrupt',
            file: '',
            line: 0,
            message,
            reported: false,
          });
          return null;
        }
      }
      try {
        const pair = await fetchClipPair(source, {
          fetch: fetchOnce,
          signal: options.signal,
          maxBytes: options.maxBytes,
          onProgress: (p) => {
            progress.set(source, p);
            report();
          },
        });
        const asfName = fileNameOf(pair.asf.url);
        const amcName = fileNameOf(pair.amc.url);
        return {
          input: {
            asf: { name: asfName, text: pair.asf.text },
            amc: { name: amcName, text: pair.amc.text },
            origin: { kind: 'url', asf: source.asf, amc: source.amc },
          },
          files: [asfName, amcName],
        };
      } catch (e) {
        if (isClipFetchError(e)) {
          errors.push({
            type: 'fetch',
            code: e.kind,
            file: fileNameOf(e.url),
            line: 0,
            message: e.message,
            reported: false,
          });
        } else {
          errors.push({
            type: 'fetch',
            code: 'network',
            file: sourceLabel(source),
            line: 0,
            message: String(e),
            reported: false,
          });
        }
        return null;
      }
    }),
  );
  return prepared.filter((p): p is PreparedInput => p !== null);
}

/**
 * Load into the player what `href` names (hosted pairs, bundled clips, self-contained clips), then
 * show the state its fragment describes. Never throws: every problem is in `errors`. Clips that fail
 * are left out and the others still load; when none loads, `fallback` is loaded instead.
 */
export async function applyShareUrl(
  player: SinewPlayer,
  href: string,
  options: ApplyShareOptions = {},
): Promise<ShareApplyResult> {
  const baseHref = options.baseHref ?? defaultBaseHref();
  const parsed = parseShareUrl(href, parseOptions(player, baseHref));
  const errors = linkErrors(parsed.errors);
  let pending = parsed.sources.length > 0 ? await prepareSources(parsed.sources, options, errors) : [];
  // Cancelled (the user loaded files of their own meanwhile): load nothing, neither clips nor fallback.
  if (options.signal?.aborted) return { errors: [], loaded: 0, usedFallback: false, state: parsed.state };
  let loaded = 0;
  // One load for all (so a couple is framed together); a clip the player refuses is dropped and the
  // rest tried again. The player reports each refusal with its own `error` event.
  while (pending.length > 0) {
    try {
      await player.load(
        pending.map((p) => p.input),
        { add: false },
      );
      loaded = pending.length;
      break;
    } catch (e) {
      if (e instanceof DOMException && e.name === 'AbortError')
        return { errors, loaded: 0, usedFallback: false, state: parsed.state }; // a newer load won
      const detail = toErrorDetail(e);
      errors.push({
        type: detail.type,
        code: detail.code,
        file: detail.file,
        line: detail.line,
        message: detail.message,
        reported: true,
      });
      const bad = pending.filter((p) => p.files.includes(detail.file));
      pending = bad.length > 0 ? pending.filter((p) => !bad.includes(p)) : [];
    }
  }
  let usedFallback = false;
  if (loaded === 0 && options.fallback && options.fallback.length > 0 && !options.signal?.aborted) {
    try {
      await player.load(options.fallback, { add: false });
      usedFallback = true;
    } catch {
      // Reported by the player's error event; nothing else to fall back to.
    }
  }
  if (loaded > 0 || usedFallback) await applyShareState(player, parsed.state, errors);
  return { errors, loaded, usedFallback, state: parsed.state };
}

/** Resolves after the player drew its next frame (or soon, in a tab that draws no frames). */
function nextFrame(): Promise<void> {
  return new Promise((resolve) => {
    const timer = setTimeout(resolve, 100);
    requestAnimationFrame(() => {
      clearTimeout(timer);
      resolve();
    });
  });
}

/** A problem of the link itself (a bad fragment value, a view this player lacks) as a share load reports it. */
function linkError(code: string, message: string): ShareApplyError {
  return { type: 'link', code, file: '', line: 0, message, reported: false };
}

/** A link's own problems (bad fragment values) as the errors a share load reports. */
function linkErrors(problems: ReadonlyArray<{ key: string; message: string }>): ShareApplyError[] {
  return problems.map((e) => linkError(e.key, e.message));
}

/**
 * Show `state` on the player: time (paused there), speed, view, loop range, colour, selection, and
 * last the camera (presets depend on the pose shown). Absent keys leave the player as it is.
 * Problems (a view or colour this player lacks) are appended to `errors`.
 */
export async function applyShareState(
  player: SinewPlayer,
  state: ShareState,
  errors: ShareApplyError[] = [],
): Promise<ShareApplyError[]> {
  const problem = (code: string, message: string) => errors.push(linkError(code, message));
  if (state.speed !== undefined) player.playbackRate = state.speed;
  if (state.view !== undefined) {
    if (player.viewModes.some((m) => m.id === state.view)) player.viewMode = state.view;
    else
      problem(
        'view',
        `view: this player has no "${state.view}" view; it has ${player.viewModes.map((m) => m.id).join(', ')}`,
      );
  }
  if (state.loop !== undefined) player.loopRange = [state.loop.from, state.loop.to];
  if (state.color !== undefined) {
    if (hasColor(player)) muscleApi(player).muscleColor = state.color;
    else problem('color', 'color: this player has no muscle colouring, so the colour mode was not applied');
  }
  if (state.sel !== undefined) {
    if (hasSelection(player)) muscleApi(player).plot = selectionFromIds(state.sel);
    else problem('sel', 'sel: this player cannot select muscles, so the selection was not applied');
  }
  if (state.shape !== undefined) player.bodyShape = state.shape;
  if (state.t !== undefined) {
    player.pause();
    player.seek(state.t);
  }
  if (state.cam !== undefined) {
    // Presets frame the figure as posed: let the player pose the new time first.
    if (state.t !== undefined && state.cam.kind === 'preset') await nextFrame();
    if (state.cam.kind === 'preset') player.setCameraPreset(state.cam.preset, { instant: true });
    else {
      const { azimuthDeg, elevationDeg, distance, target } = state.cam;
      player.cameraOrbit = { azimuthDeg, elevationDeg, distance, target: [target[0], target[1], target[2]] };
    }
  }
  return errors;
}

/** Seconds kept in the address: the fragment rounds to milliseconds anyway. */
function roundTime(t: number): number {
  return Math.round(t * 1000) / 1000;
}

/**
 * The view state of the player as a link carries it. `t` is included when `withTime` is 'always',
 * or 'paused' and the player is paused.
 */
export function currentShareState(player: SinewPlayer, withTime: 'always' | 'paused' = 'paused'): ShareState {
  const state: ShareState = {};
  if (withTime === 'always' || player.paused) state.t = roundTime(player.currentTime);
  state.speed = player.playbackRate;
  state.view = player.viewMode;
  const preset = player.cameraPreset;
  const orbit: Orbit | null = preset ? null : player.cameraOrbit;
  if (preset) state.cam = { kind: 'preset', preset };
  else if (orbit)
    state.cam = {
      kind: 'orbit',
      azimuthDeg: orbit.azimuthDeg,
      elevationDeg: orbit.elevationDeg,
      distance: orbit.distance,
      target: [...orbit.target],
    };
  const range = player.loopRange;
  if (range) state.loop = { from: range[0], to: range[1] };
  if (hasColor(player)) state.color = muscleApi(player).muscleColor;
  if (hasSelection(player)) {
    const sel = selectionIds(player);
    if (sel.length > 0) state.sel = sel;
  }
  const shape = player.bodyShape;
  if (SHAPE_KEYS.some((k) => shape[k] !== NEUTRAL_SHAPE[k])) state.shape = shape;
  return state;
}

export interface CurrentSources {
  /** Hosted and bundled sources of the figures that have one, in figure order. */
  sources: Array<HostedSource | BundledSource>;
  /** Self-contained clips of the figures opened from one. */
  data: string[];
  /** True when every figure is in `sources` or `data`, i.e. a link reproduces all of them. */
  complete: boolean;
  /** Figures with nothing to link to (dropped or pasted), by index. */
  unlinked: number[];
}

function asLinkSource(origin: Extract<FigureOrigin, { kind: 'url' }>, baseHref: string): HostedSource | BundledSource {
  for (const [name, clip] of Object.entries(BUNDLED_CLIPS)) {
    const urls = bundledClipUrls(name, baseHref);
    if (urls && urls.asf === origin.asf && urls.amc === origin.amc)
      return { kind: 'bundled', name, asf: urls.asf, amc: urls.amc, title: clip.title };
  }
  return { kind: 'hosted', asf: origin.asf, amc: origin.amc };
}

/** Where the player's figures came from, as link sources. */
export function currentSources(player: SinewPlayer, baseHref = defaultBaseHref()): CurrentSources {
  const out: CurrentSources = { sources: [], data: [], complete: true, unlinked: [] };
  player.figures.forEach((_, i) => {
    const origin = player.clipData(i)?.origin ?? null;
    if (!origin) {
      out.complete = false;
      out.unlinked.push(i);
    } else if (origin.kind === 'data') out.data.push(origin.data);
    else out.sources.push(asLinkSource(origin, baseHref));
  });
  return out;
}

/** Query parameters of `href` that are not about clips (kept when the address is rewritten). */
function otherParams(href: string): string {
  let params: URLSearchParams;
  try {
    params = new URL(href).searchParams;
  } catch {
    return '';
  }
  for (const key of ['asf', 'amc', 'clip']) params.delete(key);
  return params.toString();
}

/** formatShareUrl, keeping the page's other query parameters (after the clips). */
function addressFor(href: string, sources: Array<HostedSource | BundledSource>, state: ShareState): string {
  const url = formatShareUrl(href, sources, state);
  const extra = otherParams(href);
  if (!extra) return url;
  const hashAt = url.indexOf('#');
  const [head, tail] = hashAt < 0 ? [url, ''] : [url.slice(0, hashAt), url.slice(hashAt)];
  return `${head}${head.includes('?') ? '&' : '?'}${extra}${tail}`;
}

/**
 * The link to what the player shows now. `complete` is false when some figure was dropped in
 * (nothing hosted): the link leaves it out, and a self-contained link (./link.ts) is needed.
 */
export function currentShareUrl(
  player: SinewPlayer,
  pageHref: string,
  options: { baseHref?: string; withTime?: 'always' | 'paused' } = {},
): { url: string; complete: boolean; unlinked: number[] } {
  const { sources, data, complete, unlinked } = currentSources(player, options.baseHref);
  const state = currentShareState(player, options.withTime ?? 'always');
  return {
    url: addressFor(pageHref, sources, { ...state, data: data.length > 0 ? data : undefined }),
    complete,
    unlinked,
  };
}

export interface BindShareOptions {
  /** Longest time the address lags behind the view, ms. Default 250. */
  delayMs?: number;
  baseHref?: string;
  /** Where `hashchange` is listened for. Default: window. */
  hashTarget?: EventTarget;
  /** After a user-edited fragment was applied (errors to show, if any). */
  onHashApplied?: (result: ShareApplyResult) => void;
  /** Passed on when an edited fragment names other self-contained clips (they are loaded). */
  onProgress?: (progress: ShareLoadProgress) => void;
}

const STATE_EVENTS = [
  'play',
  'pause',
  'ratechange',
  'viewmodechange',
  'camerachange',
  'looprangechange',
  'load',
  'musclecolorchange',
  'muscleplotchange',
  'bodyshapechange',
] as const;

/**
 * Keep the address in step with the player: after a change of time (while paused), play/pause,
 * speed, view, camera, loop range, colour, selection or the clips loaded, the address is rewritten
 * with history.replaceState (query = the clips' sources, fragment = the state). A user edit of the
 * fragment (`hashchange`) is applied to the player. Returns a function that stops all of it.
 */
export function bindShareState(
  player: SinewPlayer,
  history: HistoryLike,
  location: LocationLike,
  options: BindShareOptions = {},
): () => void {
  const baseHref = options.baseHref ?? defaultBaseHref();
  const sync = new ShareStateSync(history, location, {
    delayMs: options.delayMs ?? 250,
    formatUrl: (href, state) => {
      const { sources, data } = currentSources(player, baseHref);
      return addressFor(href, sources, { ...state, data: data.length > 0 ? data : undefined });
    },
  });
  const changed = (): void => sync.update(currentShareState(player, 'paused'));
  // Per frame while playing: only a cheap check (the address holds no time while playing).
  const onTime = (): void => {
    if (player.paused) changed();
  };
  let applying: Promise<unknown> = Promise.resolve();
  const onHash = (): void => {
    applying = applying.then(async () => {
      const href = location.href;
      const parsed = parseShareUrl(href, parseOptions(player, baseHref));
      const have = currentSources(player, baseHref).data;
      const want = parsed.state.data ?? [];
      const sameClips = want.length === have.length && want.every((d, i) => d === have[i]);
      let result: ShareApplyResult;
      if (sameClips) {
        const errors = linkErrors(parsed.errors);
        await applyShareState(player, parsed.state, errors);
        result = { errors, loaded: 0, usedFallback: false, state: parsed.state };
      } else {
        result = await applyShareUrl(player, href, { baseHref, onProgress: options.onProgress });
      }
      options.onHashApplied?.(result);
    });
  };
  for (const type of STATE_EVENTS) player.addEventListener(type, changed);
  player.addEventListener('timeupdate', onTime);
  const hashTarget = options.hashTarget ?? window;
  hashTarget.addEventListener('hashchange', onHash);
  return () => {
    for (const type of STATE_EVENTS) player.removeEventListener(type, changed);
    player.removeEventListener('timeupdate', onTime);
    hashTarget.removeEventListener('hashchange', onHash);
    sync.dispose();
  };
}
