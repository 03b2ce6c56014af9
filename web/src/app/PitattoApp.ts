import { FrameStream, loadCore, statusFlags, type EventKind, type Frame, type InfoFrame, type LinkStats, type SensorModel } from '../gyro/index.ts';
import { AttitudeScene } from '../view/index.ts';
import { RateMeter } from './RateMeter.ts';
import { RecordingPlayer } from './RecordingPlayer.ts';
import type { SampleLike } from './SampleLike.ts';
import { SerialConnectError, SerialLink, findWebSerial, type SerialCloseReason, type SerialLike } from './SerialLink.ts';
import { StatusPanel, type ConnectionState, type SensorInfo } from './StatusPanel.ts';
import { installTestHook, type PitattoTestHook } from './testHook.ts';

/** How often the status panel is refreshed while a source is active, ms. */
const PANEL_REFRESH_MS = 250;

const SENSOR_MODELS: Record<SensorModel, string> = {
  unknown: 'unknown sensor',
  mpu6050: 'MPU-6050',
  mpu6500: 'MPU-6500',
  icm20602: 'ICM-20602',
  virtual: 'virtual sensor',
};
const EVENT_KINDS: Record<EventKind, string> = {
  button: 'button press',
  mark: 'mark',
  boot: 'boot',
  sensor_fault: 'sensor fault',
  frames_dropped: 'frames dropped on the device',
  unknown: 'unknown event',
};

/** The page's elements, found once. */
interface Elements {
  connect: HTMLButtonElement;
  baud: HTMLSelectElement;
  open: HTMLButtonElement;
  file: HTMLInputElement;
  disconnect: HTMLButtonElement;
  serialNote: HTMLElement;
  banner: HTMLElement;
  bannerText: HTMLElement;
  bannerClose: HTMLButtonElement;
  viewport: HTMLElement;
  resetView: HTMLButtonElement;
  status: HTMLElement;
}

function find<T extends HTMLElement>(id: string): T {
  const el = document.getElementById(id);
  if (!el) throw new Error(`[app] the page has no #${id}`);
  return el as T;
}

/**
 * The page: one source at a time (a Web Serial port or a recording) feeds one FrameStream per
 * session; samples go to the 3D view, counters to the status panel.
 */
export class PitattoApp {
  private readonly el: Elements;
  private readonly panel: StatusPanel;
  private readonly serial: SerialLike | null = findWebSerial();
  private readonly rate = new RateMeter();
  private readonly hook: PitattoTestHook;
  private scene: AttitudeScene | null = null;
  private stream: FrameStream | null = null;
  private link: SerialLink | null = null;
  private player: RecordingPlayer | null = null;
  private coreReady = false;
  private connecting = false;
  private refreshTimer = 0;
  private disposed = false;

  // the current session's view of the stream
  private readonly shownE123 = new Float64Array(9);
  private hasSample = false;
  private sampleCount = 0;
  private lastStatus = 0;
  private lastTime_s = Number.NaN;

  constructor() {
    this.el = {
      connect: find('connect'),
      baud: find('baud'),
      open: find('open'),
      file: find('file'),
      disconnect: find('disconnect'),
      serialNote: find('serial-note'),
      banner: find('banner'),
      bannerText: find('banner-text'),
      bannerClose: find('banner-close'),
      viewport: find('viewport'),
      resetView: find('reset-view'),
      status: find('status'),
    };
    this.panel = new StatusPanel(this.el.status);
    this.hook = installTestHook({
      stats: () => this.currentStats(),
      lastE123: () => (this.hasSample ? Array.from(this.shownE123) : null),
      samples: () => this.sampleCount,
    });
  }

  /** Loads the decoder and the 3D view, then enables the controls. */
  async start(): Promise<void> {
    this.explainSerialSupport();
    this.el.connect.addEventListener('click', this.onConnectClick);
    this.el.open.addEventListener('click', this.onOpenClick);
    this.el.file.addEventListener('change', this.onFileChosen);
    this.el.disconnect.addEventListener('click', this.onDisconnectClick);
    this.el.bannerClose.addEventListener('click', () => this.hideBanner());
    this.el.resetView.addEventListener('click', () => this.scene?.resetView());
    window.addEventListener('pagehide', this.onPageHide);

    try {
      this.scene = new AttitudeScene(this.el.viewport);
    } catch (err) {
      console.error('[view] no 3D view:', err);
      this.el.resetView.hidden = true;
      this.showBanner('error', 'The 3D view needs WebGL, which is off or missing in this browser. The stream is still decoded and counted below.');
    }

    try {
      await loadCore();
    } catch (err) {
      console.error('[app] the decoder did not load:', err);
      this.setConnection('error', 'The decoder did not load');
      this.showBanner('error', `The WebAssembly decoder could not be loaded, so nothing can be decoded. Reload the page to try again. (${messageOf(err)})`);
      return;
    }
    if (this.disposed) return;
    this.coreReady = true;
    this.stream = new FrameStream();
    this.setConnection('idle', 'Not connected', this.serial ? 'Connect a sensor or open a recording.' : 'Open a recording.');
    this.refreshPanel();
    this.updateControls();
    this.scene?.render();
    this.hook.ready = true;
  }

  /** Closes the source and frees the decoder and the view. */
  dispose(): void {
    if (this.disposed) return;
    this.disposed = true;
    this.stopRefreshing();
    this.link?.dispose();
    this.link = null;
    this.player?.dispose();
    this.player = null;
    this.stream?.dispose();
    this.stream = null;
    this.scene?.dispose();
    this.scene = null;
    window.removeEventListener('pagehide', this.onPageHide);
  }

  // ---- sources ----

  private readonly onConnectClick = (): void => {
    void this.connectSerial();
  };

  private async connectSerial(): Promise<void> {
    if (!this.serial || !this.coreReady || this.link || this.connecting) return;
    // a replay stops at once (no await), so the chooser still opens from this click
    this.stopRecording();
    this.hideBanner();
    const baud_bps = Number(this.el.baud.value);
    this.connecting = true;
    this.setConnection('connecting', 'Choose the sensor’s port…', `Web Serial at ${baud_bps} baud`);
    this.updateControls();
    const link: SerialLink = new SerialLink(this.serial, {
      onChunk: (chunk) => this.stream?.push(chunk, this.onFrame),
      onClose: (reason, detail) => this.onSerialClosed(link, reason, detail),
    });
    try {
      await link.connect(baud_bps);
    } catch (err) {
      this.connecting = false;
      const cancelled = err instanceof SerialConnectError && err.kind === 'cancelled';
      this.showBanner(cancelled ? 'info' : 'error', err instanceof SerialConnectError ? err.message : `Could not connect: ${messageOf(err)}`);
      this.setConnection('idle', 'Not connected', 'Connect a sensor or open a recording.');
      this.updateControls();
      return;
    }
    this.connecting = false;
    if (this.disposed) {
      link.dispose();
      return;
    }
    this.startSession();
    this.link = link;
    console.info(`[serial] connected at ${baud_bps} baud`);
    this.setConnection('connected', `Connected at ${baud_bps} baud`, 'Web Serial port');
    this.updateControls();
    this.startRefreshing();
  }

  private onSerialClosed(link: SerialLink, reason: SerialCloseReason, detail?: string): void {
    if (link !== this.link) return;
    this.link = null;
    this.stopRefreshing();
    if (reason === 'unplugged') {
      this.setConnection('lost', 'Sensor disconnected');
      this.showBanner('error', 'The sensor’s serial port went away: it was unplugged, powered off or out of range. Plug it back in, then press Connect sensor.');
    } else if (reason === 'read-error') {
      this.setConnection('lost', 'Reading failed');
      this.showBanner('error', `Reading from the serial port failed (${detail ?? 'unknown error'}). Press Connect sensor to try again.`);
    } else {
      this.setConnection('idle', 'Disconnected', 'Connect a sensor or open a recording.');
    }
    this.updateControls();
  }

  private readonly onOpenClick = (): void => {
    this.el.file.value = '';
    this.el.file.click();
  };

  private readonly onFileChosen = (): void => {
    const file = this.el.file.files?.[0];
    if (file) void this.openRecording(file);
  };

  private async openRecording(file: File): Promise<void> {
    if (!this.coreReady) return;
    this.hideBanner();
    this.stopRecording();
    if (this.link) await this.link.disconnect();
    const stream = this.startSession();
    const player: RecordingPlayer = new RecordingPlayer(stream, {
      onFrame: this.onFrame,
      onSample: (s) => this.showSample(s),
      onEnd: () => this.onRecordingEnd(player),
    });
    this.player = player;
    const what = `${file.name} (${formatBytes(file.size)})`;
    this.setConnection('playing', 'Playing recording', what);
    this.updateControls();
    try {
      await player.connect(file);
    } catch (err) {
      if (this.player !== player) return;
      this.player = null;
      this.setConnection('error', 'Could not open the recording', what);
      this.showBanner('error', `Could not open ${file.name}: ${messageOf(err)}`);
      this.updateControls();
      return;
    }
    this.updateControls();
    this.startRefreshing();
  }

  private onRecordingEnd(player: RecordingPlayer): void {
    if (player !== this.player) return;
    this.stopRefreshing();
    this.setConnection('finished', 'Recording finished');
    this.updateControls();
  }

  /** Stops a replay, if one is running (synchronous). */
  private stopRecording(): void {
    if (!this.player) return;
    this.player.dispose();
    this.player = null;
    this.stopRefreshing();
  }

  private readonly onDisconnectClick = (): void => {
    if (this.player?.isPlaying) {
      this.stopRecording();
      this.setConnection('idle', 'Replay stopped', 'Connect a sensor or open a recording.');
      this.updateControls();
    }
    // the link's onClose sets the state when the port is closed
    void this.link?.disconnect();
  };

  private readonly onPageHide = (): void => {
    this.link?.dispose();
  };

  // ---- frames ----

  /** A new session: a fresh decoder, so the counters describe this source alone. */
  private startSession(): FrameStream {
    this.stream?.dispose();
    this.stream = new FrameStream();
    this.sampleCount = 0;
    this.rate.reset();
    this.lastTime_s = Number.NaN;
    this.panel.setInfo(null);
    this.panel.setEvent('none');
    this.refreshPanel();
    return this.stream;
  }

  /** Every decoded frame; runs per sample, so it allocates nothing for samples. */
  private readonly onFrame = (f: Frame): void => {
    switch (f.type) {
      case 'sample':
      case 'compact':
        this.showSample(f);
        break;
      case 'info':
        this.panel.setInfo(infoOf(f));
        break;
      case 'event': {
        const name = f.kind === 'unknown' ? `event kind ${f.kindCode}` : EVENT_KINDS[f.kind];
        // the value means something only for these kinds (press count, error code, total dropped)
        const counted = f.kind === 'button' || f.kind === 'sensor_fault' || f.kind === 'frames_dropped';
        this.panel.setEvent(`${name}${counted ? ` (${f.value})` : ''} at ${f.t.toFixed(2)} s`);
        break;
      }
    }
  };

  private showSample(s: SampleLike): void {
    for (let i = 0; i < 9; i++) this.shownE123[i] = s.e123[i];
    this.hasSample = true;
    this.sampleCount++;
    this.lastStatus = s.status;
    this.lastTime_s = s.t;
    this.rate.add(s.t);
    this.scene?.setAttitude(this.shownE123);
  }

  private currentStats(): LinkStats {
    // FrameStream.stats is a fresh snapshot each call
    return this.stream ? this.stream.stats : zeroStats();
  }

  // ---- the panel, the banner and the controls ----

  private startRefreshing(): void {
    if (this.refreshTimer === 0) this.refreshTimer = window.setInterval(() => this.refreshPanel(), PANEL_REFRESH_MS);
  }

  private stopRefreshing(): void {
    if (this.refreshTimer !== 0) window.clearInterval(this.refreshTimer);
    this.refreshTimer = 0;
    this.refreshPanel();
  }

  private refreshPanel(): void {
    if (!this.stream) return;
    this.panel.update({
      stats: this.stream.stats,
      samples: this.sampleCount,
      rate_hz: this.rate.rate_hz,
      flags: this.sampleCount > 0 ? statusFlags(this.lastStatus) : null,
      time_s: this.sampleCount > 0 ? this.lastTime_s : Number.NaN,
      progress: this.player ? this.player.progress : null,
    });
  }

  private setConnection(state: ConnectionState, text: string, source?: string): void {
    this.panel.setConnection(state, text, source);
  }

  private showBanner(tone: 'error' | 'info', text: string): void {
    this.el.banner.dataset.tone = tone;
    this.el.bannerText.textContent = text;
    this.el.banner.hidden = false;
  }

  private hideBanner(): void {
    this.el.banner.hidden = true;
  }

  private updateControls(): void {
    const el = this.el;
    el.connect.disabled = !this.serial || !this.coreReady || this.connecting || this.link !== null;
    el.baud.disabled = !this.serial || this.connecting || this.link !== null;
    el.open.disabled = !this.coreReady || this.connecting;
    const replaying = this.player?.isPlaying ?? false;
    el.disconnect.disabled = this.link === null && !replaying;
    el.disconnect.textContent = replaying ? 'Stop replay' : 'Disconnect';
  }

  private explainSerialSupport(): void {
    if (this.serial) return;
    this.el.serialNote.hidden = false;
    this.el.serialNote.textContent = window.isSecureContext
      ? 'This browser cannot open a serial port: it has no Web Serial (Safari and every browser on iPhone and iPad lack it, as do many others). To connect a sensor, use Chrome or Edge on a computer. Recordings open here as well.'
      : 'Connecting a sensor needs Web Serial, which browsers offer only on secure pages. Open this page over https:// or from localhost. Recordings open here as well.';
  }
}

function infoOf(f: InfoFrame): SensorInfo {
  return {
    name: f.name,
    model: f.sensorModel === 'unknown' && f.sensorModelCode !== 0 ? `sensor model ${f.sensorModelCode}` : SENSOR_MODELS[f.sensorModel],
    firmware: f.firmware,
    rate_hz: f.rateHz,
    gyroFs_dps: f.gyroFsDps,
    accelFs_g: f.accelFsG,
  };
}

function zeroStats(): LinkStats {
  return {
    bytes: 0, frames: 0, samples: 0, lost: 0, restarts: 0, crcErrors: 0, resyncs: 0,
    rejects: { oversize: 0, cobs: 0, short: 0, crc: 0, version: 0, unknownType: 0, length: 0 },
    byType: { info: 0, sample: 0, compact: 0, event: 0 },
  };
}

function formatBytes(n: number): string {
  if (n < 1024) return `${n} B`;
  if (n < 1048576) return `${(n / 1024).toFixed(1)} kB`;
  return `${(n / 1048576).toFixed(1)} MB`;
}

function messageOf(err: unknown): string {
  if (err instanceof Error) return err.message || err.name;
  return String(err);
}
