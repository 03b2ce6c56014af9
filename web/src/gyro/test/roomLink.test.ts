// The viewer's RoomLink and the teacher's RoomPublisher against a scripted stand-in socket (fake
// timers): what they send, how they rejoin after a Wi-Fi drop that never closes the socket, and
// that a publish never waits on a backed-up socket.
import { afterEach, beforeEach, describe, expect, it, vi } from 'vitest';
import { ROOM_BACKOFF_MAX_MS, ROOM_MAX_BINARY_BYTES, RoomLink, RoomPublisher, type RoomSocketLike, type RoomViewerState } from '../index.ts';
import { PUBLISH_MAX_BUFFERED, publishChunk } from '../links/RoomSocket.ts';

class FakeSocket implements RoomSocketLike {
  binaryType = 'blob';
  readyState = 0;
  bufferedAmount = 0;
  onopen: ((ev: unknown) => void) | null = null;
  onclose: ((ev: { code: number; reason: string }) => void) | null = null;
  onerror: ((ev: unknown) => void) | null = null;
  onmessage: ((ev: { data: unknown }) => void) | null = null;
  readonly sent: unknown[] = [];
  constructor(readonly url: string) {}
  send(data: string | ArrayBufferView | ArrayBuffer): void {
    this.sent.push(typeof data === 'string' ? JSON.parse(data) : data);
  }
  close(): void {
    this.readyState = 3;
  }
  // the server's side
  open(): void {
    this.readyState = 1;
    this.onopen?.({});
  }
  say(m: object): void {
    this.onmessage?.({ data: JSON.stringify(m) });
  }
  bytes(b: number[]): void {
    this.onmessage?.({ data: new Uint8Array(b).buffer });
  }
}

const JOINED = { type: 'joined', code: 'ABCDEF', role: 'viewer', sensor: true, view: null, replay: null, viewers: 1 };

function viewer() {
  const sockets: FakeSocket[] = [];
  const states: RoomViewerState[] = [];
  const chunks: number[][] = [];
  const views: string[] = [];
  const link = new RoomLink({ url: 'ws://x/room', code: 'ABCDEF', open: (u) => (sockets.push(new FakeSocket(u)), sockets[sockets.length - 1]!) }, {
    onChunk: (c) => chunks.push(Array.from(c)),
    onClose: () => undefined,
    onRoomState: (s) => states.push(s),
    onView: (p) => views.push(p),
    onMark: () => undefined,
    onReplay: () => undefined,
  });
  return { link, sockets, states, chunks, views };
}

beforeEach(() => {
  vi.useFakeTimers();
});
afterEach(() => {
  vi.useRealTimers();
});

describe('RoomLink', () => {
  it('joins by code, passes bytes and the teacher\'s view on', async () => {
    const v = viewer();
    const joined = v.link.connect();
    v.sockets[0]!.open();
    expect(v.sockets[0]!.sent).toEqual([{ type: 'join', code: 'ABCDEF' }]);
    v.sockets[0]!.say({ ...JOINED, view: 'side' });
    await joined;
    v.sockets[0]!.bytes([1, 2, 0]);
    expect(v.chunks).toEqual([[1, 2, 0]]);
    expect(v.views).toEqual(['side']);
    expect(v.states).toEqual(['live']);
  });

  it('a refused code rejects connect() with a plain message', async () => {
    const v = viewer();
    const joined = v.link.connect();
    v.sockets[0]!.open();
    v.sockets[0]!.say({ type: 'error', error: 'no-room', message: 'x' });
    await expect(joined).rejects.toThrow('There is no room ABCDEF');
  });

  it('a Wi-Fi drop that never closes the socket: 3 unanswered pings, then it rejoins on a new socket', async () => {
    const v = viewer();
    const joined = v.link.connect();
    v.sockets[0]!.open();
    v.sockets[0]!.say(JOINED);
    await joined;
    // the server goes silent: pings go out, nothing comes back
    await vi.advanceTimersByTimeAsync(3000);
    expect(v.sockets[0]!.sent.filter((m) => (m as { type: string }).type === 'ping')).toHaveLength(3);
    expect(v.sockets).toHaveLength(1);
    await vi.advanceTimersByTimeAsync(1000);
    expect(v.states[v.states.length - 1]).toBe('reconnecting');
    await vi.advanceTimersByTimeAsync(ROOM_BACKOFF_MAX_MS);
    expect(v.sockets).toHaveLength(2);
    v.sockets[1]!.open();
    expect(v.sockets[1]!.sent).toEqual([{ type: 'join', code: 'ABCDEF' }]);
    v.sockets[1]!.say(JOINED);
    expect(v.link.rejoins).toBe(1);
    expect(v.link.connected).toBe(true);
    expect(v.states[v.states.length - 1]).toBe('live');
  });

  it('a closed socket is retried with backoff capped at ROOM_BACKOFF_MAX_MS', async () => {
    const v = viewer();
    const joined = v.link.connect();
    v.sockets[0]!.open();
    v.sockets[0]!.say(JOINED);
    await joined;
    const times: number[] = [];
    let last = 0;
    for (let i = 0; i < 6; i++) {
      const s = v.sockets[v.sockets.length - 1]!;
      s.onclose?.({ code: 1006, reason: '' });
      const n = v.sockets.length;
      let waited = 0;
      while (v.sockets.length === n) {
        await vi.advanceTimersByTimeAsync(50);
        waited += 50;
      }
      times.push(waited);
      last = waited;
    }
    expect(times[0]).toBeLessThanOrEqual(250);
    expect(Math.max(...times)).toBeLessThanOrEqual(ROOM_BACKOFF_MAX_MS);
    expect(last).toBe(ROOM_BACKOFF_MAX_MS);
  });
});

describe('RoomPublisher', () => {
  it('hosts, re-hosts with the same code and token after a drop, and drops chunks rather than wait on a backed-up socket', async () => {
    const sockets: FakeSocket[] = [];
    const p = new RoomPublisher({ url: 'ws://x/room', open: (u) => (sockets.push(new FakeSocket(u)), sockets[sockets.length - 1]!) }, {
      onState: () => undefined, onViewers: () => undefined,
    });
    const started = p.start();
    sockets[0]!.open();
    expect(sockets[0]!.sent).toEqual([{ type: 'host' }]);
    const token = 'ab'.repeat(16);
    sockets[0]!.say({ ...JOINED, role: 'teacher', token, viewerUrls: ['http://192.168.1.5:8080/'] });
    expect(await started).toEqual({ code: 'ABCDEF', token, viewerUrls: ['http://192.168.1.5:8080/'] });
    p.publish(new Uint8Array([1, 0]));
    sockets[0]!.bufferedAmount = 1 << 20;
    p.publish(new Uint8Array([2, 0]));
    expect(sockets[0]!.sent.filter((m) => m instanceof Uint8Array)).toHaveLength(1);
    expect(p.droppedChunks).toBe(1);
    sockets[0]!.onclose?.({ code: 1006, reason: '' });
    await vi.advanceTimersByTimeAsync(ROOM_BACKOFF_MAX_MS);
    sockets[1]!.open();
    expect(sockets[1]!.sent).toEqual([{ type: 'host', code: 'ABCDEF', token }]);
    p.stop();
  });
});

describe('publishChunk (the teacher\'s and the phone\'s publish)', () => {
  const big = Uint8Array.from({ length: 2 * ROOM_MAX_BINARY_BYTES + 5 }, (_, k) => k & 0xff);
  const cases: { why: string; readyState: number; buffered: number; chunk: Uint8Array; kept: boolean; frames: number[] }[] = [
    { why: 'an open socket with room sends the chunk as one frame', readyState: 1, buffered: 0, chunk: new Uint8Array([1, 2, 3]), kept: true, frames: [3] },
    { why: 'a chunk over the server\'s frame limit goes in frames it takes, in order', readyState: 1, buffered: 0, chunk: big, kept: true, frames: [ROOM_MAX_BINARY_BYTES, ROOM_MAX_BINARY_BYTES, 5] },
    { why: 'a socket exactly at the limit still takes it', readyState: 1, buffered: PUBLISH_MAX_BUFFERED, chunk: new Uint8Array([1]), kept: true, frames: [1] },
    { why: 'a backed-up socket drops the chunk rather than queue it (the room never waits)', readyState: 1, buffered: PUBLISH_MAX_BUFFERED + 1, chunk: new Uint8Array([1]), kept: false, frames: [] },
    { why: 'a socket still connecting sends nothing and counts no drop (the chunk predates the room)', readyState: 0, buffered: 0, chunk: new Uint8Array([1]), kept: true, frames: [] },
    { why: 'an empty chunk sends no empty frame', readyState: 1, buffered: 0, chunk: new Uint8Array(0), kept: true, frames: [] },
  ];
  it.each(cases)('$why', ({ readyState, buffered, chunk, kept, frames }) => {
    const s = new FakeSocket('ws://x/room');
    s.readyState = readyState;
    s.bufferedAmount = buffered;
    expect(publishChunk(s, chunk)).toBe(kept);
    const sent = s.sent as Uint8Array[];
    expect(sent.map((f) => f.byteLength)).toEqual(frames);
    if (frames.length) expect(Uint8Array.from(sent.flatMap((f) => Array.from(f)))).toEqual(chunk);
  });
});
