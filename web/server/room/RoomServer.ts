// The room server: one HTTP server serves the page (StaticFiles) and, at ROOM_WS_PATH, the rooms'
// WebSocket. A connection says `join` (a viewer: read-only) or `host` (the teacher: needs the
// room's token, or creates a room). Viewers may only ping; binary messages and commands from
// anyone but the room's teacher are refused. Origins, sizes, connection counts and wrong codes
// are all bounded.
import { createServer, type IncomingMessage, type Server } from 'node:http';
import type { Duplex } from 'node:stream';
import { WebSocketServer, type WebSocket } from 'ws';
import {
  ROOM_MAX_BINARY_BYTES, ROOM_MAX_COMMAND_BYTES, ROOM_MAX_TEXT_BYTES, ROOM_WS_PATH, parseClientMessage,
  type RoomErrorCode, type RoomServerMessage,
} from '../../src/gyro/index.ts';
import { JoinLimiter, sameToken } from './JoinCodes.ts';
import { ViewerSocket } from './Relay.ts';
import { MAX_VIEWERS, Room, RoomRegistry } from './Rooms.ts';
import { serveStatic } from './StaticFiles.ts';

/** Open WebSockets on one server. */
export const MAX_CONNECTIONS = 600;
/** Text messages a connection may send per second (pings are one a second). */
const MAX_MESSAGES_PER_S = 20;
/** A connection must join or host within this time, ms. */
const HELLO_TIMEOUT_MS = 5000;
/** The server pings every socket this often and closes one that did not answer the last ping, ms. */
const HEARTBEAT_MS = 10_000;
/** How often rooms check their source is still sending, ms. */
const WATCH_MS = 250;

export interface RoomServerOptions {
  /** The production build to serve (web/dist). */
  dist: string;
  registry: RoomRegistry;
  /** Origins besides the server's own that may open the WebSocket (e.g. a dev server's). */
  allowOrigins?: string[];
  /** Addresses viewers can open, told to the teacher for the QR code. */
  viewerUrls?: () => string[];
  log?: (message: string) => void;
}

interface Client {
  socket: WebSocket;
  address: string;
  role: 'new' | 'viewer' | 'teacher';
  room: Room | null;
  viewer: ViewerSocket | null;
  alive: boolean;
  messages: number;
  windowStart_ms: number;
}

export class RoomServer {
  readonly http: Server;
  readonly limiter = new JoinLimiter();
  /** Room creations per address (a flood of new rooms is refused like wrong codes). */
  readonly createLimiter = new JoinLimiter(5, 60_000, 60_000);
  private readonly wss = new WebSocketServer({ noServer: true, maxPayload: ROOM_MAX_TEXT_BYTES, perMessageDeflate: false, clientTracking: false });
  private readonly clients = new Set<Client>();
  /** Sockets closed for not answering a ping. */
  terminated = 0;
  private readonly registry: RoomRegistry;
  private readonly log: (message: string) => void;
  private readonly allowOrigins: Set<string>;
  private readonly heartbeat: NodeJS.Timeout;
  private readonly watcher: NodeJS.Timeout;

  constructor(private readonly options: RoomServerOptions) {
    this.registry = options.registry;
    this.log = options.log ?? (() => undefined);
    this.allowOrigins = new Set(options.allowOrigins ?? []);
    this.http = createServer((req, res) => serveStatic(options.dist, req, res));
    this.http.on('upgrade', (req, socket, head) => this.upgrade(req, socket, head));
    this.heartbeat = setInterval(() => this.beat(), HEARTBEAT_MS);
    this.watcher = setInterval(() => {
      const now = Date.now();
      for (const r of this.registry.all()) r.watch(now);
    }, WATCH_MS);
  }

  get connections(): number {
    return this.clients.size;
  }

  /** Closes every socket and the HTTP server. */
  close(): Promise<void> {
    clearInterval(this.heartbeat);
    clearInterval(this.watcher);
    for (const c of this.clients) c.socket.close(1001, 'the room server stopped');
    return new Promise((resolve) => {
      this.http.close(() => resolve());
      this.http.closeAllConnections?.();
    });
  }

  private upgrade(req: IncomingMessage, socket: Duplex, head: Buffer): void {
    const refuse = (status: number, text: string): void => {
      socket.end(`HTTP/1.1 ${status} ${text}\r\nConnection: close\r\nContent-Length: 0\r\n\r\n`);
    };
    const path = (req.url ?? '').split('?')[0];
    if (path !== ROOM_WS_PATH) return refuse(404, 'Not Found');
    const origin = req.headers.origin;
    // browsers always send Origin; a page from elsewhere may not drive this server
    if (origin !== undefined && !this.originAllowed(origin, req.headers.host)) {
      this.log(`refused a socket from origin ${origin}`);
      return refuse(403, 'Forbidden');
    }
    if (this.clients.size >= MAX_CONNECTIONS) return refuse(503, 'Service Unavailable');
    this.wss.handleUpgrade(req, socket, head, (ws) => this.accept(ws, req));
  }

  private originAllowed(origin: string, host: string | undefined): boolean {
    if (this.allowOrigins.has(origin)) return true;
    if (!host) return false;
    return origin === `http://${host}` || origin === `https://${host}`;
  }

  private accept(socket: WebSocket, req: IncomingMessage): void {
    const c: Client = {
      socket, address: req.socket.remoteAddress ?? '?', role: 'new', room: null, viewer: null, alive: true,
      messages: 0, windowStart_ms: Date.now(),
    };
    this.clients.add(c);
    const hello = setTimeout(() => {
      if (c.role === 'new') socket.close(1008, 'join or host first');
    }, HELLO_TIMEOUT_MS);
    socket.on('pong', () => (c.alive = true));
    socket.on('error', () => undefined); // a close follows
    socket.on('close', () => {
      clearTimeout(hello);
      this.leave(c);
    });
    socket.on('message', (data, isBinary) => {
      if (isBinary) this.onBinary(c, data);
      else this.onText(c, data);
    });
  }

  private send(c: Client, m: RoomServerMessage): void {
    if (c.socket.readyState === 1) c.socket.send(JSON.stringify(m));
  }

  private refuse(c: Client, error: RoomErrorCode, message: string, close = false): void {
    this.send(c, { type: 'error', error, message });
    if (close) c.socket.close(1008, error);
  }

  private onBinary(c: Client, data: Buffer): void {
    if (c.role !== 'teacher' || !c.room) {
      this.log(`refused a publish without the room's token from ${c.address}`);
      this.refuse(c, 'not-allowed', 'Only the teacher (with the room token) can publish.', c.role === 'new');
      return;
    }
    if (data.length > ROOM_MAX_BINARY_BYTES) {
      this.refuse(c, 'too-big', `A published chunk may be at most ${ROOM_MAX_BINARY_BYTES} bytes.`);
      return;
    }
    if (c.room.serverSource) {
      this.refuse(c, 'source-busy', "This room shows the server's own sensor.");
      return;
    }
    c.room.publish(new Uint8Array(data.buffer, data.byteOffset, data.byteLength));
  }

  private onText(c: Client, data: Buffer): void {
    const now = Date.now();
    if (now - c.windowStart_ms > 1000) {
      c.windowStart_ms = now;
      c.messages = 0;
    }
    if (++c.messages > MAX_MESSAGES_PER_S) {
      c.socket.close(1008, 'too many messages');
      return;
    }
    const text = data.toString('utf8');
    const m = parseClientMessage(text);
    if (!m) {
      this.refuse(c, text.length > ROOM_MAX_COMMAND_BYTES ? 'too-big' : 'bad-message', 'That message is not understood here.');
      return;
    }
    switch (m.type) {
      case 'ping':
        this.send(c, { type: 'pong', t: m.t });
        return;
      case 'join':
        this.join(c, m.code);
        return;
      case 'host':
        this.host(c, m.code, m.token);
        return;
    }
    // every other command needs the token
    if (c.role !== 'teacher' || !c.room) {
      this.log(`refused '${m.type}' without the room's token from ${c.address}`);
      this.refuse(c, 'not-allowed', 'Only the teacher (with the room token) can do that.', c.role === 'new');
      return;
    }
    const room = c.room;
    switch (m.type) {
      case 'mark':
        room.broadcast({ type: 'mark', label: m.label });
        break;
      case 'view':
        room.view = m.preset;
        room.broadcast({ type: 'view', preset: m.preset });
        break;
      case 'replay':
        room.replay = { ...m.replay, startedAt_ms: now };
        room.broadcast({ type: 'replay', replay: m.replay });
        break;
      case 'replay-stop':
        room.replay = null;
        room.broadcast({ type: 'replay-stop' });
        break;
      case 'source-ended':
        if (!room.serverSource) room.setSensor(false);
        break;
      case 'close':
        if (room.serverSource) return this.refuse(c, 'source-busy', "The server's own room closes with the server.");
        this.log(`room ${room.code} closed by its teacher`);
        room.broadcast({ type: 'closed' });
        for (const v of room.viewers) v.socket.close(1000, 'the room closed');
        room.teacher = null;
        c.room = null;
        c.role = 'new';
        this.registry.remove(room.code);
        c.socket.close(1000, 'the room closed');
        break;
    }
  }

  private join(c: Client, code: string): void {
    if (c.role !== 'new') return this.refuse(c, 'bad-message', 'Already in a room.');
    if (!this.limiter.allowed(c.address)) return this.refuse(c, 'rate-limited', 'Too many wrong codes: wait a minute.', true);
    const room = this.registry.get(code);
    if (!room) {
      this.limiter.failed(c.address);
      return this.refuse(c, 'no-room', 'There is no room with that code.', true);
    }
    if (room.viewers.size >= MAX_VIEWERS) return this.refuse(c, 'full', 'This room is full.', true);
    c.role = 'viewer';
    c.room = room;
    c.viewer = new ViewerSocket(c.socket, c.address);
    room.viewers.add(c.viewer);
    this.send(c, { type: 'joined', code: room.code, role: 'viewer', sensor: room.sensor, view: room.view, replay: room.replayNow(), viewers: room.viewers.size });
    this.tellTeacher(room);
  }

  private host(c: Client, code: string | undefined, token: string | undefined): void {
    if (c.role !== 'new') return this.refuse(c, 'bad-message', 'Already in a room.');
    if (!this.limiter.allowed(c.address)) return this.refuse(c, 'rate-limited', 'Too many wrong codes or tokens: wait a minute.', true);
    let room: Room | null | undefined;
    if (code && token) {
      room = this.registry.get(code);
      if (room && !sameToken(room.token, token)) {
        this.limiter.failed(c.address);
        return this.refuse(c, 'room-taken', 'That room belongs to someone else (wrong token).', true);
      }
      if (!room) {
        // a room the server does not know (it restarted without its state): take it back as it was
        if (!this.createLimiter.allowed(c.address)) return this.refuse(c, 'rate-limited', 'Too many new rooms: wait a minute.', true);
        this.createLimiter.failed(c.address);
        room = this.registry.create({ code, token });
      }
    } else {
      if (!this.createLimiter.allowed(c.address)) return this.refuse(c, 'rate-limited', 'Too many new rooms: wait a minute.', true);
      this.createLimiter.failed(c.address);
      room = this.registry.create();
    }
    if (!room) return this.refuse(c, 'full', 'This server has no room for another room.', true);
    if (room.teacher && room.teacher !== c.socket) room.teacher.close(4000, 'the teacher connected again elsewhere');
    room.teacher = c.socket;
    c.role = 'teacher';
    c.room = room;
    this.log(`teacher in room ${room.code} from ${c.address}`);
    this.send(c, {
      type: 'joined', code: room.code, role: 'teacher', token: room.token, viewerUrls: this.options.viewerUrls?.() ?? [],
      sensor: room.sensor, view: room.view, replay: room.replayNow(), viewers: room.viewers.size,
    });
  }

  private tellTeacher(room: Room): void {
    if (room.teacher?.readyState === 1) room.teacher.send(JSON.stringify({ type: 'viewers', viewers: room.viewers.size } satisfies RoomServerMessage));
  }

  private leave(c: Client): void {
    this.clients.delete(c);
    const room = c.room;
    if (!room) return;
    if (c.viewer) {
      room.viewers.delete(c.viewer);
      room.droppedGone += c.viewer.dropped;
      this.tellTeacher(room);
    }
    if (c.role === 'teacher' && room.teacher === c.socket) {
      room.teacher = null;
      // the teacher's page was the source: it is gone
      if (!room.serverSource) room.setSensor(false);
    }
  }

  /** Drops sockets that did not answer the last ping (a phone that left the Wi-Fi). */
  private beat(): void {
    for (const c of this.clients) {
      if (!c.alive) {
        this.terminated++;
        c.socket.terminate();
        continue;
      }
      c.alive = false;
      try {
        c.socket.ping();
      } catch {
        c.socket.terminate();
      }
    }
  }
}
