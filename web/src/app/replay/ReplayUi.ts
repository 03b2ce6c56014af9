// The replay feature's controls, loaded after the page's first frame: the bar of the page's
// ReplayController, the Share dialog, "Save to my library" for a session from a share link, and
// a share link pasted into the address bar of an open page.
import { type Session, SessionStore } from '../../gyro/index.ts';
import { enReplay } from '../i18n/en-replay.ts';
import { addEnglish, onLangChange, t } from '../i18n/index.ts';
import { ReplayBar } from './ReplayBar.ts';
import type { ReplayController, ReplaySnapshot } from './ReplayController.ts';
import { openShareHash } from './shareHash.ts';
import { SharePanel } from './SharePanel.ts';
import { ReplayUncertainty } from './ReplayUncertainty.ts';

/** What the replay feature needs from the page beyond the replay itself. */
export interface ReplayPageHost {
  banner(tone: 'error' | 'info', message: () => string): void;
  /** Replays a session in the main view (a live link is disconnected first). */
  openSession(session: Session): Promise<void>;
  /** A session was saved to the library (the library panel lists it). */
  saved(): void;
}

export class ReplayUi {
  readonly controller: ReplayController;
  private readonly bar: ReplayBar;
  private readonly share: SharePanel;
  private readonly uncertainty: ReplayUncertainty;
  private readonly page: ReplayPageHost;
  /** The session offered for saving, and whether it was saved. */
  private saved = new WeakSet<Session>();
  private readonly offLang: () => void;

  /** The bar of `controller` (the page's) in `root`; a session already open gets its save offer. */
  constructor(root: HTMLElement, controller: ReplayController, page: ReplayPageHost) {
    addEnglish(enReplay);
    this.share = new SharePanel();
    this.page = page;
    this.controller = controller;
    this.bar = new ReplayBar(root, this.controller, {
      share: () => this.openShare(),
      save: () => void this.save(),
      close: () => this.controller.close(),
    });
    // where the attitude is uncertain: under the bar, following it
    this.uncertainty = new ReplayUncertainty(root, this.controller);
    const barChanged = this.controller.onChange;
    this.controller.onChange = () => {
      barChanged?.();
      this.uncertainty.update();
    };
    window.addEventListener('hashchange', this.onHashChange);
    this.offLang = onLangChange(() => {
      this.bar.update();
      this.uncertainty.relabel();
    });
    this.offerSave();
    this.uncertainty.update();
  }

  /** Replays `session` in the main view from `at_s` (device time from its first sample); paused there unless `play`. */
  open(session: Session, at_s?: number, play = true): void {
    this.share.close();
    this.controller.open(session, { at_s, play });
    this.offerSave();
  }

  close(): void {
    this.share.close();
    this.controller.close();
  }

  snapshot(): ReplaySnapshot | null {
    return this.controller.snapshot();
  }

  dispose(): void {
    window.removeEventListener('hashchange', this.onHashChange);
    this.offLang();
    this.uncertainty.dispose();
    this.share.dispose();
  }

  /** A share link pasted into the address bar of an open page. */
  private readonly onHashChange = (): void => {
    void openShareHash(location.hash, { open: (s) => this.page.openSession(s), banner: this.page.banner });
  };

  /** "Save to my library" for a session from a share link (once saved: says so). */
  private offerSave(): void {
    const session = this.controller.current;
    this.bar.setSaveState(session?.meta.source === 'link' ? (this.saved.has(session) ? 'saved' : 'offer') : 'hidden');
  }

  private openShare(): void {
    const session = this.controller.current;
    if (session) void this.share.open(session, this.controller.loopTimes());
  }

  private async save(): Promise<void> {
    const session = this.controller.current;
    if (!session || this.saved.has(session)) return;
    this.bar.setSaveState('saving');
    let store: SessionStore | null = null;
    try {
      store = await SessionStore.open();
      await store.save(session);
      this.saved.add(session);
      if (this.controller.current === session) this.bar.setSaveState('saved');
      this.page.saved();
    } catch (err) {
      const detail = err instanceof Error ? err.message : String(err);
      console.warn('[replay] save failed:', detail);
      if (this.controller.current === session) this.bar.setSaveState('offer');
      this.page.banner('error', () => t('shareSaveFailed', { detail }));
    } finally {
      store?.close();
    }
  }
}
