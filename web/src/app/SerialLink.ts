// A Web Serial byte link: asks for a port, opens it at a baud rate and hands every chunk it reads
// to the caller until disconnect(), an unplug or a fatal read error.

/** The part of the Web Serial API this link uses (TypeScript's DOM types do not have it yet). */
export interface SerialPortLike extends EventTarget {
  open(options: { baudRate: number }): Promise<void>;
  close(): Promise<void>;
  readonly readable: ReadableStream<Uint8Array> | null;
}
export interface SerialLike extends EventTarget {
  requestPort(options?: object): Promise<SerialPortLike>;
}

/** Why a link ended: asked to, the device went away, or reading failed for good. */
export type SerialCloseReason = 'closed' | 'unplugged' | 'read-error';

/** A failure to connect, with a message fit to show the user. */
export class SerialConnectError extends Error {
  /** 'cancelled': the chooser was closed without a port; not worth an alarm. */
  readonly kind: 'cancelled' | 'blocked' | 'open-failed';
  constructor(kind: SerialConnectError['kind'], message: string) {
    super(message);
    this.kind = kind;
  }
}

export interface SerialLinkEvents {
  /** A chunk of bytes as read; the link does not keep it. */
  onChunk(chunk: Uint8Array): void;
  /** Called once when an open link ends, with the error when it was not asked to. */
  onClose(reason: SerialCloseReason, detail?: string): void;
}

/** Read errors after which the port's `readable` is replaced and reading may go on. */
const RECOVERABLE_READ_ERRORS = new Set(['BreakError', 'FramingError', 'ParityError', 'BufferOverrunError']);

/** The Web Serial API of this browser, or null when it has none (Safari, Firefox, iOS, http pages). */
export function findWebSerial(): SerialLike | null {
  const serial = (navigator as Navigator & { serial?: SerialLike }).serial;
  return serial ?? null;
}

export class SerialLink {
  private readonly serial: SerialLike;
  private readonly events: SerialLinkEvents;
  private port: SerialPortLike | null = null;
  private reader: ReadableStreamDefaultReader<Uint8Array> | null = null;
  private reading: Promise<void> | null = null;
  private closing = false;
  private closed = false;
  private unplugged = false;

  constructor(serial: SerialLike, events: SerialLinkEvents) {
    this.serial = serial;
    this.events = events;
  }

  /**
   * Shows the browser's port chooser (call it from a click), opens the chosen port at `baudRate`
   * and starts reading. Rejects with a SerialConnectError; the link is then unused and can be dropped.
   */
  async connect(baudRate: number, signal?: AbortSignal): Promise<void> {
    if (this.port) throw new Error('[serial] connect() called twice');
    let port: SerialPortLike;
    try {
      port = await this.serial.requestPort();
    } catch (err) {
      const name = (err as Error)?.name;
      if (name === 'NotFoundError' || name === 'AbortError') throw new SerialConnectError('cancelled', 'No serial port was chosen.');
      if (name === 'SecurityError' || name === 'NotAllowedError') {
        throw new SerialConnectError('blocked', 'The browser did not allow access to serial ports on this page.');
      }
      throw new SerialConnectError('blocked', `Could not ask for a serial port: ${messageOf(err)}`);
    }
    if (signal?.aborted) throw new SerialConnectError('cancelled', 'Connecting was cancelled.');
    try {
      await port.open({ baudRate });
    } catch (err) {
      const name = (err as Error)?.name;
      const hint = name === 'InvalidStateError' ? 'it is already open in this page' : 'it may be in use by another program, or the device was unplugged';
      throw new SerialConnectError('open-failed', `Could not open the serial port (${hint}).`);
    }
    if (signal?.aborted) {
      await port.close().catch(() => undefined);
      throw new SerialConnectError('cancelled', 'Connecting was cancelled.');
    }
    this.port = port;
    port.addEventListener('disconnect', this.onUnplug);
    this.reading = this.readLoop(port);
  }

  /** Stops reading and closes the port; resolves when it is closed. Safe to call at any time. */
  async disconnect(): Promise<void> {
    if (!this.port || this.closing) return this.reading ?? undefined;
    this.closing = true;
    await this.reader?.cancel().catch(() => undefined);
    await this.reading;
  }

  /** Closes the port without waiting. */
  dispose(): void {
    void this.disconnect();
  }

  private async readLoop(port: SerialPortLike): Promise<void> {
    let reason: SerialCloseReason = 'closed';
    let detail: string | undefined;
    while (!this.closing) {
      const readable = port.readable;
      if (!readable) {
        reason = 'read-error';
        detail = 'the port has no readable stream';
        break;
      }
      this.reader = readable.getReader();
      let goOn = false;
      try {
        for (;;) {
          const { value, done } = await this.reader.read();
          if (done) break;
          if (value && value.length > 0) this.events.onChunk(value);
        }
        if (!this.closing) {
          reason = 'read-error';
          detail = 'the port stopped delivering data';
        }
      } catch (err) {
        if (!this.closing) {
          const name = (err as Error)?.name ?? '';
          // after these the port offers a fresh `readable`; after any other error it is gone
          goOn = RECOVERABLE_READ_ERRORS.has(name);
          if (goOn) {
            console.warn(`[serial] read error, going on: ${name}`);
          } else {
            reason = name === 'NetworkError' ? 'unplugged' : 'read-error';
            detail = messageOf(err);
            console.warn(`[serial] reading stopped: ${detail}`);
          }
        }
      } finally {
        this.reader.releaseLock();
        this.reader = null;
      }
      if (!goOn) break;
    }
    await this.finish(port, reason, detail);
  }

  private readonly onUnplug = (): void => {
    console.warn('[serial] port disconnected');
    if (this.closing) return;
    this.unplugged = true;
    this.closing = true;
    void this.reader?.cancel().catch(() => undefined);
  };

  private async finish(port: SerialPortLike, reason: SerialCloseReason, detail?: string): Promise<void> {
    if (this.closed) return;
    this.closed = true;
    port.removeEventListener('disconnect', this.onUnplug);
    await port.close().catch(() => undefined);
    console.info('[serial] port closed');
    this.events.onClose(this.unplugged ? 'unplugged' : reason, detail);
  }
}

function messageOf(err: unknown): string {
  if (err instanceof Error) return err.message || err.name;
  return String(err);
}
