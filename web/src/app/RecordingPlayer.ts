// Replays a recording (a file of protocol bytes) at its device timestamps, in real time: each
// animation frame decodes just enough of the file to reach the playback clock.
import type { Frame, FrameStream } from '../gyro/index.ts';
import type { SampleLike } from './SampleLike.ts';

/** Largest recording accepted: 4.4 kB/s at 100 Hz makes this more than 15 hours. */
export const RECORDING_MAX_BYTES = 256 * 1024 * 1024;
/** A pause in device time longer than this is skipped rather than waited out. */
export const REPLAY_MAX_GAP_S = 2;
/** Wall time one animation frame may advance the clock by: a hidden tab (no frames) pauses the replay. */
const MAX_STEP_S = 1;
/** One segment at most: an encoded frame (65 bytes) plus its delimiter. */
const SEGMENT_MAX = 66;
/** Bound on the segments decoded in one animation frame, so garbage cannot stall the page. */
const SEGMENTS_PER_TICK = 4096;

export interface RecordingEvents {
  /** A frame that is not a sample (info, event), as soon as it is decoded. Reused: copy what you keep. */
  onFrame(frame: Frame): void;
  /** A sample, when the playback clock reaches its device time. Reused: copy what you keep. */
  onSample(sample: SampleLike): void;
  /** The whole file was played. */
  onEnd(): void;
}

/** A decoded sample held back until its time comes (the stream's frame object is reused). */
class HeldSample implements SampleLike {
  t = 0;
  status = 0;
  readonly e123 = new Float64Array(9);
  readonly gyro = new Float64Array(3);
  copyFrom(f: SampleLike): void {
    this.t = f.t;
    this.status = f.status;
    for (let i = 0; i < 9; i++) this.e123[i] = f.e123[i];
    for (let i = 0; i < 3; i++) this.gyro[i] = f.gyro[i];
  }
}

// One scratch buffer and a view of it for every length, so that pushing a segment allocates nothing.
const _segment = new Uint8Array(SEGMENT_MAX);
const _segmentViews = Array.from({ length: SEGMENT_MAX + 1 }, (_, n) => _segment.subarray(0, n));

export class RecordingPlayer {
  private readonly stream: FrameStream;
  private readonly events: RecordingEvents;
  private readonly held = new HeldSample();
  private bytes: Uint8Array = new Uint8Array(0);
  private pos = 0;
  private holding = false;
  private anchored = false;
  /** Playback clock in device seconds. */
  private clock_s = 0;
  private lastSample_s = 0;
  private lastNow_ms = 0;
  private frameId = 0;
  private playing = false;

  /** Decodes into `stream`, which the caller owns. */
  constructor(stream: FrameStream, events: RecordingEvents) {
    this.stream = stream;
    this.events = events;
  }

  /** True from connect() until the end of the file or disconnect(). */
  get isPlaying(): boolean {
    return this.playing;
  }

  /** Fraction of the file decoded so far, 0 … 1. */
  get progress(): number {
    return this.bytes.length === 0 ? 0 : this.pos / this.bytes.length;
  }

  /** Reads `file` and starts playing it. Rejects when it is too large, unreadable or aborted. */
  async connect(file: Blob, signal?: AbortSignal): Promise<void> {
    if (file.size > RECORDING_MAX_BYTES) {
      throw new Error(`The file is ${(file.size / 1048576).toFixed(0)} MB; recordings up to ${RECORDING_MAX_BYTES / 1048576} MB can be opened.`);
    }
    const buffer = await file.arrayBuffer();
    signal?.throwIfAborted();
    this.bytes = new Uint8Array(buffer);
    this.pos = 0;
    this.holding = false;
    this.anchored = false;
    this.playing = true;
    this.lastNow_ms = performance.now();
    this.frameId = requestAnimationFrame(this.tick);
  }

  /** Stops playing; what was shown stays shown. */
  disconnect(): void {
    this.playing = false;
    if (this.frameId !== 0) cancelAnimationFrame(this.frameId);
    this.frameId = 0;
  }

  /** Stops and lets go of the file's bytes. */
  dispose(): void {
    this.disconnect();
    this.bytes = new Uint8Array(0);
    this.pos = 0;
  }

  private readonly tick = (now_ms: number): void => {
    this.frameId = 0;
    if (!this.playing) return;
    this.clock_s += Math.min(Math.max(now_ms - this.lastNow_ms, 0) / 1000, MAX_STEP_S);
    this.lastNow_ms = now_ms;

    for (let budget = SEGMENTS_PER_TICK; budget > 0; budget--) {
      if (this.holding) {
        const t = this.held.t;
        if (!this.anchored || t < this.lastSample_s || t - this.clock_s > REPLAY_MAX_GAP_S) {
          // first sample, device restart (time went back) or a long pause: restart the clock here
          this.clock_s = t;
          this.anchored = true;
        }
        if (t > this.clock_s) break;
        this.holding = false;
        this.lastSample_s = t;
        this.events.onSample(this.held);
        continue;
      }
      if (this.pos >= this.bytes.length) {
        this.playing = false;
        this.events.onEnd();
        return;
      }
      this.pushSegment();
    }
    this.frameId = requestAnimationFrame(this.tick);
  };

  /** Pushes the bytes up to and including the next delimiter (at most SEGMENT_MAX), so at most one frame comes out. */
  private pushSegment(): void {
    const bytes = this.bytes;
    const limit = Math.min(bytes.length - this.pos, SEGMENT_MAX);
    let n = 0;
    while (n < limit) {
      const b = bytes[this.pos + n];
      _segment[n++] = b;
      if (b === 0) break;
    }
    this.pos += n;
    this.stream.push(_segmentViews[n], this.onDecoded);
  }

  private readonly onDecoded = (f: Frame): void => {
    if (f.type === 'sample' || f.type === 'compact') {
      this.held.copyFrom(f);
      this.holding = true;
    } else {
      this.events.onFrame(f);
    }
  };
}
