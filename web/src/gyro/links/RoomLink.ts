// A viewer's link to a classroom room (`npm run room`): joins by code, yields the room's protocol
// bytes as chunks, and passes on the teacher's commands. Once joined it stays "connected" to the
// page while it rejoins by itself after a Wi-Fi drop or a server restart (backoff capped at 1 s);
// it ends only when asked to, or when the room is gone for good.
import { LinkConnectError, type ByteLink, type LinkEvents } from './ByteLink.ts';
import {
  ROOM_MAX_TEXT_BYTES, parseServerMessage,
  type RoomReplay, type RoomServerMessage, type RoomViewPreset,
} from './roomProtocol.ts';
import {
  ROOM_PING_MS, ROOM_SILENT_PINGS, defaultRoomSocket, dropSocket, nextBackoff,
  type RoomSocketFactory, type RoomSocketLike,
} from './RoomSocket.ts';

/** What the viewer's screen shows about the room. */
export type RoomViewerState = 'connecting' | 'live' | 'no-sensor' | 'reconnecting';

/** A room that does not answer to its code while rejoining is retried this long before giving up, ms. */
const ROOM_GONE_MS = 120_000;
/**
 * Rejoining a room the server does not know (yet: the teacher's page re-creates it) waits 1 s,
 * then twice as long each time up to this, ms: under the server's limit of 10 wrong codes a minute.
 */
const NO_ROOM_RETRY_MAX_MS = 8000;
/** After the server says "rate-limited", wait this long, ms. */
const RATE_LIMIT_RETRY_MS = 10_000;
/** The first join must be answered within this time, ms. */
const JOIN_TIMEOUT_MS = 8000;

export interface RoomLinkOptions {
  /** The room server's ws:// or wss:// address (roomSocketUrl(location.href) on its own page). */
  url: string;
  /** The join code, normalised. */
  code: string;
  open?: RoomSocketFactory;
}

/** The room's side channel, besides the bytes. */
export interface RoomLinkEvents extends LinkEvents {
  onRoomState(state: RoomViewerState): void;
  onView(preset: RoomViewPreset): void;
  onMark(label: string): void;
  onReplay(replay: RoomReplay | null): void;
}

export class RoomLink implements ByteLink {
  readonly kind = 'room' as const;
  readonly url: string;
  readonly code: string;
  /** The last round trip to the server, ms (NaN before the first). */
  latency_ms = Number.NaN;
  /** Times the link rejoined after losing the server. */
  rejoins = 0;
  state: RoomViewerState = 'connecting';
  private readonly factory: RoomSocketFactory;
  private readonly events: RoomLinkEvents;
  private socket: RoomSocketLike | null = null;
  private joined = false;
  private open = false;
  private sensor = false;
  private backoff_ms = 0;
  private retryTimer: ReturnType<typeof setTimeout> | null = null;
  private pingTimer: ReturnType<typeof setInterval> | null = null;
  /** Pings sent since anything last came from the server. */
  private unanswered = 0;
  private lostAt_ms = 0;
  private noRoomDelay_ms = 0;

  constructor(options: RoomLinkOptions, events: RoomLinkEvents) {
    this.url = options.url;
    this.code = options.code;
    this.factory = options.open ?? defaultRoomSocket;
    this.events = events;
  }

  get connected(): boolean {
    return this.open;
  }

  /** Joins the room; rejects with a LinkConnectError when the code is refused or nothing answers. */
  connect(signal?: AbortSignal): Promise<void> {
    if (this.open || this.socket) return Promise.reject(new Error('[room] connect() while connected'));
    return new Promise<void>((resolve, reject) => {
      const timer = setTimeout(() => fail('open-failed', `The room server at ${this.url} did not answer.`), JOIN_TIMEOUT_MS);
      const fail = (kind: LinkConnectError['kind'], message: string): void => {
        clearTimeout(timer);
        this.stopTimers();
        if (this.socket) dropSocket(this.socket);
        this.socket = null;
        reject(new LinkConnectError(kind, message));
      };
      signal?.addEventListener('abort', () => fail('cancelled', 'Joining was cancelled.'), { once: true });
      this.dial({
        joined: () => {
          clearTimeout(timer);
          this.open = true;
          this.startPing();
          console.info(`[room] joined ${this.code} at ${this.url}`);
          resolve();
        },
        refused: (m) => fail('open-failed', m),
        closed: () => fail('open-failed', `Nothing answered at ${this.url}. Is the room server running (npm run room)?`),
      });
    });
  }

  async disconnect(): Promise<void> {
    if (!this.open) return;
    this.end('closed');
  }

  dispose(): void {
    this.end('closed');
  }

  /** One socket: join, then relay until it closes. */
  private dial(first?: { joined(): void; refused(message: string): void; closed(): void }): void {
    let socket: RoomSocketLike;
    try {
      socket = this.factory(this.url);
    } catch (err) {
      if (first) first.refused(`The browser refused to open ${this.url} (${(err as Error)?.message ?? err}).`);
      else this.retry(this.backoff_ms = nextBackoff(this.backoff_ms));
      return;
    }
    socket.binaryType = 'arraybuffer';
    this.socket = socket;
    this.joined = false;
    socket.onopen = () => socket.send(JSON.stringify({ type: 'join', code: this.code }));
    socket.onerror = () => undefined; // a close follows
    socket.onmessage = (ev) => {
      this.unanswered = 0;
      const data = ev.data;
      if (typeof data === 'string') {
        if (data.length > ROOM_MAX_TEXT_BYTES) return;
        const m = parseServerMessage(data);
        if (m) this.onMessage(m, first);
        return;
      }
      if (!this.joined || !this.open) return;
      const bytes = data instanceof ArrayBuffer ? new Uint8Array(data) : ArrayBuffer.isView(data) ? new Uint8Array(data.buffer, data.byteOffset, data.byteLength) : null;
      if (bytes && bytes.byteLength > 0) {
        if (!this.sensor) this.setSensor(true);
        this.events.onChunk(bytes);
      }
    };
    socket.onclose = () => {
      if (this.socket !== socket) return;
      this.socket = null;
      dropSocket(socket);
      if (first && !this.open) {
        first.closed();
        return;
      }
      this.lost();
    };
  }

  private onMessage(m: RoomServerMessage, first?: { joined(): void; refused(message: string): void }): void {
    switch (m.type) {
      case 'joined':
        this.joined = true;
        this.backoff_ms = 0;
        this.noRoomDelay_ms = 0;
        this.lostAt_ms = 0;
        if (this.open) {
          this.rejoins++;
          console.info(`[room] rejoined ${this.code}`);
        } else {
          first?.joined();
        }
        this.setSensor(m.sensor, true);
        if (m.view) this.events.onView(m.view);
        this.events.onReplay(m.replay);
        break;
      case 'error':
        if (!this.open) {
          first?.refused(m.error === 'no-room' ? `There is no room ${this.code} on this server (check the code).` : m.error === 'rate-limited' ? 'Too many tries: wait a minute, then try again.' : m.message);
          return;
        }
        // rejoining: a room the restarted server does not know yet, or a limit; try again later
        if (this.socket) dropSocket(this.socket);
        this.socket = null;
        if (m.error === 'no-room' && this.lostAt_ms !== 0 && Date.now() - this.lostAt_ms > ROOM_GONE_MS) {
          this.end('lost', 'the room has closed');
          return;
        }
        this.setState('reconnecting');
        this.noRoomDelay_ms = Math.min(NO_ROOM_RETRY_MAX_MS, this.noRoomDelay_ms === 0 ? 1000 : 2 * this.noRoomDelay_ms);
        this.retry(m.error === 'rate-limited' ? RATE_LIMIT_RETRY_MS : this.noRoomDelay_ms);
        break;
      case 'sensor':
        this.setSensor(m.connected);
        break;
      case 'view':
        this.events.onView(m.preset);
        break;
      case 'mark':
        this.events.onMark(m.label);
        break;
      case 'replay':
        this.events.onReplay(m.replay);
        break;
      case 'replay-stop':
        this.events.onReplay(null);
        break;
      case 'pong':
        this.latency_ms = Math.max(0, performance.now() - m.t);
        break;
      case 'closed':
        this.end('lost', 'the teacher closed the room');
        break;
      case 'viewers':
        break;
    }
  }

  /** The server went away: rejoin with backoff, the page's session running on. */
  private lost(): void {
    if (!this.open) return;
    if (this.lostAt_ms === 0) this.lostAt_ms = Date.now();
    this.joined = false;
    this.setState('reconnecting');
    this.retry(this.backoff_ms = nextBackoff(this.backoff_ms));
  }

  private retry(delay_ms: number): void {
    if (this.retryTimer) clearTimeout(this.retryTimer);
    this.retryTimer = setTimeout(() => {
      this.retryTimer = null;
      if (this.open && !this.socket) this.dial();
    }, delay_ms);
  }

  private startPing(): void {
    this.unanswered = 0;
    this.pingTimer = setInterval(() => {
      const s = this.socket;
      if (!s || s.readyState !== 1) return;
      if (this.unanswered >= ROOM_SILENT_PINGS) {
        // a dead Wi-Fi link: nothing, not even pongs; start over
        console.info('[room] the server went silent; rejoining');
        this.socket = null;
        dropSocket(s);
        this.lost();
        return;
      }
      this.unanswered++;
      s.send(JSON.stringify({ type: 'ping', t: performance.now() }));
    }, ROOM_PING_MS);
  }

  private setSensor(on: boolean, force = false): void {
    if (on === this.sensor && !force && this.state !== 'reconnecting' && this.state !== 'connecting') return;
    this.sensor = on;
    this.setState(on ? 'live' : 'no-sensor');
  }

  private setState(state: RoomViewerState): void {
    if (state === this.state) return;
    this.state = state;
    this.events.onRoomState(state);
  }

  private stopTimers(): void {
    if (this.retryTimer) clearTimeout(this.retryTimer);
    if (this.pingTimer) clearInterval(this.pingTimer);
    this.retryTimer = this.pingTimer = null;
  }

  private end(reason: 'closed' | 'lost', detail?: string): void {
    const wasOpen = this.open;
    this.open = false;
    this.stopTimers();
    if (this.socket) {
      const s = this.socket;
      this.socket = null;
      dropSocket(s);
    }
    if (wasOpen) this.events.onClose(reason, detail);
  }
}
