// Where the replayed attitude is uncertain: once the offline reconstruction of a session with raw
// gyro and accelerometer samples is ready, its 1-sigma inclination uncertainty is computed in a
// Worker (uncertaintyWorker.ts), the stretches over UNCERTAIN_LIMIT_DEG are drawn as a band under
// the scrub bar, and a status line says how sure the attitude is at the frame on screen, and why
// it is not where it is not. Nothing here runs before the first frame or on the UI thread's time.
import { uncertainStretches, type Session, type UncertainStretch } from '../../gyro/index.ts';
import { t } from '../i18n/index.ts';
import type { ReplayController } from './ReplayController.ts';
import type { UncertaintyReply, UncertaintyRequest } from './uncertaintyWorker.ts';
import './uncertainty.css';

/** A stretch is marked where the 1-sigma inclination uncertainty exceeds this, deg. */
export const UNCERTAIN_LIMIT_DEG = 2;
/** Stretches closer than this are one, s. */
const JOIN_S = 0.5;
/** A stretch starting this long after a gap is put down to the gap, s. */
const AFTER_GAP_S = 10;
/** A stretch starting this early in the recording is put down to levelling in motion, s. */
const AT_START_S = 1;

/** none: no raw gyro + accelerometer samples (or no offline reconstruction yet); running; ready; failed. */
export type UncertaintyState = 'none' | 'running' | 'ready' | 'failed';

type Reason = 'replayUncertainGap' | 'replayUncertainStart' | 'replayUncertainMotion';

interface Marked extends UncertainStretch {
  reason: Reason;
}

export class ReplayUncertainty {
  private readonly replay: ReplayController;
  private readonly band = document.createElement('div');
  private readonly line = document.createElement('p');
  private session: Session | null = null;
  private state: UncertaintyState = 'none';
  private sigma: Float32Array | null = null;
  private stretches: Marked[] = [];
  private worker: Worker | null = null;
  /** Counts runs, so a cancelled one never lands. */
  private runs = 0;
  /** What the line shows now (index of the stretch or -1, sigma in tenths of a degree), to rewrite only on change. */
  private shownStretch = -2;
  private shownTenths = -1;

  /** Adds the band under the scrub bar and the status line to the replay bar in `root`. */
  constructor(root: HTMLElement, replay: ReplayController) {
    this.replay = replay;
    this.band.id = 'replay-uncertain-band';
    this.band.className = 'replay-uncertain-band';
    this.band.dataset.state = 'none';
    this.line.id = 'replay-uncertain';
    this.line.className = 'replay-note replay-uncertain';
    this.line.setAttribute('role', 'status');
    this.line.hidden = true;
    (root.querySelector('.replay-scrub') ?? root).append(this.band);
    root.append(this.line);
  }

  /** Follows the replay: a new session cancels the old run; a ready offline reconstruction starts one; the line follows the frame. */
  update(): void {
    const session = this.replay.current;
    if (session !== this.session) {
      this.cancel();
      this.session = session;
    }
    const snap = this.replay.snapshot();
    if (!session || !snap) return;
    if (this.state === 'none' && snap.offline === 'ready') this.start(session);
    if (this.state === 'ready') this.showAt(snap.index);
  }

  /** Rewrites every text (after a language change). */
  relabel(): void {
    this.shownStretch = -2;
    this.drawBand();
    this.update();
  }

  dispose(): void {
    this.cancel();
    this.band.remove();
    this.line.remove();
  }

  private start(session: Session): void {
    const s = session.samples;
    if (!s.gyro_rad_s || !s.accel_m_s2 || s.count < 2) return;
    this.setState('running');
    const run = ++this.runs;
    import('../../gyro/wasm/pitatto_core_bg.wasm?url').then(
      (m) => {
        if (run === this.runs) this.post(session, new URL(m.default, location.href).href);
      },
      (err: unknown) => {
        if (run === this.runs) this.fail(err instanceof Error ? err.message : String(err));
      },
    );
  }

  private post(session: Session, wasmUrl: string): void {
    const s = session.samples;
    const worker = new Worker(new URL('./uncertaintyWorker.ts', import.meta.url), { type: 'module', name: 'pitatto-uncertainty' });
    this.worker = worker;
    worker.onmessage = (ev: MessageEvent<UncertaintyReply>) => {
      if (worker !== this.worker) return;
      const m = ev.data;
      this.stopWorker();
      if (m.type === 'done' && m.inclination_deg.length === s.count) this.done(session, m.inclination_deg, m.gaps);
      else this.fail(m.type === 'error' ? m.message : 'the uncertainty has the wrong length');
    };
    worker.onerror = (ev) => {
      ev.preventDefault();
      if (worker === this.worker) this.fail(ev.message || 'the worker did not load');
    };
    const request: UncertaintyRequest = { type: 'run', t_s: s.t_s, gyro_rad_s: s.gyro_rad_s!, accel_m_s2: s.accel_m_s2!, wasmUrl };
    worker.postMessage(request); // copied: the session keeps its columns
  }

  private done(session: Session, sigma: Float32Array, gaps: number[]): void {
    const t_s = session.samples.t_s;
    const n = t_s.length;
    const rate = (n - 1) / Math.max(1e-9, t_s[n - 1] - t_s[0]);
    this.sigma = sigma;
    this.stretches = uncertainStretches(sigma, UNCERTAIN_LIMIT_DEG, 1, Math.round(JOIN_S * rate)).map((st) => {
      const t0 = t_s[st.from];
      const gap = gaps.some((g) => g <= st.from && t0 - t_s[g] <= AFTER_GAP_S);
      const reason: Reason = gap ? 'replayUncertainGap' : t0 - t_s[0] <= AT_START_S ? 'replayUncertainStart' : 'replayUncertainMotion';
      return { ...st, reason };
    });
    this.setState('ready');
    this.drawBand();
    this.update();
  }

  /** The band: one mark per stretch, placed by device time along the scrub bar. */
  private drawBand(): void {
    const s = this.session?.samples;
    if (!s || this.state !== 'ready') {
      this.band.replaceChildren();
      return;
    }
    const t0 = s.t_s[0];
    const span = Math.max(1e-9, s.t_s[s.count - 1] - t0);
    this.band.replaceChildren(
      ...this.stretches.map((st) => {
        const mark = document.createElement('span');
        const a = s.t_s[st.from] - t0, b = s.t_s[st.to] - t0;
        mark.className = 'replay-uncertain-mark';
        mark.style.left = `${(100 * a) / span}%`;
        mark.style.width = `max(2px, ${(100 * (b - a)) / span}%)`;
        mark.dataset.fromS = a.toFixed(3);
        mark.dataset.toS = b.toFixed(3);
        mark.title = t('replayUncertainMark', { a: a.toFixed(1), b: b.toFixed(1), deg: st.peak.toFixed(1), why: t(st.reason) });
        return mark;
      }),
    );
  }

  /** The status line at frame `index`: rewritten only when its stretch or its tenth of a degree changes. */
  private showAt(index: number): void {
    const sigma = this.sigma;
    if (!sigma || index < 0 || index >= sigma.length) return;
    let at = -1;
    for (let i = 0; i < this.stretches.length; i++) {
      if (index >= this.stretches[i].from && index <= this.stretches[i].to) at = i;
    }
    const tenths = Math.round(10 * sigma[index]);
    if (at === this.shownStretch && tenths === this.shownTenths) return;
    this.shownStretch = at;
    this.shownTenths = tenths;
    const deg = (tenths / 10).toFixed(1);
    const limit = String(UNCERTAIN_LIMIT_DEG);
    let text: string;
    if (at >= 0) text = t('replayUncertainHere', { deg, why: t(this.stretches[at].reason) });
    else {
      const n = this.stretches.length;
      text = t('replayUncertainCalm', { deg }) + (n > 0 ? ` ${t('replayUncertainMarked', { n, limit })}` : ` ${t('replayUncertainNowhere', { limit })}`);
    }
    this.line.dataset.uncertain = String(at >= 0);
    this.line.textContent = text;
    this.line.hidden = false;
  }

  private setState(state: UncertaintyState): void {
    this.state = state;
    this.band.dataset.state = state;
    this.line.hidden = state !== 'ready' && state !== 'failed';
  }

  private fail(problem: string): void {
    console.warn('[replay] uncertainty failed:', problem);
    this.stopWorker();
    this.setState('failed');
    this.line.textContent = t('replayUncertainFailed', { detail: problem });
    this.line.dataset.uncertain = 'false';
  }

  private cancel(): void {
    this.runs++;
    this.stopWorker();
    this.sigma = null;
    this.stretches = [];
    this.shownStretch = -2;
    this.shownTenths = -1;
    this.setState('none');
    this.drawBand();
  }

  private stopWorker(): void {
    this.worker?.terminate();
    this.worker = null;
  }
}

