// <sinew-player>: a self-contained motion-capture player (shadow DOM, its own styles, a lazily
// created WebGL renderer). Built from feature mixins, each owning its attributes, properties and
// events (see ./features/*.ts and README "Embedding"):
//
//   loading   load({asf, amc} | [...], {add}), figures, removeFigure(i), clear(), busy;
//             attributes asf, amc, frame-rate; events load, error, progress
//   playback  play(), pause(), togglePlay(), seek(s), stepFrame(n), currentTime, duration,
//             frameCount, frameRate, currentFrame, paused, playbackRate (= speed), loop;
//             attributes autoplay, loop, speed; events play, pause, timeupdate, ended,
//             ratechange, loopchange
//   view      viewMode (= view), viewModes; attribute view (alias view-mode); events
//             viewmodechange, viewmodeschange
//   camera    cameraPreset, setCameraPreset(p), rotateView(az, el), cameraOrbit, camera;
//             attribute camera (preset or orbit:..., alias camera-preset); event camerachange
//   controls  attribute controls (transport bar and toolbars inside the element)
//   keyboard  handleKey(event) (and the element's own keydown when focused)
//   capture   renderFrameAt(s, w, h, rgba), capturePixels(), projectJoint(figure, bone)
//   record    record({from, to, fps, width, height, format, view, camera, signal}) -> Promise<Blob>,
//             recording; event progress; attribute recording (while it runs) — ./record-feature.ts
//   picking   hovered, selected, pickAt(x, y), select(d), boneChannels(figure, bone); attribute
//             picking="off"; events hover, select (detail {kind, name, label, figure, ...})
//   muscles   muscleColor, muscles, plot, addPlotMuscle/removePlotMuscle/clearPlot, muscleClientMode,
//             muscleElements(f), muscleTrack(f), muscleState(name, f); attributes color, muscles, plot;
//             events muscleselect, muscleplotchange, musclecolorchange, musclefilterchange,
//             muscletrack, musclelayer — ./features/muscles.ts
//   notice    notices; event notice (detail {message, code, figure, file, reason}), e.g. a non-CMU
//             skeleton drawn as sticks in the 'skeleton' view
//   anatomy   a load() in a view with the anatomical bones fetches their asset alongside the clips
//             — ./features/anatomy-prefetch.ts
//   body shape bodyShape; attributes body-gender, body-muscle, body-weight; event bodyshapechange
//             (the skin's MakeHuman macro values) — ./features/body-shape.ts
//   loop range loopRange ([from, to] seconds or null: A-B repeat); event looprangechange
//   clip data clipData(i) ({asfText, asf, amc, origin}), jointPositions(i, s) — for share links
//   widget    attributes start, end (the range played), time (first position), alt, poster,
//             loading="lazy|eager" (nothing heavy before it is near the viewport); off-screen
//             pause; toBlob(); an error message over the view; the `plot` drawn below the view
//             — ./features/widget-*.ts
//             The whole surface is data in docs/player-api.json (rendered into the README).

import '../render/index.ts'; // registers the built-in view modes

import { compose } from './compose.ts';
import { AnatomyPrefetchFeature } from './features/anatomy-prefetch.ts';
import { BodyShapeFeature } from './features/body-shape.ts';
import { CameraFeature } from './features/camera.ts';
import { CaptureFeature } from './features/capture.ts';
import { ClipDataFeature } from './features/clip-data.ts';
import { ControlsFeature } from './features/controls.ts';
import { KeyboardFeature } from './features/keyboard.ts';
import { LoadingFeature } from './features/loading.ts';
import { LoopRangeFeature } from './features/loop-range.ts';
import { MusclesFeature } from './features/muscles.ts';
import { NoticeFeature } from './features/notice.ts';
import { PickingFeature } from './features/picking.ts';
import { PlaybackFeature } from './features/playback.ts';
import { ViewFeature } from './features/view.ts';
import { WidgetAttributesFeature } from './features/widget-attributes.ts';
import { WidgetFaceFeature } from './features/widget-face.ts';
import { LazyFeature } from './features/widget-lazy.ts';
import { WidgetPlotFeature } from './features/widget-plot.ts';
import { SinewPlayerBase } from './player-base.ts';
import type { SinewPlayerEventMap } from './player-events.generated.ts';
import { RecordFeature } from './record-feature.ts';

// The features, bottom of the class first: each one's methods run around (call super into) those listed
// before it. Why this order:
// - A feature comes after every feature it reads (its `Needs` type; compose() rejects a feature listed
//   before one it needs): controls, keyboard, capture, record, the widget ones on playback, view,
//   camera and loading; anatomy prefetch on loading and view; the plot on muscles.
// - body shape before view: view's figureViewCreated builds the layers after body shape has set the
//   skin's shape, so a skin is fitted once, in the right shape.
// - picking after playback: its tick looks under the pointer once playback has posed the figures.
// - loop range after playback: its tick keeps the time in range before playback poses the figures (no
//   frame outside the range is drawn) and its play() starts from `from`.
// - clip data after anatomy prefetch after loading: the prefetch starts the bones' fetch before the
//   clips are parsed; clip data records where each clip came from around the whole load.
// - widget attributes after loop range and playback: once playback has seeked to 0 and autoplayed and
//   the loop range forgot the old clip's range, it applies start, end and time to the new clips.
// - lazy after widget attributes: it wraps the whole clipsLoaded (autoplay included) and play(), so an
//   off-screen player does not start.
// - widget face and plot last: presentation only; the face's tick runs in the frame that first draws
//   a clip, so the poster goes in that same paint.
export class SinewPlayer extends compose(
  SinewPlayerBase,
  LoadingFeature,
  PlaybackFeature,
  BodyShapeFeature,
  ViewFeature,
  CameraFeature,
  ControlsFeature,
  KeyboardFeature,
  CaptureFeature,
  PickingFeature,
  MusclesFeature,
  AnatomyPrefetchFeature,
  NoticeFeature,
  RecordFeature,
  LoopRangeFeature,
  ClipDataFeature,
  WidgetAttributesFeature,
  LazyFeature,
  WidgetFaceFeature,
  WidgetPlotFeature,
) {
  // Listeners get the event each type really is (SinewPlayerEventMap, generated from
  // docs/player-api.json), e.g. `addEventListener('load', (e) => e.detail.figures)` without a cast.
  override addEventListener<K extends keyof SinewPlayerEventMap>(
    type: K,
    listener: (this: SinewPlayer, event: SinewPlayerEventMap[K]) => unknown,
    options?: boolean | AddEventListenerOptions,
  ): void;
  override addEventListener(
    type: string,
    listener: EventListenerOrEventListenerObject,
    options?: boolean | AddEventListenerOptions,
  ): void;
  override addEventListener(
    type: string,
    listener: EventListenerOrEventListenerObject,
    options?: boolean | AddEventListenerOptions,
  ): void {
    super.addEventListener(type, listener, options);
  }

  override removeEventListener<K extends keyof SinewPlayerEventMap>(
    type: K,
    listener: (this: SinewPlayer, event: SinewPlayerEventMap[K]) => unknown,
    options?: boolean | EventListenerOptions,
  ): void;
  override removeEventListener(
    type: string,
    listener: EventListenerOrEventListenerObject,
    options?: boolean | EventListenerOptions,
  ): void;
  override removeEventListener(
    type: string,
    listener: EventListenerOrEventListenerObject,
    options?: boolean | EventListenerOptions,
  ): void {
    super.removeEventListener(type, listener, options);
  }
}

export const TAG_NAME = 'sinew-player';

if (!customElements.get(TAG_NAME)) customElements.define(TAG_NAME, SinewPlayer);

declare global {
  interface HTMLElementTagNameMap {
    'sinew-player': SinewPlayer;
  }
}

export type { ClipInput, SinewErrorDetail, SourceInput } from './clip.ts';
export type { CapturedPixels } from './features/capture.ts';
export type { ClipInputWithOrigin, FigureClipData, FigureOrigin } from './features/clip-data.ts';
export type { LoadEventDetail, LoadOptions } from './features/loading.ts';
export type { LoopRange } from './features/loop-range.ts';
export type { MuscleElementEntry, MuscleStateNow, MuscleTrackDetail, PlottedMuscle } from './features/muscles.ts';
export type { PlayerNoticeDetail } from './features/notice.ts';
export type { BoneChannels, LayerPick, PickableLayer, PickDetail } from './features/picking.ts';
export type { FigureInfo } from './figures.ts';
export type { SinewPlayerEventMap, SinewPlayerEvents } from './player-events.generated.ts';
export type { PlayerRecordOptions, RecordProgressDetail } from './record-feature.ts';
