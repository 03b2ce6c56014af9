// Rooms and their state: code, token, the teacher's socket, the viewers, whether the sensor is
// live, the viewpoint and the replay in force. The codes and tokens persist in a small state file
// (mode 0600), so a restarted server knows its rooms at once; the teacher's page can also take a
// room back with its code and token when the file is gone.
import { readFileSync, renameSync, writeFileSync } from 'node:fs';
import type { WebSocket } from 'ws';
import { isToken, normaliseJoinCode, type RoomReplay, type RoomServerMessage, type RoomViewPreset } from '../../src/gyro/index.ts';
import { newJoinCode, newToken } from './JoinCodes.ts';
import { FrameSplitter, ViewerSocket } from './Relay.ts';

/** A room whose source has sent nothing for this long shows "sensor disconnected", ms. */
export const SENSOR_SILENT_MS = 2000;
/** Rooms on one server. */
export const MAX_ROOMS = 32;
/** Viewers in one room. */
export const MAX_VIEWERS = 300;
/** Relay times kept per room (a ring), for the bench's figures. */
const RELAY_TIMES = 4096;
const STATE_VERSION = 1;

export class Room {
  teacher: WebSocket | null = null;
  readonly viewers = new Set<ViewerSocket>();
  sensor = false;
  lastDataAt_ms = 0;
  view: RoomViewPreset | null = null;
  replay: (RoomReplay & { startedAt_ms: number }) | null = null;
  /** Frames relayed, and messages dropped over all viewers. */
  relayed = 0;
  private readonly splitter = new FrameSplitter();
  /** The server's own time to hand one published chunk to every viewer, µs: the last RELAY_TIMES. */
  readonly relayTimes_us = new Float64Array(RELAY_TIMES);
  private relayCount = 0;

  constructor(
    readonly code: string,
    readonly token: string,
    readonly createdAt_ms: number,
    /** The server's own source (--sim, --serial) feeds it; a teacher's page may not publish. */
    readonly serverSource: boolean,
  ) {}

  /** Relays a chunk of protocol bytes to every viewer, whole frames only. */
  publish(bytes: Uint8Array, now_ms = Date.now()): void {
    const frames = this.splitter.push(bytes);
    if (!frames) return;
    this.lastDataAt_ms = now_ms;
    if (!this.sensor) this.setSensor(true);
    this.relayed++;
    const t0 = process.hrtime.bigint();
    for (const v of this.viewers) v.sendFrames(frames);
    this.relayTimes_us[this.relayCount++ % RELAY_TIMES] = Number(process.hrtime.bigint() - t0) / 1000;
  }

  /** p50 and p95 of the relay times kept, µs; and how many there are. */
  relayQuantiles(): { p50_us: number; p95_us: number; n: number } {
    const n = Math.min(this.relayCount, RELAY_TIMES);
    const sorted = this.relayTimes_us.slice(0, n).sort();
    return { p50_us: sorted[Math.floor(0.5 * n)] ?? Number.NaN, p95_us: sorted[Math.floor(0.95 * n)] ?? Number.NaN, n };
  }

  setSensor(on: boolean): void {
    if (on === this.sensor) return;
    this.sensor = on;
    this.broadcast({ type: 'sensor', connected: on });
  }

  /** Checks the source is still sending (call it every few hundred ms). */
  watch(now_ms = Date.now()): void {
    if (this.sensor && now_ms - this.lastDataAt_ms > SENSOR_SILENT_MS) this.setSensor(false);
  }

  broadcast(m: RoomServerMessage): void {
    const text = JSON.stringify(m);
    for (const v of this.viewers) v.sendText(text);
  }

  /** The replay as it stands now (time moved on since it started). */
  replayNow(now_ms = Date.now()): RoomReplay | null {
    return this.replay ? { fragment: this.replay.fragment, at_s: this.replay.at_s + (now_ms - this.replay.startedAt_ms) / 1000 } : null;
  }

  /** Frames dropped for viewers that have left. */
  droppedGone = 0;

  /** Messages of frames dropped for slow viewers, all of them so far. */
  get droppedTotal(): number {
    let n = this.droppedGone;
    for (const v of this.viewers) n += v.dropped;
    return n;
  }
}

interface StateFile {
  version: number;
  rooms: { code: string; token: string; createdAt_ms: number; serverSource: boolean }[];
}

export class RoomRegistry {
  private readonly rooms = new Map<string, Room>();

  /** `statePath` null: nothing persists. */
  constructor(private readonly statePath: string | null, private readonly log: (m: string) => void = () => undefined) {
    if (statePath) this.load(statePath);
  }

  get(code: string): Room | undefined {
    return this.rooms.get(code);
  }

  get size(): number {
    return this.rooms.size;
  }

  all(): IterableIterator<Room> {
    return this.rooms.values();
  }

  /** A new room, or one with the given code and token (a room taken back after a restart); null when full. */
  create(options: { code?: string; token?: string; serverSource?: boolean } = {}): Room | null {
    if (this.rooms.size >= MAX_ROOMS) this.evictIdle();
    if (this.rooms.size >= MAX_ROOMS) return null;
    const code = options.code ?? newJoinCode((c) => this.rooms.has(c));
    if (this.rooms.has(code)) return null;
    const room = new Room(code, options.token ?? newToken(), Date.now(), options.serverSource ?? false);
    this.rooms.set(code, room);
    this.save();
    return room;
  }

  remove(code: string): void {
    if (this.rooms.delete(code)) this.save();
  }

  /** Makes space: forgets the oldest room nobody is in (no teacher, no viewers). */
  private evictIdle(): void {
    let oldest: Room | null = null;
    for (const r of this.rooms.values()) {
      if (r.serverSource || r.teacher || r.viewers.size > 0) continue;
      if (!oldest || r.createdAt_ms < oldest.createdAt_ms) oldest = r;
    }
    if (oldest) {
      this.log(`forgot idle room ${oldest.code} to make space`);
      this.rooms.delete(oldest.code);
    }
  }

  /** The room the server's own source feeds, from the state file when it has one. */
  serverRoom(): Room | null {
    for (const r of this.rooms.values()) if (r.serverSource) return r;
    return this.create({ serverSource: true });
  }

  private load(path: string): void {
    let state: StateFile;
    try {
      state = JSON.parse(readFileSync(path, 'utf8')) as StateFile;
    } catch {
      return; // none yet, or unreadable: start empty
    }
    if (state?.version !== STATE_VERSION || !Array.isArray(state.rooms)) return;
    for (const r of state.rooms.slice(0, MAX_ROOMS)) {
      const code = typeof r?.code === 'string' ? normaliseJoinCode(r.code) : null;
      if (!code || !isToken(r.token) || !Number.isFinite(r.createdAt_ms)) continue;
      this.rooms.set(code, new Room(code, r.token, r.createdAt_ms, r.serverSource === true));
    }
    if (this.rooms.size > 0) this.log(`rooms from ${path}: ${[...this.rooms.keys()].join(', ')}`);
  }

  private save(): void {
    if (!this.statePath) return;
    const state: StateFile = {
      version: STATE_VERSION,
      rooms: [...this.rooms.values()].map((r) => ({ code: r.code, token: r.token, createdAt_ms: r.createdAt_ms, serverSource: r.serverSource })),
    };
    try {
      const tmp = `${this.statePath}.tmp`;
      writeFileSync(tmp, JSON.stringify(state), { mode: 0o600 });
      renameSync(tmp, this.statePath);
    } catch (err) {
      this.log(`cannot write ${this.statePath}: ${(err as Error).message} (rooms will not survive a restart)`);
    }
  }
}
