// A Web Serial stand-in for the page, injected with page.addInitScript before any page script runs.
// Headless Chromium's requestPort() never settles and no CDP domain fakes a port, so this replaces
// `navigator.serial` with one port that replays real protocol bytes; everything above it is the
// page's own code. The function is serialised into the page: it must not use anything from outside.

/** How the stand-in behaves; JSON, as it crosses into the page. */
export interface FakeSerialConfig {
  /** The bytes the port delivers after open(), base64. */
  bytes_b64: string;
  /** Largest chunk one read returns; chunks cut frames anywhere, as a real link does. */
  chunkBytes: number;
  /** requestPort() rejects with this DOMException name (e.g. NotFoundError: chooser cancelled). */
  requestError?: string;
  /** open() rejects with this DOMException name (e.g. NetworkError: port busy). */
  openError?: string;
}

/** What the test reads back through `window.__fakeSerial`. */
export interface FakeSerialState {
  /** Calls the page made, in order: 'requestPort', 'open 115200', 'close', … */
  calls: string[];
  /** Bytes handed to the page so far. */
  delivered: number;
  total: number;
}

/** Runs in the page. Defines navigator.serial and window.__fakeSerial { state, unplug() }. */
export function installFakeSerial(cfg: FakeSerialConfig): void {
  const bin = atob(cfg.bytes_b64);
  const bytes = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
  const state = { calls: [] as string[], delivered: 0, total: bytes.length };

  class FakeSerialPort extends EventTarget {
    readable: ReadableStream<Uint8Array> | null = null;
    writable: WritableStream<Uint8Array> | null = null;
    ondisconnect: ((e: Event) => void) | null = null;
    private opened = false;
    private controller: ReadableStreamDefaultController<Uint8Array> | null = null;
    private timer = 0;
    private bytesPerMs = 0;
    private openedAt = 0;

    async open(options: { baudRate: number }): Promise<void> {
      state.calls.push(`open ${options?.baudRate}`);
      if (cfg.openError) throw new DOMException('Failed to open serial port.', cfg.openError);
      if (this.opened) throw new DOMException('The port is already open.', 'InvalidStateError');
      if (!(options?.baudRate > 0)) throw new TypeError('baudRate must be a positive number');
      this.opened = true;
      // like a UART: 10 bits a byte at the baud rate, buffered while the page is busy
      this.bytesPerMs = options.baudRate / 10 / 1000;
      this.openedAt = performance.now();
      this.readable = new ReadableStream<Uint8Array>({
        start: (controller) => {
          this.controller = controller;
          this.timer = window.setInterval(() => this.pump(), 5);
        },
        cancel: () => {
          this.stopPump();
          // as in Chromium: a cancelled stream is replaced by a fresh one while the port is open
          this.readable = null;
        },
      });
      this.writable = new WritableStream<Uint8Array>({});
    }

    async close(): Promise<void> {
      state.calls.push('close');
      if (!this.opened) throw new DOMException('The port is already closed.', 'InvalidStateError');
      if (this.readable?.locked) throw new TypeError('Cannot close a port whose readable stream is locked');
      this.stopPump();
      this.opened = false;
      this.readable = null;
      this.writable = null;
    }

    /** The device goes away: reads fail with NetworkError and 'disconnect' fires, as in Chromium. */
    unplug(): void {
      this.stopPump();
      this.controller?.error(new DOMException('The device has been lost.', 'NetworkError'));
      this.controller = null;
      this.readable = null;
      const event = new Event('disconnect');
      this.dispatchEvent(event);
      this.ondisconnect?.(event);
      serial.dispatchEvent(new Event('disconnect'));
    }

    /** Hands over every byte the line has carried since open(), in chunks of at most chunkBytes. */
    private pump(): void {
      if (!this.controller) return;
      const due = Math.min(bytes.length, Math.floor((performance.now() - this.openedAt) * this.bytesPerMs));
      while (state.delivered < due) {
        const end = Math.min(due, state.delivered + cfg.chunkBytes);
        // a fresh buffer each time, as a real port hands over
        this.controller.enqueue(bytes.slice(state.delivered, end));
        state.delivered = end;
      }
    }

    private stopPump(): void {
      if (this.timer !== 0) window.clearInterval(this.timer);
      this.timer = 0;
    }
  }

  class FakeSerial extends EventTarget {
    async requestPort(): Promise<FakeSerialPort> {
      state.calls.push('requestPort');
      if (cfg.requestError) throw new DOMException('No port selected by the user.', cfg.requestError);
      return port;
    }
    async getPorts(): Promise<FakeSerialPort[]> {
      return [port];
    }
  }

  const port = new FakeSerialPort();
  const serial = new FakeSerial();
  Object.defineProperty(Navigator.prototype, 'serial', { configurable: true, get: () => serial });
  (window as unknown as { __fakeSerial: unknown }).__fakeSerial = { state, unplug: () => port.unplug() };
}

/** Runs in the page: removes Web Serial, as in Safari, Firefox and iOS browsers. */
export function removeWebSerial(): void {
  delete (Navigator.prototype as unknown as { serial?: unknown }).serial;
}

/** Runs in the page: removes Web Serial and Web Bluetooth, as in Safari on iPhone and iPad. */
export function removeDeviceApis(): void {
  delete (Navigator.prototype as unknown as { serial?: unknown }).serial;
  delete (Navigator.prototype as unknown as { bluetooth?: unknown }).bluetooth;
}
