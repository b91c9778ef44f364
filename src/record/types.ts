// The recording contract. Everything here is plain data and interfaces: callers (the <sinew-player>
// element, the Record dialog, tests, the bench) depend on this file only, never on ffmpeg.wasm or
// WebCodecs, which stay behind the Recorder interface inside src/record/.

/** Output formats. `png` is a single-frame snapshot (the source's frame 0). */
export type RecordFormat = 'mp4' | 'webm' | 'mpg' | 'gif' | 'png';

/** Frame rates offered everywhere; MPEG-1 only accepts standard rates, and these four are standard. */
export const RECORD_FRAME_RATES = [24, 25, 30, 60] as const;
export type RecordFrameRate = (typeof RECORD_FRAME_RATES)[number];

/** Which encoder does the work. 'auto' = WebCodecs where it can encode the codec, else ffmpeg.wasm. */
export type RecordEncoder = 'auto' | 'ffmpeg' | 'webcodecs';

export interface RecordOptions {
  format: RecordFormat;
  /** Frames per second of the output; frame k of the source is presented at k / fps seconds. */
  fps: RecordFrameRate;
  /**
   * WebM video codec. VP9 is only available through WebCodecs (the VP9 encoder in the bundled ffmpeg.wasm
   * core crashes). Default: VP9 where WebCodecs can encode it, else VP8.
   */
  webmCodec?: 'vp8' | 'vp9';
  /** Default 'auto'. 'ffmpeg' forces the ffmpeg.wasm path (always available for every format). */
  encoder?: RecordEncoder;
}

/**
 * Pixels to record. The source renders frame k (clip time start + k / fps, exactly; never "the latest
 * frame") offscreen at width x height and writes RGBA, 8 bits per channel, top row first, row stride
 * width * 4, into `target` (length width * height * 4). `target` may be a view into a larger buffer:
 * write only into it, keep no reference to it after the call.
 */
export interface FrameSource {
  readonly width: number;
  readonly height: number;
  readonly frameCount: number;
  renderFrame(k: number, target: Uint8Array): Promise<void> | void;
}

export interface RecordProgress {
  phase: 'record';
  /** Frames encoded so far (monotonic; equals `total` at the end). */
  done: number;
  total: number;
  /** Frames rendered so far (runs ahead of `done` while the encoder works on earlier frames). */
  rendered: number;
  /** Overall speed so far: frames done per second of wall time. */
  fps: number;
  /** Estimated seconds left at the current speed (Infinity before the first frame). */
  etaSeconds: number;
}

export type RecordProgressListener = (p: RecordProgress) => void;

export interface Recorder {
  /**
   * Renders every frame of `source` and encodes it. Resolves with the whole file, or rejects with a
   * RecordError (code 'cancelled' when `signal` aborts); never resolves with a partial file.
   */
  record(
    options: RecordOptions,
    source: FrameSource,
    onProgress: RecordProgressListener,
    signal?: AbortSignal,
  ): Promise<Blob>;
}

export type RecordErrorCode =
  /** The AbortSignal fired. Not a failure: show nothing or "cancelled". */
  | 'cancelled'
  /** Options that no encoder can honour (odd size for a 4:2:0 codec, GIF at 60 fps, ...). */
  | 'bad-options'
  /** The requested codec is not available in this browser (e.g. VP9 without WebCodecs). */
  | 'unsupported'
  /** The encoder reported an error or produced an invalid file. */
  | 'encoder-failed'
  /** The encoder ran out of memory. */
  | 'out-of-memory'
  /** The encoder stopped responding (guard timer). */
  | 'timeout'
  /** FrameSource.renderFrame threw. */
  | 'source-failed'
  /** The ffmpeg.wasm core could not be loaded. */
  | 'load-failed'
  /** A recording is already running on this player. */
  | 'busy';

/** Every failure of Recorder.record is one of these; `message` can be shown to the user as is. */
export class RecordError extends Error {
  override readonly name = 'RecordError';
  constructor(
    readonly code: RecordErrorCode,
    message: string,
    options?: { cause?: unknown },
  ) {
    super(message, options);
  }
}

export function isRecordError(e: unknown): e is RecordError {
  return e instanceof RecordError;
}

/** MIME type of the Blob that Recorder.record resolves with. */
export const RECORD_MIME: Record<RecordFormat, string> = {
  mp4: 'video/mp4',
  webm: 'video/webm',
  mpg: 'video/mpeg',
  gif: 'image/gif',
  png: 'image/png',
};
