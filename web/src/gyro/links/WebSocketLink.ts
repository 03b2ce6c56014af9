// A WebSocket byte link, for the bridge (`npm run bridge`): each binary message is one chunk.
// Text messages are ignored (the bridge sends none; a proxy might).
import { LinkConnectError, type ByteLink, type LinkEvents } from './ByteLink.ts';

/** The bridge's default address. */
export const BRIDGE_DEFAULT_URL = 'ws://localhost:8765';

/** The part of WebSocket this link uses. */
export interface WebSocketLike {
  binaryType: string;
  readonly readyState: number;
  onopen: ((ev: unknown) => void) | null;
  onclose: ((ev: { code: number; reason: string }) => void) | null;
  onerror: ((ev: unknown) => void) | null;
  onmessage: ((ev: { data: unknown }) => void) | null;
  close(code?: number, reason?: string): void;
}
export type WebSocketFactory = (url: string) => WebSocketLike;

export interface WebSocketLinkOptions {
  /** ws:// or wss:// address; default {@link BRIDGE_DEFAULT_URL}. */
  url?: string;
  /** Makes the socket; default `new WebSocket(url)`. */
  open?: WebSocketFactory;
}

const defaultFactory: WebSocketFactory = (url) => new WebSocket(url) as unknown as WebSocketLike;

export class WebSocketLink implements ByteLink {
  readonly kind = 'websocket' as const;
  readonly url: string;
  private readonly factory: WebSocketFactory;
  private readonly events: LinkEvents;
  private socket: WebSocketLike | null = null;
  private open = false;
  private closing = false;
  private closed: Promise<void> | null = null;
  private resolveClosed: (() => void) | null = null;

  constructor(options: WebSocketLinkOptions, events: LinkEvents) {
    this.url = options.url ?? BRIDGE_DEFAULT_URL;
    this.factory = options.open ?? defaultFactory;
    this.events = events;
  }

  get connected(): boolean {
    return this.open;
  }

  /** Opens the socket; rejects with a LinkConnectError when the address is bad or nothing answers. */
  connect(signal?: AbortSignal): Promise<void> {
    if (this.socket) return Promise.reject(new Error('[websocket] connect() while connected'));
    if (!/^wss?:\/\//.test(this.url)) {
      return Promise.reject(new LinkConnectError('open-failed', `${this.url} is not a ws:// or wss:// address.`));
    }
    return new Promise<void>((resolve, reject) => {
      let socket: WebSocketLike;
      try {
        socket = this.factory(this.url);
      } catch (err) {
        // a page on https:// may not open ws:// (mixed content), and bad addresses throw here
        reject(new LinkConnectError('blocked', `The browser refused to open ${this.url} (${(err as Error)?.message ?? err}).`));
        return;
      }
      socket.binaryType = 'arraybuffer';
      this.socket = socket;
      const onAbort = (): void => {
        this.drop(socket);
        reject(new LinkConnectError('cancelled', 'Connecting was cancelled.'));
      };
      signal?.addEventListener('abort', onAbort, { once: true });
      socket.onopen = () => {
        signal?.removeEventListener('abort', onAbort);
        this.open = true;
        this.closing = false;
        this.closed = new Promise((r) => (this.resolveClosed = r));
        console.info(`[websocket] connected to ${this.url}`);
        resolve();
      };
      socket.onmessage = (ev) => {
        if (!this.open) return;
        const data = ev.data;
        if (data instanceof ArrayBuffer) {
          if (data.byteLength > 0) this.events.onChunk(new Uint8Array(data));
        } else if (ArrayBuffer.isView(data)) {
          if (data.byteLength > 0) this.events.onChunk(new Uint8Array(data.buffer, data.byteOffset, data.byteLength));
        }
      };
      socket.onerror = () => undefined; // a close event follows, with the code
      socket.onclose = (ev) => {
        signal?.removeEventListener('abort', onAbort);
        if (!this.open) {
          this.drop(socket);
          reject(new LinkConnectError('open-failed', `Nothing answered at ${this.url}. Is the bridge running (npm run bridge -- --sim)?`));
          return;
        }
        const asked = this.closing;
        this.drop(socket);
        console.info(`[websocket] closed (${ev.code}${ev.reason ? `: ${ev.reason}` : ''})`);
        this.events.onClose(asked ? 'closed' : 'lost', asked ? undefined : ev.reason || `the bridge closed the connection (code ${ev.code})`);
        this.resolveClosed?.();
      };
    });
  }

  async disconnect(): Promise<void> {
    if (!this.open || !this.socket) return;
    this.closing = true;
    const closed = this.closed;
    this.socket.close(1000, 'page disconnected');
    await closed;
  }

  dispose(): void {
    void this.disconnect();
  }

  private drop(socket: WebSocketLike): void {
    socket.onopen = socket.onmessage = socket.onerror = socket.onclose = null;
    if (socket.readyState <= 1) socket.close();
    if (this.socket === socket) this.socket = null;
    this.open = false;
    this.closing = false;
  }
}
