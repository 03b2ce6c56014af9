// A phone as a classroom room's source: it opens the room socket with the publish capability
// the teacher's QR code carried (`#publish=CODE.CAPABILITY`, never the teacher token) and sends
// its protocol bytes as the teacher's page would. A refusal (no room, a wrong or revoked
// capability, another phone already publishing: source-busy) ends it with the server's words;
// a dropped connection is redialled with backoff.
import {
  parseServerMessage, type RoomErrorCode,
} from '../roomProtocol.ts';
import {
  ROOM_PING_MS, defaultRoomSocket, dropSocket, nextBackoff, publishChunk,
  type RoomSocketFactory, type RoomSocketLike,
} from '../RoomSocket.ts';

export type PhonePublisherState = 'connecting' | 'publishing' | 'reconnecting' | 'ended';

export interface PhonePublisherEvents {
  /** `detail`: with 'ended', why (the server's message), unless stop() was called. */
  onState(state: PhonePublisherState, error?: RoomErrorCode, detail?: string): void;
  onViewers?(viewers: number): void;
}

const REFUSALS: readonly string[] = ['no-room', 'not-allowed', 'source-busy', 'revoked', 'rate-limited', 'full'];

export class PhonePublisher {
  readonly url: string;
  readonly code: string;
  state: PhonePublisherState = 'ended';
  /** Chunks not sent: the socket was down or backed up. */
  droppedChunks = 0;
  private readonly capability: string;
  private readonly factory: RoomSocketFactory;
  private readonly events: PhonePublisherEvents;
  private socket: RoomSocketLike | null = null;
  private authed = false;
  private backoff_ms = 0;
  private retryTimer: ReturnType<typeof setTimeout> | null = null;
  private pingTimer: ReturnType<typeof setInterval> | null = null;

  constructor(options: { url: string; code: string; capability: string; open?: RoomSocketFactory }, events: PhonePublisherEvents) {
    this.url = options.url;
    this.code = options.code;
    this.capability = options.capability;
    this.factory = options.open ?? defaultRoomSocket;
    this.events = events;
  }

  /** Opens the room socket and asks to publish. */
  start(): void {
    if (this.state !== 'ended') return;
    this.set('connecting');
    this.dial();
  }

  /** Sends a chunk of protocol bytes (the WebSocket copies it); dropped while not publishing or backed up. */
  publish(chunk: Uint8Array): void {
    const s = this.socket;
    if (s && this.authed && !publishChunk(s, chunk)) this.droppedChunks++;
  }

  /** The phone's sensors stopped: viewers see "sensor disconnected" at once. */
  sourceEnded(): void {
    const s = this.socket;
    if (s && this.authed && s.readyState === 1) s.send(JSON.stringify({ type: 'source-ended' }));
  }

  /** Stops publishing and closes the socket. */
  stop(): void {
    this.end();
    this.events.onState('ended');
  }

  dispose(): void {
    this.end();
  }

  private set(state: PhonePublisherState, error?: RoomErrorCode, detail?: string): void {
    this.state = state;
    this.events.onState(state, error, detail);
  }

  private end(): void {
    if (this.retryTimer) clearTimeout(this.retryTimer);
    if (this.pingTimer) clearInterval(this.pingTimer);
    this.retryTimer = null;
    this.pingTimer = null;
    const s = this.socket;
    this.socket = null;
    this.authed = false;
    if (s) dropSocket(s);
    this.state = 'ended';
  }

  private dial(): void {
    let socket: RoomSocketLike;
    try {
      socket = this.factory(this.url);
    } catch (err) {
      this.end();
      this.set('ended', undefined, `The browser refused to open ${this.url} (${(err as Error)?.message ?? err}).`);
      return;
    }
    socket.binaryType = 'arraybuffer';
    this.socket = socket;
    socket.onopen = () => socket.send(JSON.stringify({ type: 'publish', code: this.code, capability: this.capability }));
    socket.onerror = () => undefined;
    socket.onmessage = (ev) => {
      if (typeof ev.data !== 'string') return;
      const m = parseServerMessage(ev.data);
      if (!m) return;
      if (m.type === 'joined' && m.role === 'publisher') {
        this.authed = true;
        this.backoff_ms = 0;
        console.info(`[phone] publishing to room ${m.code}`);
        this.startPing();
        this.set('publishing');
        this.events.onViewers?.(m.viewers);
      } else if (m.type === 'viewers') {
        this.events.onViewers?.(m.viewers);
      } else if (m.type === 'error' && REFUSALS.includes(m.error)) {
        console.warn(`[phone] the room refused: ${m.error}`);
        this.end();
        this.set('ended', m.error, m.message);
      }
    };
    socket.onclose = () => {
      if (this.socket !== socket) return;
      this.socket = null;
      this.authed = false;
      if (this.pingTimer) clearInterval(this.pingTimer);
      this.pingTimer = null;
      if (this.state === 'ended') return;
      this.set('reconnecting');
      this.backoff_ms = nextBackoff(this.backoff_ms);
      this.retryTimer = setTimeout(() => {
        this.retryTimer = null;
        if (this.state !== 'ended') this.dial();
      }, this.backoff_ms);
    };
  }

  private startPing(): void {
    if (this.pingTimer) clearInterval(this.pingTimer);
    this.pingTimer = setInterval(() => {
      const s = this.socket;
      if (s && s.readyState === 1) s.send(JSON.stringify({ type: 'ping', t: performance.now() }));
    }, ROOM_PING_MS);
  }
}
