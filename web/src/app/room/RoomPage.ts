// What the classroom needs from the page (PitattoApp implements it).
import type { ByteLink, LinkEvents, LinkStats } from '../../gyro/index.ts';
import type { Session } from '../../gyro/session/schema.ts';
import type { CameraPreset } from '../../view/index.ts';

/** Sees the bytes of the page's open link, and its end. */
export interface LinkTap {
  chunk(bytes: Uint8Array): void;
  closed(): void;
}

export interface RoomPage {
  linkTap: LinkTap | null;
  connectWith(make: (events: LinkEvents) => ByteLink): Promise<void>;
  linkStats(): LinkStats;
  setCameraPreset(preset: CameraPreset): void;
  openSession(session: Session, at_s?: number): Promise<void>;
  currentReplay(): { session: Session; at_s: number } | null;
}
