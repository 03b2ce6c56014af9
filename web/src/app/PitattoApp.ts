// The page's composition root: it makes the parts, wires their events, and loads what the first
// frame does not need (plots, the replay bar, analysis, the library) after it.
import type { LinkStats, Session } from '../gyro/index.ts';
import { AttitudeScene, type CameraPreset } from '../view/index.ts';
import type { AnalysisView } from './analysis/index.ts';
import { Banner } from './Banner.ts';
import { currentLang, initialLang, setLang, t } from './i18n/index.ts';
import type { Sessions } from './library/index.ts';
import { LiveShown, LiveSource, LiveStatus, SourcePicker, findSupport } from './live/index.ts';
import { ProjectorMode } from './ProjectorMode.ts';
import { PageReplay, openShareFragment, openShareHash, shareHashFragment } from './replay/index.ts';
import type { ReplayUi } from './replay/ui.ts';
import type { RoomPage } from './room/RoomPage.ts';
import { SampleView } from './SampleView.ts';
import { SessionControls } from './SessionControls.ts';
import { zeroStats } from './StatusPanel.ts';
import { StatusView } from './StatusView.ts';
import { installTestHook, type PitattoTestHook } from './testHook.ts';
import { installViewControls } from './ViewControls.ts';
import { Viewpoint } from './Viewpoint.ts';

function find<T extends HTMLElement>(id: string): T {
  const el = document.getElementById(id);
  if (!el) throw new Error(`[app] the page has no #${id}`);
  return el as T;
}

/**
 * One source at a time (the LiveSource's link, or the PageReplay's session) feeds the SampleView
 * (through the one Viewpoint into the 3D view and the plots) and the status panel.
 */
export class PitattoApp implements RoomPage {
  readonly live = new LiveSource();
  private readonly view = new SampleView(new Viewpoint());
  private readonly banner = new Banner(find('banner'), () => void this.live.reconnect());
  private readonly status = new StatusView(find('status'), this.view, () => this.stats());
  private readonly shown = new LiveShown(this.live, this.view.viewpoint, () => this.sessions?.recording()?.recording ?? false);
  private readonly replay: PageReplay;
  private readonly controls: SessionControls;
  private readonly hook: PitattoTestHook;
  private picker: SourcePicker | null = null;
  private liveStatus: LiveStatus | null = null;
  private projector: ProjectorMode | null = null;
  private replayUi: ReplayUi | null = null;
  private analysis: AnalysisView | null = null;
  private sessions: Sessions | null = null;
  /** 'session' while a replay is the session on show, else the live link's kind; null before any. */
  private sourceKind: string | null = null;
  private coreReady = false;
  private disposed = false;

  constructor() {
    this.replay = new PageReplay({
      view: this.view, status: this.status, banner: this.banner, viewpoint: this.view.viewpoint,
      beginSession: () => this.beginSession('session', false),
      showing: () => this.sourceKind === 'session',
      openSession: (s) => this.openSession(s),
      changed: () => this.controls.update(),
    });
    const el = (id: string) => find<HTMLButtonElement>(id);
    this.controls = new SessionControls(
      { open: el('open'), file: find('file'), disconnect: el('disconnect'), changeViewpoint: el('change-viewpoint'), resetRegistration: el('reset-registration'), frameLabel: find('frame-label') },
      { live: this.live, view: this.view, replay: this.replay.controller, ready: () => this.coreReady, openFile: (f) => void this.replay.openFile(f) },
    );
    this.controls.follow(() => this.banner.setActionEnabled(this.coreReady && !this.live.busy));
    this.view.onFirst = this.controls.update;
    const v = this.view;
    this.hook = installTestHook({
      stats: () => this.stats() ?? zeroStats(),
      lastE123: () => (v.hasSample ? Array.from(v.rawE123) : null),
      registeredE123: () => (v.hasSample ? Array.from(v.shownE123) : null),
      registered: () => v.viewpoint.registered,
      samples: () => v.count,
      source: () => this.sourceKind,
      plotPoints: () => v.plots?.points ?? 0,
      camera: () => v.scene?.cameraPose() ?? null,
      leg: () => v.scene?.legBoxes() ?? null,
      timing: () => v.timing.snapshot(),
      analysis: () => this.analysis?.snapshot() ?? null,
      replay: () => this.replay.controller.snapshot(),
      recording: () => this.sessions?.recording() ?? null,
      sessions: () => this.sessions?.sessions() ?? [],
      benchRecorder: async (options) => (await import('./library/benchRecorder.ts')).benchRecorder(options),
      liveTrace: (on) => this.shown.keepTrace(on), liveAttitude: () => this.shown.mode,
    });
  }

  /** Draws the first frame (a share link's, when the address has one), loads the decoder, then the rest. */
  async start(): Promise<void> {
    // a share link's decode starts first (no decoder, no worker): it runs while the 3D view is made
    const fragment = shareHashFragment(location.hash);
    const decoded = fragment === null ? null : openShareFragment(fragment);
    decoded?.catch(() => undefined); // openShareHash reports it
    const viewport = find('viewport');
    const controls = document.querySelector<HTMLElement>('section.controls') ?? document.body;
    const legSize = installViewControls(viewport.querySelector<HTMLElement>('.overlay') ?? viewport, controls, () => this.view.scene);
    void setLang(initialLang());
    find('lang').addEventListener('click', () => void setLang(currentLang() === 'en' ? 'ja' : 'en'));
    this.picker = new SourcePicker({ select: find('source-kind'), connect: find('connect'), note: find('serial-note'), root: document }, this.live, findSupport());
    this.liveStatus = new LiveStatus(this.live, this.status, this.banner);
    this.projector = new ProjectorMode(find('projector'));
    this.wireLive();
    window.addEventListener('pagehide', this.onPageHide);
    try {
      this.view.scene = new AttitudeScene(viewport, { legSize });
      this.view.scene.onDrawn = this.view.timing.drawn;
      find('reset-view').addEventListener('click', () => this.view.scene?.resetView());
    } catch (err) {
      console.error('[view] no 3D view:', err);
      find('reset-view').hidden = true;
      this.banner.show('error', () => t('noWebgl'));
    }
    // the link's first frame is drawn before anything else loads
    const c = this.replay.controller;
    if (decoded) await openShareHash(location.hash, { open: (s, paused) => this.openSession(s, 0, !paused), play: (s) => c.current === s && c.play(), banner: (tone, m) => this.banner.show(tone, m) }, decoded);
    try {
      // the link classes come with the decoder: Connect makes its link within the click
      const [decoder, links] = await Promise.all([import('./live/decoder.ts'), import('./live/links.ts')]);
      await decoder.loadCore();
      this.live.setDecoder(() => new decoder.FrameStream());
      this.status.flagsOf = decoder.statusFlags;
      this.picker.setReady(links.LINK_MAKERS);
    } catch (err) {
      console.error('[app] the decoder did not load:', err);
      this.status.setConnection(() => ['error', t('decoderFailed'), undefined]);
      this.banner.show('error', () => t('noDecoder', { detail: err instanceof Error ? err.message || err.name : String(err) }));
      // replay, analysis and the library still work without it
      return this.loadTheRest();
    }
    if (this.disposed) return;
    this.coreReady = true;
    if (this.sourceKind !== 'session') this.status.setConnection(() => ['idle', t('notConnected'), t('idleHint')]);
    this.status.refresh();
    this.controls.update();
    this.view.scene?.render();
    await this.loadTheRest();
  }

  /** Closes the source and frees the decoder and the view. */
  dispose(): void {
    if (this.disposed) return;
    this.disposed = true;
    for (const part of [this.status, this.shown, this.live, this.replay.controller, this.replayUi, this.sessions, this.view.scene, this.analysis, this.view.plots, this.picker, this.liveStatus, this.projector, this.banner]) part?.dispose();
    window.removeEventListener('pagehide', this.onPageHide);
  }

  /** The open link's decoder counters (zero without one). */
  linkStats(): LinkStats {
    return this.live.stats() ?? zeroStats();
  }

  /** Puts the camera at a preset (the classroom teacher's "change everyone's viewpoint"). */
  setCameraPreset(preset: CameraPreset): void {
    this.view.scene?.setCameraPreset(preset);
  }

  /** The session being replayed and the replay's time (from its first sample, s), or null. */
  currentReplay(): { session: Session; at_s: number } | null {
    const c = this.replay.controller;
    const snap = c.snapshot();
    return c.current && snap ? { session: c.current, at_s: snap.t_s } : null;
  }

  /** Replays `session` from `at_s` (device time from its first sample), paused there unless `play`; a live link is disconnected first. */
  async openSession(session: Session, at_s?: number, play = true): Promise<void> {
    await this.live.disconnect();
    this.banner.hide();
    if (this.replayUi) this.replayUi.open(session, at_s, play);
    else this.replay.controller.open(session, { at_s, play });
  }

  /** The counters of the session on show: the live link's, an opened recording's decode, else zero. */
  private stats(): LinkStats | null {
    if (!this.coreReady) return null;
    if (this.sourceKind === 'session') return this.replay.recordingStats() ?? zeroStats();
    return this.live.stats() ?? zeroStats();
  }

  /** A new session on screen; a reconnect of the same link keeps the registration and the plots. */
  private beginSession(kind: string, keep: boolean): void {
    this.sourceKind = kind;
    this.view.begin(keep);
    if (!keep) this.view.viewpoint.reset();
    this.status.begin();
  }

  /** What the view, the plots, the recorder and the status panel do with the live source's events. */
  private wireLive(): void {
    const live = this.live;
    live.on('state', (s) => {
      // a replay stops at once (no await), so a chooser still opens from this click; a live source
      // takes the page's own layout back from a share link's (style.css, body.link-replay)
      if (s.phase === 'connecting') (this.replayUi ?? this.replay.controller).close(), document.body.classList.remove('link-replay');
      else if (s.phase === 'connected') this.beginSession(s.link.kind, s.reconnect);
    });
    live.on('sample', (s) => this.view.show(this.shown.shown(s), live.chunkArrivedAt_ms));
    live.on('decoded', (c) => {
      this.view.timing.decoded(c.arrivedAt_ms, c.decodedAt_ms);
      // the chunk's last attitude goes on screen now, not an animation frame later
      this.view.scene?.present();
    });
    live.on('frame', (f) => this.status.frame(f));
  }

  /** Plots, the replay bar, the Analysis panel and the library: after the first frame, in parallel. */
  private async loadTheRest(): Promise<void> {
    const [plots, ui, analysis, library] = await Promise.all([
      import('./PlotPanel.ts'), import('./replay/ui.ts'), import('./analysis/index.ts'), import('./library/index.ts'), this.view.scene?.enableControls(),
    ]);
    if (this.disposed) return;
    try {
      this.view.plots = new plots.PlotPanel(find('plots'));
    } catch (err) {
      console.error('[plots] no plots:', err);
      find('plots').hidden = true;
    }
    this.replayUi = new ui.ReplayUi(find('replay'), this.replay.controller, {
      banner: (tone, message) => this.banner.show(tone, message),
      openSession: (s) => this.openSession(s),
      saved: () => void this.sessions?.library.refresh(),
    });
    this.analysis = analysis.installAnalysis(find('analysis'), find('analysis-tab'), {
      replay: (session, at_s) => {
        void this.openSession(session, at_s);
        find('viewport').scrollIntoView({ block: 'nearest' });
      },
      currentSession: () => this.replay.controller.current,
    });
    this.controls.follow(() => this.analysis?.refresh());
    this.hook.ready = this.coreReady;
    this.sessions = await library.Sessions.install({
      controls: document.querySelector<HTMLElement>('section.controls') ?? document.body,
      libraryParent: document.body,
      libraryBefore: document.querySelector('footer.foot'),
      notify: (tone, message) => this.banner.show(tone, message),
      live: this.live,
      startDemo: () => this.picker?.connectKind('demo'),
      open: (session) => this.openSession(session),
      recordingChanged: () => this.shown.updateWakeLock(), liveAttitude: () => this.shown.mode,
    });
    if (this.disposed) this.sessions.dispose();
    else this.controls.follow(() => this.sessions?.updateControls());
  }

  private readonly onPageHide = (): void => {
    this.sessions?.pageHide();
    this.live.dispose();
  };
}
