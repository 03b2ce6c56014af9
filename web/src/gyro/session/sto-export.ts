// A session as an OpenSim storage file of IMU orientations, the input OpenSense's IMU placer and
// inverse kinematics read: the header DataRate / DataType=Quaternion / version=3 /
// OpenSimVersion / endheader, then a tab-separated table with a time column and one column per
// IMU whose cells are "w,x,y,z". Pitatto has one sensor, so one column (default tibia_r_imu: a
// right-shank sensor; name the body, e.g. tibia_l_imu, to match the model).
import { quatFromE123Into } from './quat.ts';
import type { Session } from './schema.ts';

export interface StoOptions {
  /** The IMU column, <body>_imu in the OpenSim model (default 'tibia_r_imu'). */
  column?: string;
}

const _q = new Float64Array(4);

/** Sample rate in Hz: the device's nominal rate, else 1 / the median sample interval. */
function rateOf(s: Session): number {
  if (s.meta.sensor && s.meta.sensor.rate_hz > 0) return s.meta.sensor.rate_hz;
  const t = s.samples.t_s;
  if (t.length < 2) return 100;
  const d = new Float64Array(t.length - 1);
  for (let i = 1; i < t.length; i++) d[i - 1] = t[i]! - t[i - 1]!;
  d.sort();
  const mid = d[d.length >> 1]!;
  return mid > 0 ? 1 / mid : 100;
}

/** The session as .sto text; times are device times in s, quaternions sensor to frame, w >= 0. */
export function sessionToSto(s: Session, opts: StoOptions = {}): string {
  const column = opts.column ?? 'tibia_r_imu';
  if (!/^[A-Za-z0-9_]+$/.test(column)) throw new RangeError(`sessionToSto: column '${column}' must be letters, digits and _ (an OpenSim body name + _imu)`);
  const x = s.samples;
  const lines = [
    `DataRate=${rateOf(s).toFixed(6)}`, 'DataType=Quaternion', 'version=3', 'OpenSimVersion=4.5', 'endheader', `time\t${column}`,
  ];
  for (let i = 0; i < x.count; i++) {
    quatFromE123Into(_q, 0, x.e123, 9 * i);
    lines.push(`${x.t_s[i]!.toFixed(6)}\t${_q[0]!.toFixed(9)},${_q[1]!.toFixed(9)},${_q[2]!.toFixed(9)},${_q[3]!.toFixed(9)}`);
  }
  return `${lines.join('\n')}\n`;
}
