// The teacher's side of a classroom room: creates the room (or takes back one made before, with
// its code and token), publishes protocol bytes to it and sends the commands only the token
// allows. It rejoins by itself after a drop or a server restart, re-creating the room with the
// same code and token when the server has forgotten it.
import { LinkConnectError } from './ByteLink.ts';
import {
  parseServerMessage,
  type RoomErrorCode, type RoomReplay, type RoomViewPreset,
} from './roomProtocol.ts';
import {
  ROOM_PING_MS, ROOM_SILENT_PINGS, defaultRoomSocket, dropSocket, nextBackoff, publishChunk,
  type RoomSocketFactory, type RoomSocketLike,
} from './RoomSocket.ts';

const HOST_TIMEOUT_MS = 8000;

export interface RoomPublisherOptions {
  url: string;
  /** Both, to take back a room made before (after a reload or a server restart). */
  code?: string;
  token?: string;
  open?: RoomSocketFactory;
}

export type RoomPublisherState = 'connecting' | 'open' | 'reconnecting' | 'closed';

export interface RoomPublisherEvents {
  onState(state: RoomPublisherState, detail?: string): void;
  onViewers(viewers: number): void;
  onError?(error: RoomErrorCode, message: string): void;
  /** A publish capability for a phone was granted (also the live one on joining again), with its links; null: revoked or none. */
  onPublishCapability?(grant: { capability: string; publishUrls: string[] } | null): void;
  /** A phone started or stopped publishing. */
  onPhonePublisher?(connected: boolean): void;
}

/** The room as the server gave it. */
export interface RoomHandle {
  code: string;
  token: string;
  viewerUrls: string[];
}

export class RoomPublisher {
  readonly url: string;
  room: RoomHandle | null = null;
  state: RoomPublisherState = 'closed';
  viewers = 0;
  /** Chunks not sent because the teacher's own socket was backed up, or down. */
  droppedChunks = 0;
  latency_ms = Number.NaN;
  private readonly factory: RoomSocketFactory;
  private readonly events: RoomPublisherEvents;
  private readonly claim: { code: string; token: string } | null;
  private socket: RoomSocketLike | null = null;
  private authed = false;
  private backoff_ms = 0;
  private retryTimer: ReturnType<typeof setTimeout> | null = null;
  private pingTimer: ReturnType<typeof setInterval> | null = null;
  /** Pings sent since anything last came from the server. */
  private unanswered = 0;

  constructor(options: RoomPublisherOptions, events: RoomPublisherEvents) {
    this.url = options.url;
    this.factory = options.open ?? defaultRoomSocket;
    this.events = events;
    this.claim = options.code && options.token ? { code: options.code, token: options.token } : null;
  }

  /** Creates (or takes back) the room; rejects with a LinkConnectError when refused or unanswered. */
  start(): Promise<RoomHandle> {
    if (this.state !== 'closed') return Promise.reject(new Error('[room] start() while started'));
    this.setState('connecting');
    return new Promise<RoomHandle>((resolve, reject) => {
      const timer = setTimeout(() => fail(`The room server at ${this.url} did not answer.`), HOST_TIMEOUT_MS);
      const fail = (message: string): void => {
        clearTimeout(timer);
        this.stop();
        reject(new LinkConnectError('open-failed', message));
      };
      this.dial({
        hosted: (room) => {
          clearTimeout(timer);
          this.startPing();
          resolve(room);
        },
        refused: fail,
      });
    });
  }

  /** Publishes a chunk of protocol bytes (the WebSocket copies it); dropped when the socket is down or backed up. */
  publish(chunk: Uint8Array): void {
    const s = this.socket;
    if (s && this.authed && !publishChunk(s, chunk)) this.droppedChunks++;
  }

  mark(label: string): void {
    this.command({ type: 'mark', label: label.slice(0, 80) });
  }

  /** "Change everyone's viewpoint": every viewer's camera to `preset` (each can orbit away again). */
  view(preset: RoomViewPreset): void {
    this.command({ type: 'view', preset });
  }

  replay(replay: RoomReplay): void {
    this.command({ type: 'replay', replay });
  }

  replayStop(): void {
    this.command({ type: 'replay-stop' });
  }

  /** Makes (or replaces) the room's one publish capability for a phone: onPublishCapability tells it. */
  grantPhone(): void {
    this.command({ type: 'publish-grant' });
  }

  /** Revokes the phone's publish capability: the phone publishing with it is cut off. */
  revokePhone(): void {
    this.command({ type: 'publish-revoke' });
  }

  /** The page's own link ended: viewers see "sensor disconnected" at once. */
  sourceEnded(): void {
    this.command({ type: 'source-ended' });
  }

  /** Closes the room for good (viewers are told), then leaves. */
  close(): void {
    this.command({ type: 'close' });
    this.stop();
  }

  /** Leaves the room (the server keeps it, so the same code and token can take it back). */
  stop(): void {
    this.stopTimers();
    if (this.socket) {
      const s = this.socket;
      this.socket = null;
      dropSocket(s);
    }
    this.authed = false;
    this.setState('closed');
  }

  dispose(): void {
    this.stop();
  }

  private command(m: object): void {
    const s = this.socket;
    if (s && this.authed && s.readyState === 1) s.send(JSON.stringify(m));
  }

  private dial(first?: { hosted(room: RoomHandle): void; refused(message: string): void }): void {
    let socket: RoomSocketLike;
    try {
      socket = this.factory(this.url);
    } catch (err) {
      if (first) first.refused(`The browser refused to open ${this.url} (${(err as Error)?.message ?? err}).`);
      else this.retry();
      return;
    }
    socket.binaryType = 'arraybuffer';
    this.socket = socket;
    this.authed = false;
    socket.onopen = () => {
      const claim = this.room ?? this.claim;
      socket.send(JSON.stringify(claim ? { type: 'host', code: claim.code, token: claim.token } : { type: 'host' }));
    };
    socket.onerror = () => undefined;
    socket.onmessage = (ev) => {
      this.unanswered = 0;
      if (typeof ev.data !== 'string') return;
      const m = parseServerMessage(ev.data);
      if (!m) return;
      if (m.type === 'joined' && m.role === 'teacher' && m.token) {
        this.authed = true;
        this.backoff_ms = 0;
        this.room = { code: m.code, token: m.token, viewerUrls: m.viewerUrls ?? [] };
        this.viewers = m.viewers;
        this.events.onViewers(m.viewers);
        if (m.publishCapability) this.events.onPublishCapability?.({ capability: m.publishCapability, publishUrls: [] });
        if (m.publisher !== undefined) this.events.onPhonePublisher?.(m.publisher);
        console.info(`[room] hosting ${m.code} (${m.viewers} viewers)`);
        this.setState('open');
        first?.hosted(this.room);
        first = undefined;
      } else if (m.type === 'viewers') {
        this.viewers = m.viewers;
        this.events.onViewers(m.viewers);
      } else if (m.type === 'publish-granted') {
        this.events.onPublishCapability?.({ capability: m.capability, publishUrls: m.publishUrls });
      } else if (m.type === 'publish-revoked') {
        this.events.onPublishCapability?.(null);
      } else if (m.type === 'publisher') {
        this.events.onPhonePublisher?.(m.connected);
      } else if (m.type === 'pong') {
        this.latency_ms = Math.max(0, performance.now() - m.t);
      } else if (m.type === 'error') {
        this.events.onError?.(m.error, m.message);
        if (m.error === 'room-taken' || m.error === 'rate-limited' || m.error === 'full') {
          if (first) {
            first.refused(m.message);
          } else {
            this.stop();
            this.events.onState('closed', m.message);
          }
        }
      }
    };
    socket.onclose = () => {
      if (this.socket !== socket) return;
      this.socket = null;
      this.authed = false;
      dropSocket(socket);
      if (first) {
        first.refused(`Nothing answered at ${this.url}. Is the room server running (npm run room)?`);
        return;
      }
      if (this.state === 'closed') return;
      this.setState('reconnecting');
      this.retry();
    };
  }

  private retry(): void {
    this.backoff_ms = nextBackoff(this.backoff_ms);
    if (this.retryTimer) clearTimeout(this.retryTimer);
    this.retryTimer = setTimeout(() => {
      this.retryTimer = null;
      if (this.state !== 'closed' && !this.socket) this.dial();
    }, this.backoff_ms);
  }

  private startPing(): void {
    this.unanswered = 0;
    this.pingTimer = setInterval(() => {
      const s = this.socket;
      if (!s || s.readyState !== 1) return;
      if (this.unanswered >= ROOM_SILENT_PINGS) {
        this.socket = null;
        this.authed = false;
        dropSocket(s);
        this.setState('reconnecting');
        this.retry();
        return;
      }
      this.unanswered++;
      s.send(JSON.stringify({ type: 'ping', t: performance.now() }));
    }, ROOM_PING_MS);
  }

  private stopTimers(): void {
    if (this.retryTimer) clearTimeout(this.retryTimer);
    if (this.pingTimer) clearInterval(this.pingTimer);
    this.retryTimer = this.pingTimer = null;
  }

  private setState(state: RoomPublisherState): void {
    if (state === this.state) return;
    this.state = state;
    this.events.onState(state);
  }
}
