//! The learning curve as a PNG: mean episode score (of the last 100 episodes) against
//! training decisions, with axes, grid lines and numeric tick labels. Pixels are drawn
//! here (lines and a 3x5 digit font); the `png` crate encodes them.

use std::path::Path;

const W: usize = 720;
const H: usize = 420;
const LEFT: usize = 64;
const RIGHT: usize = 16;
const TOP: usize = 16;
const BOTTOM: usize = 40;

type Rgb = [u8; 3];
const BG: Rgb = [255, 255, 255];
const AXIS: Rgb = [40, 40, 40];
const GRID: Rgb = [225, 225, 225];
const LINE: Rgb = [31, 119, 180];
const REF: Rgb = [214, 39, 40];

struct Canvas {
    px: Vec<u8>,
}

impl Canvas {
    fn new() -> Canvas {
        Canvas {
            px: BG.iter().copied().cycle().take(W * H * 3).collect(),
        }
    }

    fn set(&mut self, x: i64, y: i64, c: Rgb) {
        if x >= 0 && y >= 0 && (x as usize) < W && (y as usize) < H {
            let i = (y as usize * W + x as usize) * 3;
            self.px[i..i + 3].copy_from_slice(&c);
        }
    }

    /// A line from (x0, y0) to (x1, y1), `thick` pixels wide (Bresenham).
    fn line(&mut self, (x0, y0): (i64, i64), (x1, y1): (i64, i64), c: Rgb, thick: i64) {
        let (dx, dy) = ((x1 - x0).abs(), -(y1 - y0).abs());
        let (sx, sy) = (if x0 < x1 { 1 } else { -1 }, if y0 < y1 { 1 } else { -1 });
        let (mut x, mut y, mut err) = (x0, y0, dx + dy);
        loop {
            for t in 0..thick {
                self.set(x, y + t, c);
                self.set(x + t, y, c);
            }
            if x == x1 && y == y1 {
                break;
            }
            let e2 = 2 * err;
            if e2 >= dy {
                err += dy;
                x += sx;
            }
            if e2 <= dx {
                err += dx;
                y += sy;
            }
        }
    }

    /// Digits, '.', '-' and 'k' at (x, y), each glyph 3x5 cells of `scale` pixels.
    fn text(&mut self, x: i64, y: i64, s: &str, c: Rgb, scale: i64) {
        for (k, ch) in s.chars().enumerate() {
            let rows = glyph(ch);
            for (r, bits) in rows.iter().enumerate() {
                for col in 0..3 {
                    if bits & (4 >> col) != 0 {
                        for a in 0..scale {
                            for b in 0..scale {
                                self.set(
                                    x + k as i64 * 4 * scale + col * scale + a,
                                    y + r as i64 * scale + b,
                                    c,
                                );
                            }
                        }
                    }
                }
            }
        }
    }
}

fn glyph(c: char) -> [u8; 5] {
    match c {
        '0' => [7, 5, 5, 5, 7],
        '1' => [2, 6, 2, 2, 7],
        '2' => [7, 1, 7, 4, 7],
        '3' => [7, 1, 7, 1, 7],
        '4' => [5, 5, 7, 1, 1],
        '5' => [7, 4, 7, 1, 7],
        '6' => [7, 4, 7, 5, 7],
        '7' => [7, 1, 1, 1, 1],
        '8' => [7, 5, 7, 5, 7],
        '9' => [7, 5, 7, 1, 7],
        '.' => [0, 0, 0, 0, 2],
        '-' => [0, 0, 7, 0, 0],
        'k' => [4, 5, 6, 5, 5],
        _ => [0; 5],
    }
}

/// A round step for about `n` ticks over `span`.
fn nice_step(span: f64, n: f64) -> f64 {
    let raw = (span / n).max(1e-12);
    let mag = 10f64.powf(raw.log10().floor());
    let f = raw / mag;
    mag * if f <= 1.0 {
        1.0
    } else if f <= 2.0 {
        2.0
    } else if f <= 5.0 {
        5.0
    } else {
        10.0
    }
}

fn label(v: f64, step: f64) -> String {
    if v.abs() >= 10_000.0 && step >= 1000.0 {
        format!("{}k", (v / 1000.0).round())
    } else if step >= 1.0 {
        format!("{}", v.round())
    } else {
        format!("{v:.2}")
    }
}

/// Draws `points` (decisions, mean score) and, if given, a horizontal reference line (a
/// baseline's score), and writes the PNG to `path`.
pub fn learning_curve(
    points: &[(f64, f64)],
    reference: Option<f64>,
    path: &Path,
) -> Result<(), String> {
    let mut c = Canvas::new();
    let xmax = points.iter().map(|p| p.0).fold(1.0, f64::max);
    let ys = points.iter().map(|p| p.1).chain(reference);
    let (mut ymin, mut ymax) = ys.fold((f64::MAX, f64::MIN), |(a, b), y| (a.min(y), b.max(y)));
    if ymin > ymax {
        (ymin, ymax) = (0.0, 1.0);
    }
    if ymax - ymin < 1e-9 {
        ymax = ymin + 1.0;
    }
    let ystep = nice_step(ymax - ymin, 6.0);
    let (ymin, ymax) = (
        (ymin / ystep).floor() * ystep,
        (ymax / ystep).ceil() * ystep,
    );
    let xstep = nice_step(xmax, 6.0);
    let pw = (W - LEFT - RIGHT) as f64;
    let ph = (H - TOP - BOTTOM) as f64;
    let px = |x: f64| (LEFT as f64 + x / xmax * pw).round() as i64;
    let py = |y: f64| (TOP as f64 + (ymax - y) / (ymax - ymin) * ph).round() as i64;
    let (x0, x1, y0, y1) = (
        LEFT as i64,
        (W - RIGHT) as i64,
        TOP as i64,
        (H - BOTTOM) as i64,
    );
    let mut y = ymin;
    while y <= ymax + ystep * 1e-6 {
        c.line((x0, py(y)), (x1, py(y)), GRID, 1);
        let l = label(y, ystep);
        c.text(x0 - 8 - l.len() as i64 * 8, py(y) - 5, &l, AXIS, 2);
        y += ystep;
    }
    let mut x = 0.0;
    while x <= xmax + xstep * 1e-6 {
        c.line((px(x), y0), (px(x), y1), GRID, 1);
        let l = label(x, xstep);
        c.text(px(x) - l.len() as i64 * 4, y1 + 10, &l, AXIS, 2);
        x += xstep;
    }
    c.line((x0, y1), (x1, y1), AXIS, 1);
    c.line((x0, y0), (x0, y1), AXIS, 1);
    if let Some(r) = reference {
        let mut x = x0;
        while x < x1 {
            c.line((x, py(r)), ((x + 6).min(x1), py(r)), REF, 2);
            x += 12;
        }
    }
    for w in points.windows(2) {
        c.line((px(w[0].0), py(w[0].1)), (px(w[1].0), py(w[1].1)), LINE, 2);
    }
    if let [only] = points {
        c.line((px(only.0), py(only.1)), (px(only.0), py(only.1)), LINE, 3);
    }
    let mut bytes = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut bytes, W as u32, H as u32);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut w = enc.write_header().map_err(|e| e.to_string())?;
        w.write_image_data(&c.px).map_err(|e| e.to_string())?;
    }
    crate::policy::write_atomic(path, &bytes)
}

/// The learning curve a training run's CSV (`NAME.csv`, as `clipsx train` writes it) holds:
/// (decisions, mean score) per row, read by the `steps` and `mean_score` columns.
pub fn curve_from_csv(text: &str) -> Result<Vec<(f64, f64)>, String> {
    let mut lines = text.lines().filter(|l| !l.trim().is_empty());
    let header: Vec<&str> = lines
        .next()
        .ok_or("the file is empty")?
        .split(',')
        .map(str::trim)
        .collect();
    let column = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .ok_or(format!("no column '{name}' in the header"))
    };
    let (steps, score) = (column("steps")?, column("mean_score")?);
    lines
        .enumerate()
        .map(|(i, line)| {
            let fields: Vec<&str> = line.split(',').map(str::trim).collect();
            let number = |k: usize| -> Result<f64, String> {
                fields
                    .get(k)
                    .and_then(|f| f.parse::<f64>().ok())
                    .ok_or(format!("row {}: no number in column {}", i + 2, k + 1))
            };
            Ok((number(steps)?, number(score)?))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_the_curve_of_a_training_csv_by_its_column_names() {
        let csv = "episodes,steps,mean_score\n3,100,1.5\n7,200,2.25\n";
        assert_eq!(
            curve_from_csv(csv).unwrap(),
            vec![(100.0, 1.5), (200.0, 2.25)]
        );
        assert_eq!(
            curve_from_csv("steps,score\n1,2\n").unwrap_err(),
            "no column 'mean_score' in the header"
        );
        assert_eq!(
            curve_from_csv("steps,mean_score\n1,x\n").unwrap_err(),
            "row 2: no number in column 2"
        );
        assert!(curve_from_csv("").is_err());
    }

    #[test]
    fn writes_a_png_with_the_curve_drawn() {
        let path = std::env::temp_dir().join(format!("clipsx-plot-{}.png", std::process::id()));
        let pts: Vec<(f64, f64)> = (0..50).map(|i| (i as f64 * 100.0, i as f64)).collect();
        learning_curve(&pts, Some(20.0), &path).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
        let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
        let mut reader = decoder.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!((info.width, info.height), (W as u32, H as u32));
        let count = |c: Rgb| buf.chunks(3).filter(|p| *p == c).count();
        assert!(count(LINE) > 500, "the curve is drawn");
        assert!(count(REF) > 200, "the reference line is drawn");
        std::fs::remove_file(&path).ok();
        // Nothing to plot is still a picture, not a panic.
        learning_curve(&[], None, &path).unwrap();
        std::fs::remove_file(&path).ok();
    }

    #[test]
    fn ticks_are_round() {
        assert_eq!(nice_step(470.0, 6.0), 100.0);
        assert_eq!(nice_step(0.9, 6.0), 0.2);
        assert_eq!(label(20000.0, 5000.0), "20k");
    }
}
