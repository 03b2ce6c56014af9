// What the room's two clients (RoomLink for viewers, RoomPublisher for the teacher) share: the
// socket they use, its factory, the reconnect backoff and how a publisher sends bytes.
import { ROOM_MAX_BINARY_BYTES } from './roomProtocol.ts';
import type { WebSocketLike } from './WebSocketLink.ts';

/** The part of WebSocket the room clients use: WebSocketLink's, plus send. */
export interface RoomSocketLike extends WebSocketLike {
  readonly bufferedAmount: number;
  send(data: string | ArrayBufferView | ArrayBuffer): void;
}
export type RoomSocketFactory = (url: string) => RoomSocketLike;

export const defaultRoomSocket: RoomSocketFactory = (url) => new WebSocket(url) as unknown as RoomSocketLike;

/** First reconnect delay, ms; doubles up to ROOM_BACKOFF_MAX_MS. */
export const ROOM_BACKOFF_MIN_MS = 200;
/** Longest wait between reconnects while the server is away, ms: a restart is rejoined within about a second. */
export const ROOM_BACKOFF_MAX_MS = 1000;
/** How often a client pings the server, ms (its latency reading and the dead-socket check). */
export const ROOM_PING_MS = 1000;
/**
 * A socket whose last this-many pings all went unanswered (nothing at all came back) is taken for
 * dead: Wi-Fi drops rarely close it. Counted in pings, not time, so a page that was busy or
 * in the background for a while does not take its own delay for a dead server.
 */
export const ROOM_SILENT_PINGS = 3;

/** The next delay after `previous_ms`. */
export function nextBackoff(previous_ms: number): number {
  return previous_ms <= 0 ? ROOM_BACKOFF_MIN_MS : Math.min(ROOM_BACKOFF_MAX_MS, previous_ms * 2);
}

/** Closes a socket and detaches its handlers, whatever its state. */
export function dropSocket(socket: RoomSocketLike): void {
  socket.onopen = socket.onmessage = socket.onerror = socket.onclose = null;
  try {
    if (socket.readyState <= 1) socket.close();
  } catch {
    // already gone
  }
}

/** Bytes a publisher's socket may hold unsent before chunks are dropped (the room never waits on it). */
export const PUBLISH_MAX_BUFFERED = 64 * 1024;

/**
 * Sends a chunk of protocol bytes in frames the server takes (the WebSocket copies them). False
 * when it was dropped because the socket is backed up; nothing is sent on a socket that is not open.
 */
export function publishChunk(socket: RoomSocketLike, chunk: Uint8Array): boolean {
  if (socket.readyState !== 1 || chunk.byteLength === 0) return true;
  if (socket.bufferedAmount > PUBLISH_MAX_BUFFERED) return false;
  for (let at = 0; at < chunk.byteLength; at += ROOM_MAX_BINARY_BYTES) socket.send(chunk.subarray(at, at + ROOM_MAX_BINARY_BYTES));
  return true;
}
