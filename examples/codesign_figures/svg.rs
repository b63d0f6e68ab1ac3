//! The three panels of Figure 2 as small standalone SVG files (no plotting library: a few
//! marks, axes and labels each).

use std::fmt::Write;

use crate::{Repetition, Top};

const OPTIMISED: &str = "#d9480f";
const RANDOM: &str = "#1c7ed6";
const HEAD: &str = "#7b2fbe";
const BODY: &str = "#adb5bd";
/// Every segment's fixed connector, mm (the design adds 0-149 mm to each).
const CONNECTOR_MM: f64 = 40.0;

fn open(width: f64, height: f64, title: &str) -> String {
    format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{width}\" height=\"{height}\" viewBox=\"0 0 {width} {height}\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"#fff\"/>\n<text x=\"{}\" y=\"18\" text-anchor=\"middle\" font-size=\"14\">{title}</text>\n",
        width / 2.0
    )
}

/// A linear map from data `[lo, hi]` to pixels `[a, b]`.
fn scale(lo: f64, hi: f64, a: f64, b: f64) -> impl Fn(f64) -> f64 {
    move |v| a + (v - lo) / (hi - lo) * (b - a)
}

/// Round `lo`/`hi` out to multiples of `step`.
fn padded(lo: f64, hi: f64, step: f64) -> (f64, f64) {
    ((lo / step).floor() * step, (hi / step).ceil() * step)
}

fn y_axis(out: &mut String, lo: f64, hi: f64, step: f64, y: &impl Fn(f64) -> f64, x0: f64, x1: f64) {
    let mut v = lo;
    while v <= hi + 1e-9 {
        let py = y(v);
        let _ = writeln!(
            out,
            "<line x1=\"{x0}\" x2=\"{x1}\" y1=\"{py:.1}\" y2=\"{py:.1}\" stroke=\"#e9ecef\"/><text x=\"{}\" y=\"{:.1}\" text-anchor=\"end\">{v:.0}</text>",
            x0 - 4.0,
            py + 4.0
        );
        v += step;
    }
}

/// (a) every optimised and random design's max return per repetition, means as bars.
pub fn fig2a(reps: &[Repetition]) -> String {
    let (w, h, left, top, bottom) = (120.0 + 110.0 * reps.len() as f64, 360.0, 60.0, 40.0, 300.0);
    let values: Vec<f64> = reps
        .iter()
        .flat_map(|r| r.designs.iter().filter(|d| d.kind != "initial").map(|d| d.max_return))
        .collect();
    let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let step = 10f64.powf(((hi - lo).max(1.0) / 5.0).log10().ceil());
    let (lo, hi) = padded(lo, hi, step);
    let y = scale(lo, hi, bottom, top);
    let mut out = open(w, h, "Fig. 2a: max return of optimised and random designs");
    y_axis(&mut out, lo, hi, step, &y, left, w - 10.0);
    for (k, rep) in reps.iter().enumerate() {
        let cx = left + 55.0 + 110.0 * k as f64;
        for (kind, colour, dx) in [("optimised", OPTIMISED, -20.0), ("random", RANDOM, 20.0)] {
            let of_kind: Vec<f64> =
                rep.designs.iter().filter(|d| d.kind == kind).map(|d| d.max_return).collect();
            for (i, v) in of_kind.iter().enumerate() {
                let jitter = (i % 5) as f64 * 3.0 - 6.0;
                let _ = writeln!(
                    out,
                    "<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"3\" fill=\"{colour}\" fill-opacity=\"0.6\"/>",
                    cx + dx + jitter,
                    y(*v)
                );
            }
            let m = snakelab::stats::mean(&of_kind);
            let _ = writeln!(
                out,
                "<line x1=\"{:.1}\" x2=\"{:.1}\" y1=\"{:.1}\" y2=\"{:.1}\" stroke=\"{colour}\" stroke-width=\"3\"/>",
                cx + dx - 14.0,
                cx + dx + 14.0,
                y(m),
                y(m)
            );
        }
        let _ = writeln!(
            out,
            "<text x=\"{cx:.1}\" y=\"{}\" text-anchor=\"middle\">seed {}</text><text x=\"{cx:.1}\" y=\"{}\" text-anchor=\"middle\" font-size=\"10\">p {:.2}</text>",
            bottom + 18.0,
            rep.seed,
            bottom + 32.0,
            rep.comparison.permutation_p
        );
    }
    let _ = writeln!(
        out,
        "<text x=\"{left}\" y=\"{}\" fill=\"{OPTIMISED}\">● optimised (FEAR)</text><text x=\"{}\" y=\"{}\" fill=\"{RANDOM}\">● random</text><text x=\"14\" y=\"{}\" transform=\"rotate(-90 14 {})\" text-anchor=\"middle\">max episodic return</text>",
        h - 10.0,
        left + 140.0,
        h - 10.0,
        (top + bottom) / 2.0,
        (top + bottom) / 2.0
    );
    out + "</svg>\n"
}

/// (b) total length against within-design sd among the top 10, with ρ.
pub fn fig2b(top10: &[Top], rho: f64) -> String {
    let (w, h, left, right, top, bottom) = (420.0, 340.0, 60.0, 400.0, 40.0, 290.0);
    let xs: Vec<f64> = top10.iter().map(|t| t.spread_mm).collect();
    let ys: Vec<f64> = top10.iter().map(|t| t.design.total_length_m * 1000.0).collect();
    let (xlo, xhi) = padded(
        xs.iter().copied().fold(f64::INFINITY, f64::min),
        xs.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        10.0,
    );
    let (ylo, yhi) = padded(
        ys.iter().copied().fold(f64::INFINITY, f64::min),
        ys.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        100.0,
    );
    let (x, y) = (scale(xlo, xhi, left, right), scale(ylo, yhi, bottom, top));
    let mut out = open(w, h, &format!("Fig. 2b: top 10 designs, ρ = {rho:.3}"));
    y_axis(&mut out, ylo, yhi, 100.0, &y, left, right);
    let mut v = xlo;
    while v <= xhi + 1e-9 {
        let _ = writeln!(
            out,
            "<text x=\"{:.1}\" y=\"{}\" text-anchor=\"middle\">{v:.0}</text>",
            x(v),
            bottom + 16.0
        );
        v += 10.0;
    }
    for (t, (px, py)) in top10.iter().zip(xs.iter().zip(&ys)) {
        let colour = if t.design.kind == "optimised" { OPTIMISED } else { RANDOM };
        let _ = writeln!(
            out,
            "<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"5\" fill=\"{colour}\"/>",
            x(*px),
            y(*py)
        );
    }
    let _ = writeln!(
        out,
        "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">within-design sd of the lengths (mm)</text><text x=\"14\" y=\"{}\" transform=\"rotate(-90 14 {})\" text-anchor=\"middle\">sum of the variable lengths (mm)</text>",
        (left + right) / 2.0,
        bottom + 36.0,
        (top + bottom) / 2.0,
        (top + bottom) / 2.0
    );
    out + "</svg>\n"
}

/// (c) the top 10 designs drawn to scale as chains of segments, head (segment 1) purple.
pub fn fig2c(top10: &[Top]) -> String {
    let longest = top10
        .iter()
        .map(|t| t.design.lengths_mm.iter().map(|l| l + CONNECTOR_MM).sum::<f64>())
        .fold(0.0, f64::max);
    let (w, row, left) = (640.0, 34.0, 150.0);
    let h = 50.0 + row * top10.len() as f64;
    let px_per_mm = (w - left - 20.0) / longest.max(1.0);
    let mut out = open(w, h, "Fig. 2c: the top 10 designs to scale (head purple)");
    for (k, t) in top10.iter().enumerate() {
        let cy = 44.0 + row * k as f64;
        let _ = writeln!(
            out,
            "<text x=\"8\" y=\"{:.1}\">#{} seed {} {} {:.0}</text>",
            cy + 4.0,
            k + 1,
            t.seed,
            if t.design.kind == "optimised" { "opt" } else { &t.design.kind[..3] },
            t.design.max_return
        );
        let mut x = left;
        for (s, l) in t.design.lengths_mm.iter().enumerate() {
            let len = (l + CONNECTOR_MM) * px_per_mm;
            let fill = if s == 0 { HEAD } else { BODY };
            let _ = writeln!(
                out,
                "<rect x=\"{x:.1}\" y=\"{:.1}\" width=\"{:.1}\" height=\"12\" rx=\"4\" fill=\"{fill}\" stroke=\"#495057\" stroke-width=\"0.8\"/>",
                cy - 6.0,
                (len - 1.0).max(1.0)
            );
            x += len;
        }
    }
    let _ = writeln!(
        out,
        "<text x=\"{left}\" y=\"{}\" font-size=\"10\">each segment: 40 mm connector + its design length; scale {:.2} px/mm</text>",
        h - 6.0,
        px_per_mm
    );
    out + "</svg>\n"
}
