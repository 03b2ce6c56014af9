// The plot of the paper's Fig. 8: the angular velocity about the leg's long axis, two bouts
// overlaid, every kept step thin and each bout's mean heavy, lined up at toe-off (seconds) or
// normalised by the stride (percent). uPlot; rebuilt only when the bouts or the alignment change.
import uPlot from 'uplot';
import 'uplot/dist/uPlot.min.css';
import type { BoutCurves, CurveAlign } from './figures.ts';

/** Bout colours: the first compared bout red, the second blue (the legend says which is which). */
export const BOUT_COLORS = ['#d93025', '#1a66d9'] as const;
const STEP_ALPHA = '55';
const CHART_HEIGHT_PX = 220;

export class TwistPlot {
  private readonly root: HTMLElement;
  private chart: uPlot | null = null;
  private readonly resizeObserver: ResizeObserver;
  private lines = 0;

  constructor(root: HTMLElement) {
    this.root = root;
    this.resizeObserver = new ResizeObserver(() => this.resize());
    this.resizeObserver.observe(root);
  }

  /** Series drawn (steps and means of every bout). */
  get seriesCount(): number {
    return this.lines;
  }

  /** Shows the curves of up to two bouts on `grid` (s from toe-off, or % of stride). */
  show(grid: Float64Array, bouts: readonly BoutCurves[], align: CurveAlign, axisLabel: string): void {
    this.chart?.destroy();
    const series: uPlot.Series[] = [{}];
    const data: (Float64Array | number[])[] = [grid];
    bouts.forEach((b, k) => {
      const color = BOUT_COLORS[k % BOUT_COLORS.length];
      for (const s of b.steps) {
        series.push({ stroke: `${color}${STEP_ALPHA}`, width: 1, spanGaps: false });
        data.push(s);
      }
      series.push({ stroke: color, width: 3, spanGaps: false });
      data.push(b.mean);
    });
    this.lines = series.length - 1;
    const unitX = align === 'stride' ? '%' : 's';
    const opts: uPlot.Options = {
      width: this.width(),
      height: CHART_HEIGHT_PX,
      scales: { x: { time: false } },
      legend: { show: false },
      cursor: { show: false },
      axes: [
        { size: 30, values: (_u, ticks) => ticks.map((v) => `${align === 'stride' ? v.toFixed(0) : v.toFixed(1)} ${unitX}`) },
        { size: 50, label: axisLabel, labelSize: 16 },
      ],
      series,
    };
    this.chart = new uPlot(opts, data as uPlot.AlignedData, this.root);
  }

  clear(): void {
    this.chart?.destroy();
    this.chart = null;
    this.lines = 0;
  }

  dispose(): void {
    this.resizeObserver.disconnect();
    this.clear();
  }

  private width(): number {
    return Math.max(200, Math.floor(this.root.getBoundingClientRect().width));
  }

  private resize(): void {
    if (!this.chart) return;
    const width = this.width();
    if (width !== this.chart.width) this.chart.setSize({ width, height: CHART_HEIGHT_PX });
  }
}
