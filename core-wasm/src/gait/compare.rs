//! Two bouts compared: difference of means with a Welch (unequal variances) 95 % confidence interval.
use super::{Comparison, GaitBout, GaitParams, Stats};

/// Two-sided 95 % quantiles of Student's t (0.975 point) for 1..=30 degrees of freedom.
const T975: [f64; 30] = [
    12.7062, 4.3027, 3.1824, 2.7764, 2.5706, 2.4469, 2.3646, 2.3060, 2.2622, 2.2281, 2.2010, 2.1788, 2.1604, 2.1448,
    2.1314, 2.1199, 2.1098, 2.1009, 2.0930, 2.0860, 2.0796, 2.0739, 2.0687, 2.0639, 2.0595, 2.0555, 2.0518, 2.0484,
    2.0452, 2.0423,
];

/// The 0.975 quantile of Student's t with `df` (> 0, fractional allowed) degrees of freedom: the table, ln t linear
/// in 1/df between its rows (relative error < 0.2 % from df 3, < 0.05 % from df 7); above 30, the Cornish-Fisher expansion (Abramowitz & Stegun 26.7.5,
/// error < 1e-5). `df` below 1 is taken as 1; infinite df gives the normal quantile.
pub fn t975(df: f64) -> f64 {
    const Z: f64 = 1.959963984540054;
    if df.is_nan() || df < 1.0 {
        return T975[0];
    }
    if df <= 30.0 {
        let lo = df.floor() as usize; // 1..=30
        if lo >= 30 || df == lo as f64 {
            return T975[lo - 1];
        }
        let (a, b) = (lo as f64, (lo + 1) as f64);
        let f = (1.0 / a - 1.0 / df) / (1.0 / a - 1.0 / b);
        return (T975[lo - 1].ln() + f * (T975[lo].ln() - T975[lo - 1].ln())).exp();
    }
    let z = Z;
    let (z2, v) = (z * z, df);
    let g1 = (z2 + 1.0) * z / 4.0;
    let g2 = ((5.0 * z2 + 16.0) * z2 + 3.0) * z / 96.0;
    let g3 = (((3.0 * z2 + 19.0) * z2 + 17.0) * z2 - 15.0) * z / 384.0;
    let g4 = ((((79.0 * z2 + 776.0) * z2 + 1482.0) * z2 - 1920.0) * z2 - 945.0) * z / 92160.0;
    z + g1 / v + g2 / (v * v) + g3 / (v * v * v) + g4 / (v * v * v * v)
}

/// Welch: (mean a - mean b, its 95 % interval). Precondition: a.n >= 2 and b.n >= 2. Both sd 0 gives a zero-width
/// interval.
pub fn welch(a: Stats, b: Stats) -> (f64, [f64; 2]) {
    let diff = a.mean - b.mean;
    let va = a.sd * a.sd / a.n as f64;
    let vb = b.sd * b.sd / b.n as f64;
    let se2 = va + vb;
    if se2 <= 0.0 {
        return (diff, [diff, diff]);
    }
    let df = se2 * se2 / (va * va / (a.n - 1) as f64 + vb * vb / (b.n - 1) as f64);
    let h = t975(df) * se2.sqrt();
    (diff, [diff - h, diff + h])
}

/// The comparison the caller asked for (or of the first two bouts); `None`, with a finding, when it cannot be made.
pub fn choose(p: &GaitParams, bouts: &[GaitBout], findings: &mut Vec<String>) -> Option<Comparison> {
    let (a, b) = match p.compare {
        Some((a, b)) => {
            if a >= bouts.len() || b >= bouts.len() || a == b {
                findings.push(format!(
                    "cannot compare bouts {a} and {b}: there are {} bouts (indices 0..{}), and they must differ",
                    bouts.len(),
                    bouts.len().saturating_sub(1)
                ));
                return None;
            }
            (a, b)
        }
        None if bouts.len() >= 2 => (0, 1),
        None => return None,
    };
    let (ba, bb) = (&bouts[a], &bouts[b]);
    if ba.twist_deg.n < 2 || bb.twist_deg.n < 2 {
        findings.push(format!("cannot compare bouts {a} and {b}: each needs at least 2 measured steps"));
        return None;
    }
    let (twist_diff_deg, twist_ci) = welch(ba.twist_deg, bb.twist_deg);
    let (swing_diff_deg, swing_ci) = welch(ba.swing_range_deg, bb.swing_range_deg);
    Some(Comparison {
        a,
        b,
        twist_diff_deg,
        twist_diff_ci95_deg: twist_ci,
        swing_diff_deg,
        swing_diff_ci95_deg: swing_ci,
        distinct: twist_ci[0] > 0.0 || twist_ci[1] < 0.0,
    })
}
