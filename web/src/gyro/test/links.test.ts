// The byte links over stand-ins for the browser APIs (the minimal interfaces each link types):
// the bytes of the virtual sensor reach the frame stream whole however the link cuts them, and
// every way a connection fails or ends is reported once, in words, with the link reusable.
import { spawnSync } from 'node:child_process';
import { join } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import {
  BluetoothLink, FrameStream, HM10_DATA_UUID, HM10_SERVICE_UUID, LinkConnectError, NUS_SERVICE_UUID, NUS_TX_UUID, SerialLink,
  WebSocketLink, loadCoreSync, type BluetoothDeviceLike, type LinkCloseReason, type LinkEvents, type SerialPortLike, type WebSocketLike,
} from '../index.ts';
import { repoRoot, wasmBytes } from './helpers.ts';

beforeAll(() => loadCoreSync(wasmBytes()));

/** Ten seconds of the virtual sensor's walk, as pitatto-sim writes it. */
function simBytes(): Uint8Array {
  const sim = join(repoRoot, 'firmware', 'build', 'pitatto-sim');
  spawnSync('make', ['-s', '-C', join(repoRoot, 'firmware'), 'sim']); // incremental
  const r = spawnSync(sim, ['--scenario', 'walk-twist', '--seconds', '10'], { maxBuffer: 1 << 26 });
  if (r.status !== 0) throw new Error(`pitatto-sim failed: ${r.stderr}`);
  return new Uint8Array(r.stdout);
}

/** What a link reported, and a stream that decoded its chunks. */
function recorder() {
  const stream = new FrameStream();
  const closes: [LinkCloseReason, string | undefined][] = [];
  let chunks = 0;
  const events: LinkEvents = {
    onChunk: (c) => {
      chunks++;
      stream.push(c, () => undefined);
    },
    onClose: (reason, detail) => closes.push([reason, detail]),
  };
  return { stream, closes, events, chunks: () => chunks };
}

function wholeStats(bytes: Uint8Array) {
  const s = new FrameStream();
  s.push(bytes, () => undefined);
  return s.stats;
}

async function rejection(p: Promise<unknown>): Promise<LinkConnectError> {
  const err = await p.then(() => null, (e: unknown) => e);
  expect(err).toBeInstanceOf(LinkConnectError);
  return err as LinkConnectError;
}

// ---- Web Bluetooth ----

type Gatt = 'connect' | 'nus' | 'hm10' | 'notify';

/** A BLE UART peripheral: GATT steps can fail; notify() delivers bytes in 20-byte notifications. */
function fakePeripheral(opts: { uart: 'nus' | 'hm10' | 'none'; fail?: Gatt; name?: string }) {
  const calls: string[] = [];
  const characteristic = Object.assign(new EventTarget(), {
    value: null as DataView | null,
    async startNotifications() {
      calls.push('startNotifications');
      if (opts.fail === 'notify') throw new DOMException('GATT operation failed', 'NetworkError');
      return characteristic;
    },
    async stopNotifications() {
      calls.push('stopNotifications');
      return characteristic;
    },
  });
  const notFound = () => new DOMException('No Services matching UUID found in Device.', 'NotFoundError');
  const server = {
    connected: false,
    async connect() {
      calls.push('connect');
      if (opts.fail === 'connect') throw new DOMException('Connection failed for unknown reason.', 'NetworkError');
      server.connected = true;
      return server;
    },
    disconnect() {
      calls.push('disconnect');
      if (!server.connected) return;
      server.connected = false;
      device.dispatchEvent(new Event('gattserverdisconnected'));
    },
    async getPrimaryService(uuid: string) {
      calls.push(`service ${uuid.slice(4, 8)}`);
      const has = (opts.uart === 'nus' && uuid === NUS_SERVICE_UUID) || (opts.uart === 'hm10' && uuid === HM10_SERVICE_UUID);
      if (!has) throw notFound();
      return {
        async getCharacteristic(c: string) {
          calls.push(`characteristic ${c.slice(4, 8)}`);
          if (c !== (opts.uart === 'nus' ? NUS_TX_UUID : HM10_DATA_UUID)) throw notFound();
          return characteristic;
        },
      };
    },
  };
  const device: BluetoothDeviceLike = Object.assign(new EventTarget(), { name: opts.name ?? 'Pitatto', gatt: server });
  return {
    calls,
    device,
    server,
    /** The peripheral sends `bytes` as notifications of at most `mtu` bytes. */
    notify(bytes: Uint8Array, mtu = 20) {
      for (let i = 0; i < bytes.length; i += mtu) {
        // each notification is its own buffer, as the browser makes it
        characteristic.value = new DataView(bytes.slice(i, i + mtu).buffer);
        characteristic.dispatchEvent(new Event('characteristicvaluechanged'));
      }
    },
    /** The radio link drops. */
    drop() {
      server.connected = false;
      device.dispatchEvent(new Event('gattserverdisconnected'));
    },
  };
}

function fakeBluetooth(device: BluetoothDeviceLike | DOMException) {
  const requests: unknown[] = [];
  return {
    requests,
    bluetooth: {
      async requestDevice(options: unknown) {
        requests.push(options);
        if (device instanceof DOMException) throw device;
        return device;
      },
    },
  };
}

describe('BluetoothLink', () => {
  it.each([
    ['nus' as const, 'Nordic UART', 'the Nordic UART Service: TX notifications carry the stream'],
    ['hm10' as const, 'HM-10', 'an HM-10 has no NUS: the link falls back to FFE0/FFE1'],
  ])('%s: 20-byte notifications decode to what the whole stream decodes (%s)', async (uart, name, why) => {
    const bytes = simBytes();
    const p = fakePeripheral({ uart });
    const { bluetooth, requests } = fakeBluetooth(p.device);
    const r = recorder();
    const link = new BluetoothLink({ bluetooth }, r.events);
    await link.connect();
    expect(link.connected, why).toBe(true);
    expect(link.uart).toBe(name);
    // the chooser offers devices with either service, and both may be used
    expect(requests).toEqual([{
      filters: [{ services: [NUS_SERVICE_UUID] }, { services: [HM10_SERVICE_UUID] }],
      optionalServices: [NUS_SERVICE_UUID, HM10_SERVICE_UUID],
    }]);
    p.notify(bytes, 20);
    expect(r.chunks()).toBe(Math.ceil(bytes.length / 20));
    expect(r.stream.stats).toEqual(wholeStats(bytes));
    expect(r.stream.stats.samples).toBe(1000);
    await link.disconnect();
    expect(r.closes).toEqual([['closed', undefined]]);
    expect(p.calls.at(-2)).toBe('stopNotifications');
    expect(p.server.connected).toBe(false);
  });

  it('a dropped link reports lost once, then connect() reconnects to the same device without the chooser', async () => {
    const p = fakePeripheral({ uart: 'nus' });
    const { bluetooth, requests } = fakeBluetooth(p.device);
    const r = recorder();
    const link = new BluetoothLink({ bluetooth }, r.events);
    await link.connect();
    p.drop();
    p.drop();
    expect(r.closes).toEqual([['lost', 'the Bluetooth link dropped']]);
    expect(link.connected).toBe(false);
    // bytes after the drop are not delivered
    p.notify(new Uint8Array([1, 2, 3]));
    expect(r.chunks()).toBe(0);
    await link.connect();
    expect(requests.length, 'the chooser is not shown again').toBe(1);
    expect(link.connected).toBe(true);
    expect(p.calls.filter((c) => c === 'connect')).toHaveLength(2);
  });

  const failures: [string, Parameters<typeof fakePeripheral>[0] | DOMException, LinkConnectError['kind'], RegExp][] = [
    ['chooser cancelled: a normal choice, not an alarm', new DOMException('User cancelled the requestDevice() chooser.', 'NotFoundError'), 'cancelled', /No Bluetooth device was chosen/],
    ['Bluetooth blocked by permission or policy', new DOMException('denied', 'SecurityError'), 'blocked', /did not allow Bluetooth/],
    ['no adapter: said plainly', new DOMException('Bluetooth adapter not available.', 'NotSupportedError'), 'unsupported', /off or missing/],
    ['device out of range: GATT connect fails', { uart: 'nus', fail: 'connect', name: 'Shin' }, 'open-failed', /Could not connect to Shin/],
    ['a device with neither UART service', { uart: 'none', name: 'Watch' }, 'open-failed', /Watch has neither the Nordic UART service nor an HM-10/],
    ['subscribe refused', { uart: 'hm10', fail: 'notify' }, 'open-failed', /refused notifications/],
  ];
  it.each(failures)('connect fails in words and leaves nothing open: %s', async (_why, setup, kind, text) => {
    const p = setup instanceof DOMException ? null : fakePeripheral(setup);
    const { bluetooth } = fakeBluetooth(p ? p.device : (setup as DOMException));
    const r = recorder();
    const link = new BluetoothLink({ bluetooth }, r.events);
    const err = await rejection(link.connect());
    expect(err.kind).toBe(kind);
    expect(err.message).toMatch(text);
    expect(link.connected).toBe(false);
    expect(p?.server.connected ?? false, 'GATT is left disconnected').toBe(false);
    expect(r.closes, 'a link that never opened does not report a close').toEqual([]);
  });
});

// ---- WebSocket ----

/** A WebSocket whose server side the test drives. */
function fakeSocketFactory(behaviour: 'open' | 'refused' | 'throws') {
  const sockets: (WebSocketLike & { serverSend(d: unknown): void; serverClose(code: number, reason: string): void; closedWith?: number })[] = [];
  const open = (url: string): WebSocketLike => {
    if (behaviour === 'throws') throw new DOMException(`The URL '${url}' is invalid.`, 'SyntaxError');
    const s = {
      binaryType: 'blob',
      readyState: 0,
      onopen: null as WebSocketLike['onopen'],
      onclose: null as WebSocketLike['onclose'],
      onerror: null as WebSocketLike['onerror'],
      onmessage: null as WebSocketLike['onmessage'],
      closedWith: undefined as number | undefined,
      close(code?: number) {
        if (s.readyState >= 2) return;
        s.closedWith = code ?? 1005;
        s.readyState = 3;
        queueMicrotask(() => s.onclose?.({ code: code ?? 1005, reason: '' }));
      },
      serverSend(d: unknown) {
        s.onmessage?.({ data: d });
      },
      serverClose(code: number, reason: string) {
        s.readyState = 3;
        s.onclose?.({ code, reason });
      },
    };
    sockets.push(s);
    queueMicrotask(() => {
      if (behaviour === 'open') {
        s.readyState = 1;
        s.onopen?.({});
      } else {
        s.readyState = 3;
        s.onerror?.({});
        s.onclose?.({ code: 1006, reason: '' });
      }
    });
    return s;
  };
  return { open, sockets };
}

describe('WebSocketLink', () => {
  it('binary messages of any size decode as the whole stream; text is ignored; disconnect closes with 1000', async () => {
    const bytes = simBytes();
    const f = fakeSocketFactory('open');
    const r = recorder();
    const link = new WebSocketLink({ url: 'ws://localhost:8765', open: f.open }, r.events);
    await link.connect();
    const s = f.sockets[0];
    expect(s.binaryType).toBe('arraybuffer');
    for (let i = 0; i < bytes.length; i += 777) s.serverSend(bytes.slice(i, i + 777).buffer);
    s.serverSend('{"hello":"text frames are not protocol bytes"}');
    expect(r.stream.stats).toEqual(wholeStats(bytes));
    await link.disconnect();
    expect(s.closedWith).toBe(1000);
    expect(r.closes).toEqual([['closed', undefined]]);
  });

  it('the bridge going away reports lost with its reason, and connect() works again', async () => {
    const f = fakeSocketFactory('open');
    const r = recorder();
    const link = new WebSocketLink({ open: f.open }, r.events);
    await link.connect();
    f.sockets[0].serverClose(1011, 'serial port unplugged');
    expect(r.closes).toEqual([['lost', 'serial port unplugged']]);
    await link.connect();
    expect(link.connected).toBe(true);
    expect(f.sockets).toHaveLength(2);
  });

  it.each([
    ['nothing listening: the usual mistake, with the command that fixes it', 'refused' as const, 'ws://localhost:8765', 'open-failed', /npm run bridge -- --sim/],
    ['the browser refuses the address (mixed content, bad URL)', 'throws' as const, 'ws://localhost:8765', 'blocked', /refused to open/],
    ['not a ws:// address at all', 'open' as const, 'http://localhost:8765', 'open-failed', /not a ws:\/\/ or wss:\/\/ address/],
  ])('connect fails in words: %s', async (_why, behaviour, url, kind, text) => {
    const f = fakeSocketFactory(behaviour);
    const r = recorder();
    const link = new WebSocketLink({ url, open: f.open }, r.events);
    const err = await rejection(link.connect());
    expect(err.kind).toBe(kind);
    expect(err.message).toMatch(text);
    expect(link.connected).toBe(false);
    expect(r.closes).toEqual([]);
  });
});

// ---- Web Serial ----

function fakePort(bytes: Uint8Array, chunk: number) {
  const calls: string[] = [];
  let controller: ReadableStreamDefaultController<Uint8Array> | null = null;
  const port = Object.assign(new EventTarget(), {
    readable: null as ReadableStream<Uint8Array> | null,
    async open(o: { baudRate: number }) {
      calls.push(`open ${o.baudRate}`);
      port.readable = new ReadableStream<Uint8Array>({
        start(c) {
          controller = c;
          for (let i = 0; i < bytes.length; i += chunk) c.enqueue(bytes.slice(i, i + chunk));
        },
      });
    },
    async close() {
      calls.push('close');
      port.readable = null;
    },
  }) satisfies SerialPortLike;
  return {
    calls,
    serial: Object.assign(new EventTarget(), { requestPort: async () => port }),
    unplug() {
      controller?.error(new DOMException('The device has been lost.', 'NetworkError'));
      port.dispatchEvent(new Event('disconnect'));
    },
  };
}

describe('SerialLink', () => {
  it('opens at the default 115200 baud, delivers every byte, and an unplug reports lost once', async () => {
    const bytes = simBytes();
    const f = fakePort(bytes, 64);
    const r = recorder();
    const link = new SerialLink({ serial: f.serial }, r.events);
    await link.connect();
    await new Promise((res) => setTimeout(res, 50));
    expect(f.calls[0]).toBe('open 115200');
    expect(r.stream.stats).toEqual(wholeStats(bytes));
    f.unplug();
    await new Promise((res) => setTimeout(res, 20));
    expect(r.closes).toEqual([['lost', 'the port went away']]);
    expect(f.calls.at(-1), 'the lost port is closed').toBe('close');
    expect(link.connected).toBe(false);
  });

  it('disconnect() closes the port and reports closed', async () => {
    const f = fakePort(new Uint8Array(0), 64);
    const r = recorder();
    const link = new SerialLink({ serial: f.serial, baudRate_bps: 230400 }, r.events);
    await link.connect();
    await link.disconnect();
    expect(f.calls).toEqual(['open 230400', 'close']);
    expect(r.closes).toEqual([['closed', undefined]]);
  });
});
