// The Analysis panel's state as the test hook reports it: DOM-free, so Node-side code (the
// benches, the e2e specs) can name it without the page's DOM types.

/** What window.__pitatto.analysis() reports (testHook.ts). */
export interface AnalysisSnapshot {
  state: 'idle' | 'working' | 'done' | 'error';
  /** Id of the analysed session, or null. */
  session: string | null;
  /** From the core's result: bouts, and kept steps over all bouts. */
  bouts: number;
  steps: number;
  /** Step rows in the table, strobe frames built, and lines in the twist plot. */
  rows: number;
  strobeFrames: number;
  plotSeries: number;
  findings: string[];
}
