// Opening a `#share=…` link: decode it (the codec bounds the fragment's length and what it
// inflates) and replay it at once, or say why it cannot be opened. A damaged or hostile link
// shows a banner and changes nothing. Small and static: a share link's first frame needs it.
import type { Session } from '../../gyro/index.ts';
import { t } from '../i18n/index.ts';
import { openShareFragment, shareHashFragment, type ShareOpening } from './shareFragment.ts';

export { openShareFragment, sessionFromShareFragment, shareHashFragment, type ShareOpening } from './shareFragment.ts';

/** Longest wait for the first frame before the rest of a link is decoded anyway (a hidden tab draws none), ms. */
const FIRST_FRAME_WAIT_MS = 250;

/** What opening a share link needs from the page. */
export interface ShareOpenHost {
  /** Replays `session`; `paused`: shows its first sample, paused (play() starts it). */
  open(session: Session, paused: boolean): void | Promise<void>;
  /** Plays `session` if it is still the one open. Without it, a link is decoded whole before open(). */
  play?(session: Session): void;
  banner(tone: 'error' | 'info', message: () => string): void;
}

/**
 * Opens a `#share=…` hash: replays it and says so, or shows why it cannot be opened. With
 * host.play, the first frame shows the link's first sample as soon as the link is checked, and
 * the rest of its attitude is computed after that frame. `decoded` may be a decode already
 * under way. Returns false when the hash is not a share link.
 */
export async function openShareHash(hash: string, host: ShareOpenHost, decoded?: Promise<ShareOpening>): Promise<boolean> {
  const fragment = shareHashFragment(hash);
  if (fragment === null) return false;
  let opening: ShareOpening;
  try {
    opening = await (decoded ?? openShareFragment(fragment));
  } catch (err) {
    const detail = err instanceof Error ? err.message : String(err);
    console.warn('[replay] share link refused:', detail);
    host.banner('error', () => t('shareBad', { detail }));
    return true;
  }
  const { session } = opening;
  // whoever opens a link came to see it: on a phone the 3D view goes first, above the source
  // controls and the replay bar (style.css, body.link-replay), before its first frame is drawn
  document.body.classList.add('link-replay');
  if (host.play) {
    await host.open(session, true);
    await firstFrame();
    opening.finish();
    host.play(session);
  } else {
    opening.finish();
    await host.open(session, false);
  }
  const d = session.samples.count > 1 ? session.samples.t_s[session.samples.count - 1] - session.samples.t_s[0] : 0;
  host.banner('info', () => t('shareOpened', { name: session.meta.name || t('replayUntitled'), d: d.toFixed(1) }));
  return true;
}

/** After the next animation frame has been drawn (or FIRST_FRAME_WAIT_MS, when none comes). */
function firstFrame(): Promise<void> {
  return new Promise((resolve) => {
    const timer = setTimeout(resolve, FIRST_FRAME_WAIT_MS);
    requestAnimationFrame(() => setTimeout(() => {
      clearTimeout(timer);
      resolve();
    }, 0));
  });
}
