//! SVG figures with plotters (SVG backend, DejaVu Sans bundled through the `dejavu` crate, so
//! no system font library is needed). Log axes are drawn as linear axes in log10 coordinates with
//! `10ᵏ` tick labels, so one chart routine serves every combination.
//!
//! Why plotters and not Matplotlib drawing the exported CSVs: `docs --check` must reproduce
//! every figure byte for byte from the Rust build alone on a fresh machine (Matplotlib's SVG
//! changes with its version, its fonts and its backend settings, and would put a Python plotting
//! stack into the docs check), and what the figures needed beyond plotters is small and local
//! here: a canvas three times larger shown through the viewBox (sub-pixel curves), labels'
//! sub- and superscripts as `<tspan>`s ([`typeset`]), a field as one raster image ([`raster`]).
//! Every figure's data is written beside it as a tidy CSV for anyone who prefers to replot.

use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::colors::colormaps::ViridisRGB;

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Style {
    Solid,
    Dashed,
    Points,
    Squares,
    /// Filled triangles: the nonlinear finite-Delta model's symbols.
    Triangles,
}

/// One curve or point set.
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub style: Style,
    pub color: RGBColor,
}

impl Series {
    pub fn new(
        label: impl Into<String>,
        points: Vec<(f64, f64)>,
        style: Style,
        color: RGBColor,
    ) -> Series {
        Series {
            label: label.into(),
            points,
            style,
            color,
        }
    }
}

/// Where the legend goes (chosen per figure to stay off the data).
pub type Legend = SeriesLabelPosition;

/// A 2-D line chart.
pub struct Chart {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub log_x: bool,
    pub log_y: bool,
    pub series: Vec<Series>,
    pub legend: Legend,
    /// Text at data coordinates (the paper's numbered states, for instance), drawn just above
    /// and right of the point.
    pub notes: Vec<(f64, f64, String)>,
}

/// Every axis of every figure is nondimensional (the paper's scalings): said on the axis.
fn axis(label: &str) -> String {
    format!("{} (nondimensional)", symbols(label))
}

pub const BLUE_: RGBColor = RGBColor(31, 119, 180);
pub const ORANGE_: RGBColor = RGBColor(255, 127, 14);
pub const GREEN_: RGBColor = RGBColor(44, 160, 44);
pub const RED_: RGBColor = RGBColor(214, 39, 40);
pub const PURPLE_: RGBColor = RGBColor(148, 103, 189);
pub const GREY_: RGBColor = RGBColor(110, 110, 110);

/// Register the bundled font once.
pub fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            dejavu::sans::regular(),
        );
    });
}

/// The drawing scale: plotters' SVG backend writes whole-pixel coordinates, so the charts are
/// drawn on a canvas S times larger and shown at the nominal size through the SVG's viewBox
/// (curves without stair-steps); every pixel size below is multiplied by S.
const S: u32 = 3;

fn px(v: i32) -> i32 {
    v * S as i32
}

fn pt(v: f64) -> f64 {
    v * S as f64
}

/// Show the S-times canvas at its nominal size.
fn nominal(svg: String, w: u32, h: u32) -> String {
    let big = format!(
        "width=\"{}\" height=\"{}\" viewBox=\"0 0 {} {}\"",
        w * S,
        h * S,
        w * S,
        h * S
    );
    let small = format!(
        "width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {} {}\"",
        w * S,
        h * S
    );
    typeset(&svg.replacen(&big, &small, 1))
}

/// Subscripts and superscripts in the SVG's text as the paper writes them, from the ASCII of
/// the labels: `t_p`, `p̄_ud`, `Re_*`, `E_sh^k` (a run of letters, digits or `*` after `_`),
/// `σ^(-1/2)`, `ε^-2`, `π^2` (after `^` a parenthesized group, parentheses dropped, or a signed
/// run), `v0` as v with a subscript 0 and `y_hat` as ŷ. Plotters writes each label as plain
/// text; the scripts are `<tspan>`s smaller by 0.7 and moved by `dy` in user units (every
/// renderer honours `dy`; `baseline-shift` is not supported everywhere), and the text after
/// a script is a `<tspan>` moved back, so the rest of the label stays on its baseline.
fn typeset(svg: &str) -> String {
    let mut out = String::with_capacity(svg.len() + svg.len() / 8);
    let mut rest = svg;
    while let Some(start) = rest.find("<text") {
        let Some(open_end) = rest[start..].find('>').map(|i| start + i + 1) else {
            break;
        };
        let Some(close) = rest[open_end..].find("</text>").map(|i| open_end + i) else {
            break;
        };
        let size = attribute(&rest[start..open_end], "font-size").unwrap_or(16.0);
        out.push_str(&rest[..open_end]);
        // Plotters puts the label between newlines: they stay outside the tspans (inside a
        // preserved one a newline would be a space and move the centred label).
        let text = &rest[open_end..close];
        let body = text.trim();
        let lead = &text[..text.len() - text.trim_start().len()];
        let trail = &text[text.trim_end().len()..];
        out.push_str(lead);
        out.push_str(&scripts(body, size));
        out.push_str(trail);
        rest = &rest[close..];
    }
    out.push_str(rest);
    out
}

/// The text of one label with its scripts as `<tspan>`s (see [`typeset`]), at font size `size`.
fn scripts(text: &str, size: f64) -> String {
    let text = text.replace("y_hat", "\u{177}").replace("v0", "v_0");
    let chars: Vec<char> = text.chars().collect();
    // The label as pieces at their heights: 0 the baseline, then down (sub) or up (sup).
    let (sub, sup) = (0.25 * size, -0.4 * size);
    let mut pieces: Vec<(String, f64)> = vec![(String::new(), 0.0)];
    let is_run = |c: char| c.is_ascii_alphanumeric() || c == '*';
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        let after_symbol = i > 0 && !chars[i - 1].is_whitespace();
        let script = if c == '_' && after_symbol && chars.get(i + 1).is_some_and(|&n| is_run(n)) {
            let end = (i + 1..chars.len())
                .find(|&k| !is_run(chars[k]))
                .unwrap_or(chars.len());
            Some((chars[i + 1..end].iter().collect::<String>(), end, sub))
        } else if c == '^' && after_symbol && chars.get(i + 1) == Some(&'(') {
            (i + 2..chars.len())
                .find(|&k| chars[k] == ')')
                .map(|k| (chars[i + 2..k].iter().collect::<String>(), k + 1, sup))
        } else if c == '^' && after_symbol {
            let from = if matches!(chars.get(i + 1), Some('-' | '+')) {
                i + 2
            } else {
                i + 1
            };
            let end = (from..chars.len())
                .find(|&k| !is_run(chars[k]))
                .unwrap_or(chars.len());
            (end > from).then(|| (chars[i + 1..end].iter().collect::<String>(), end, sup))
        } else {
            None
        };
        match script {
            Some((body, end, height)) => {
                pieces.push((body.replace('-', "\u{2212}"), height));
                pieces.push((String::new(), 0.0));
                i = end;
            }
            None => {
                pieces.last_mut().expect("one piece").0.push(c);
                i += 1;
            }
        }
    }
    let mut out = String::new();
    let mut at = 0.0;
    for (k, (body, height)) in pieces.iter().enumerate() {
        if body.is_empty() {
            continue;
        }
        if k == 0 {
            out.push_str(body);
        } else {
            let size_attr = if *height == 0.0 {
                String::new()
            } else {
                format!(" font-size=\"{:.2}\"", 0.7 * size)
            };
            // xml:space="preserve": renderers strip a space at the start of a tspan (rsvg
            // read "t_p (L_y = 2)" as "tp(Ly= 2)", and collapsed a no-break space too).
            out.push_str(&format!(
                "<tspan xml:space=\"preserve\" dy=\"{:.2}\"{size_attr}>{body}</tspan>",
                height - at
            ));
        }
        at = *height;
    }
    out
}

/// The paper's symbols for the ASCII names used in titles, axes and legends: Greek letters
/// and the overbar of the mean pressure (`lambda` -> λ, `sigma` -> σ, `omega` -> ω, `Delta` ->
/// Δ, `pbar` -> p̄, `pi` -> π, `iota` -> ι, `eps` -> ε), whole words only; subscripts such as
/// `L_y` are set by [`typeset`].
pub fn symbols(text: &str) -> String {
    const MAP: [(&str, &str); 11] = [
        ("lambda", "λ"),
        ("sigma", "σ"),
        ("omega", "ω"),
        ("Delta", "Δ"),
        ("delta", "δ"),
        ("pbar", "p̄"),
        ("iota", "ι"),
        ("eps", "ε"),
        ("gamma", "γ"),
        ("pi", "π"),
        ("beta", "β"),
    ];
    let mut out = String::new();
    let mut word = String::new();
    // A word joined to another by a hyphen is part of an equation label (eq.
    // sigma-tp-analytic, omega-1st-mode-N2) and keeps its letters.
    let flush = |word: &mut String, out: &mut String, hyphenated: bool| {
        let w = MAP
            .iter()
            .find(|(a, _)| !hyphenated && *a == word.as_str())
            .map_or(word.as_str(), |(_, b)| b);
        out.push_str(w);
        word.clear();
    };
    let mut before = ' ';
    for ch in text.chars() {
        if ch.is_ascii_alphabetic() {
            if word.is_empty() {
                before = out.chars().last().unwrap_or(' ');
            }
            word.push(ch);
        } else {
            flush(&mut word, &mut out, before == '-' || ch == '-');
            out.push(ch);
        }
    }
    flush(&mut word, &mut out, before == '-');
    out
}

/// A chart's data as one tidy CSV table: `series,x,y`, one row per point.
pub fn csv(chart: &Chart) -> String {
    let mut out = String::from("series,x,y\n");
    for s in &chart.series {
        let name = if s.label.is_empty() {
            "(unlabelled)"
        } else {
            s.label.as_str()
        };
        let name = if name.contains(',') || name.contains('"') {
            format!("\"{}\"", name.replace('"', "\"\""))
        } else {
            name.to_string()
        };
        for (x, y) in &s.points {
            out.push_str(&format!("{name},{x:e},{y:e}\n"));
        }
    }
    out
}

/// A field map's data as one tidy CSV table: `x,y,value` at the cell centres (empty value
/// outside the fluid).
pub fn field_csv(f: &FieldMap) -> String {
    let mut out = String::from("x,y,value\n");
    let (dx, dy) = (f.lx / f.nx as f64, f.ly / f.ny as f64);
    for j in 0..f.ny {
        for i in 0..f.nx {
            let v = f.values[j * f.nx + i];
            let (x, y) = ((i as f64 + 0.5) * dx, -f.ly / 2.0 + (j as f64 + 0.5) * dy);
            if v.is_finite() {
                out.push_str(&format!("{x:e},{y:e},{v:e}\n"));
            } else {
                out.push_str(&format!("{x:e},{y:e},\n"));
            }
        }
    }
    out
}

fn tx(log: bool, v: f64) -> f64 {
    if log {
        v.log10()
    } else {
        v
    }
}

fn range(values: impl Iterator<Item = f64>, log: bool) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !(lo.is_finite() && hi.is_finite()) {
        return (0.0, 1.0);
    }
    if log {
        (lo.floor(), hi.ceil().max(lo.floor() + 1.0))
    } else {
        let pad = 0.05 * (hi - lo).max(1e-12 * hi.abs().max(1.0));
        (lo - pad, hi + pad)
    }
}

fn tick(log: bool, v: f64) -> String {
    if log {
        // Powers of ten as the paper writes them: 10⁻³ (Unicode superscripts).
        let sup: String = (v.round() as i64)
            .to_string()
            .chars()
            .map(|c| match c {
                '-' => '⁻',
                '0' => '⁰',
                '1' => '¹',
                '2' => '²',
                '3' => '³',
                '4' => '⁴',
                '5' => '⁵',
                '6' => '⁶',
                '7' => '⁷',
                '8' => '⁸',
                _ => '⁹',
            })
            .collect();
        format!("10{sup}")
    } else {
        let a = v.abs();
        if a != 0.0 && !(1e-3..1e4).contains(&a) {
            format!("{v:.1e}")
        } else {
            let s = format!("{v:.4}");
            let s = s.trim_end_matches('0').trim_end_matches('.');
            if s == "-0" {
                "0".into()
            } else {
                s.to_string()
            }
        }
    }
}

/// Render a chart as SVG (640 x 440, drawn at S times that and shown through the viewBox).
pub fn render(chart: &Chart) -> String {
    register_font();
    let mut svg = String::new();
    let (title, x_label, y_label) = (
        symbols(&chart.title),
        axis(&chart.x_label),
        axis(&chart.y_label),
    );
    {
        let root = SVGBackend::with_string(&mut svg, (640 * S, 440 * S)).into_drawing_area();
        let _ = root.fill(&WHITE);
        let pts: Vec<(f64, f64)> = chart
            .series
            .iter()
            .flat_map(|s| s.points.iter())
            .filter(|(x, y)| (!chart.log_x || *x > 0.0) && (!chart.log_y || *y > 0.0))
            .map(|&(x, y)| (tx(chart.log_x, x), tx(chart.log_y, y)))
            .collect();
        let (x0, x1) = range(pts.iter().map(|p| p.0), chart.log_x);
        let (y0, y1) = range(pts.iter().map(|p| p.1), chart.log_y);
        let mut c = match ChartBuilder::on(&root)
            .caption(&title, ("sans-serif", pt(18.0)))
            .margin(px(12))
            .x_label_area_size(px(42))
            .y_label_area_size(px(70))
            .build_cartesian_2d(x0..x1, y0..y1)
        {
            Ok(c) => c,
            Err(_) => return svg_placeholder(&chart.title),
        };
        let (lx, ly) = (chart.log_x, chart.log_y);
        let _ = c
            .configure_mesh()
            .x_desc(&x_label)
            .y_desc(&y_label)
            .x_labels(if lx {
                ((x1 - x0) as usize + 1).min(13)
            } else {
                8
            })
            .y_labels(if ly {
                ((y1 - y0) as usize + 1).min(13)
            } else {
                8
            })
            .x_label_formatter(&|v| tick(lx, *v))
            .y_label_formatter(&|v| tick(ly, *v))
            .label_style(("sans-serif", pt(13.0)))
            .axis_desc_style(("sans-serif", pt(15.0)))
            .axis_style(BLACK.stroke_width(S))
            .bold_line_style(BLACK.mix(0.15).stroke_width(S))
            .light_line_style(WHITE.mix(0.0))
            .draw();
        for s in &chart.series {
            let data: Vec<(f64, f64)> = s
                .points
                .iter()
                .filter(|(x, y)| {
                    x.is_finite() && y.is_finite() && (!lx || *x > 0.0) && (!ly || *y > 0.0)
                })
                .map(|&(x, y)| (tx(lx, x), tx(ly, y)))
                .collect();
            let color = s.color;
            let line = move || ShapeStyle::from(&color).stroke_width(2 * S);
            let drawn = match s.style {
                Style::Solid => c.draw_series(LineSeries::new(data, line())),
                Style::Dashed => c.draw_series(DashedLineSeries::new(data, px(8), px(5), line())),
                Style::Points => {
                    c.draw_series(data.into_iter().map(move |p| Circle::new(p, px(4), line())))
                }
                // A closed path, not a Rectangle: plotters' SVG backend writes rectangles without
                // their stroke width, so on the 3x canvas they came out a third as thick (and
                // looked empty beside the other markers).
                Style::Squares => c.draw_series(data.into_iter().map(move |p| {
                    EmptyElement::at(p) + PathElement::new(square((0, 0), px(4)), line())
                })),
                Style::Triangles => c.draw_series(data.into_iter().map(move |p| {
                    TriangleMarker::new(p, px(5), ShapeStyle::from(&color).filled())
                })),
            };
            if let Ok(d) = drawn {
                if !s.label.is_empty() {
                    let st = s.style;
                    // The legend shows each series as it is drawn: a dashed line for a dashed
                    // curve, the marker for points.
                    d.label(symbols(&s.label)).legend(move |(x, y)| match st {
                        Style::Points => Circle::new((x + px(10), y), px(4), line()).into_dyn(),
                        Style::Squares => {
                            PathElement::new(square((x + px(10), y), px(4)), line()).into_dyn()
                        }
                        Style::Triangles => TriangleMarker::new(
                            (x + px(10), y),
                            px(5),
                            ShapeStyle::from(&color).filled(),
                        )
                        .into_dyn(),
                        Style::Dashed => DashedPathElement::new(
                            vec![(x, y), (x + px(22), y)],
                            px(6),
                            px(4),
                            line(),
                        )
                        .into_dyn(),
                        Style::Solid => {
                            PathElement::new(vec![(x, y), (x + px(22), y)], line()).into_dyn()
                        }
                    });
                }
            }
        }
        for (x, y, text) in &chart.notes {
            let at = (tx(lx, *x), tx(ly, *y));
            let _ = c.draw_series(std::iter::once(
                EmptyElement::at(at)
                    + Text::new(
                        text.clone(),
                        (px(7), px(-22)),
                        ("sans-serif", pt(14.0)).into_font().color(&BLACK),
                    ),
            ));
        }
        let _ = c
            .configure_series_labels()
            .position(chart.legend.clone())
            .margin(px(8))
            .legend_area_size(px(30))
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK.mix(0.4))
            .label_font(("sans-serif", pt(13.0)))
            .draw();
        let _ = root.present();
    }
    nominal(svg, 640, 440)
}

/// The closed outline of a square of half-side `h` about `c` (backend coordinates).
fn square(c: (i32, i32), h: i32) -> Vec<(i32, i32)> {
    vec![
        (c.0 - h, c.1 - h),
        (c.0 + h, c.1 - h),
        (c.0 + h, c.1 + h),
        (c.0 - h, c.1 + h),
        (c.0 - h, c.1 - h),
    ]
}

fn svg_placeholder(title: &str) -> String {
    format!("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"640\" height=\"60\"><text x=\"10\" y=\"30\">{title}: no data</text></svg>\n")
}

/// A scalar field over the chamber [0, L_x] x [-L_y/2, L_y/2] as a colour map, with optional
/// arrows and the sheet's base shape, and a colour bar: `values` on the regular grid of `nx` x
/// `ny` cells (row j from the bottom, cell centres at ((i + 1/2) L_x/nx, ...)); NaN where the
/// field is not known.
pub struct FieldMap {
    pub title: String,
    pub bar_label: String,
    pub nx: usize,
    pub ny: usize,
    /// The chamber's length (1 in the small-amplitude model, 1 - Delta at finite Delta).
    pub lx: f64,
    pub ly: f64,
    /// The field jumps across y = 0 (the linearized fields: upper and lower strips meeting
    /// there): the picture does not interpolate across it.
    pub jump_at_zero: bool,
    pub values: Vec<f64>,
    pub arrows: Vec<(f64, f64, f64, f64)>,
    pub curve: Vec<(f64, f64)>,
    pub symmetric: bool,
}

/// A diverging colour map (blue, light grey, red: the "coolwarm" end points) for a signed field
/// centred on 0, `t` in [0, 1].
fn diverging(t: f64) -> RGBColor {
    let t = t.clamp(0.0, 1.0);
    let (lo, mid, hi) = (
        (59.0, 76.0, 192.0),
        (221.0, 221.0, 221.0),
        (180.0, 4.0, 38.0),
    );
    let mix = |a: (f64, f64, f64), b: (f64, f64, f64), u: f64| {
        RGBColor(
            (a.0 + (b.0 - a.0) * u).round() as u8,
            (a.1 + (b.1 - a.1) * u).round() as u8,
            (a.2 + (b.2 - a.2) * u).round() as u8,
        )
    };
    if t < 0.5 {
        mix(lo, mid, 2.0 * t)
    } else {
        mix(mid, hi, 2.0 * t - 1.0)
    }
}

/// Render a field map as SVG, the chamber to scale (x in [0, L_x], y in [-L_y/2, L_y/2]): a
/// sequential map (viridis) for magnitudes, a diverging one centred on 0 for signed fields
/// (`symmetric`), the colour bar beside the plot with its label; drawn on a canvas S times
/// larger and shown through the viewBox. The cells are one raster image ([`raster`]): smooth,
/// without seams, and the arrows and the sheet drawn over it.
pub fn render_field(f: &FieldMap) -> String {
    register_font();
    // The data area is 260 px wide and 260 L_y high: x and y to the same scale. Plotters sizes
    // the data area from the canvas less the title, margins and label areas, so the canvas
    // height is measured: drawn once, then again taller or shorter by what the data area
    // missed (it was 3% too tall with the title's height guessed).
    let first = render_field_at(f, 0, 52);
    let Some((y, w, h)) = data_area(&first) else {
        return first;
    };
    let missing = ((w * f.ly / f.lx - h) / S as f64).round() as i32;
    render_field_at(f, missing, (y / S as f64).round() as u32)
}

/// The numeric attribute `name` of an SVG element's text `tag` (from its `<` on).
fn attribute(tag: &str, name: &str) -> Option<f64> {
    tag.split(&format!(" {name}=\""))
        .nth(1)?
        .split('"')
        .next()?
        .parse()
        .ok()
}

/// (top, width, height) of the field's image (or images) in an SVG of [`render_field_at`].
fn data_area(svg: &str) -> Option<(f64, f64, f64)> {
    let (mut top, mut bottom, mut width) = (f64::INFINITY, f64::NEG_INFINITY, 0.0f64);
    for tag in svg.split("<image").skip(1) {
        let end = tag.find('>').unwrap_or(tag.len());
        let attr = |name: &str| attribute(&tag[..end], name);
        let (y, h) = (attr("y")?, attr("height")?);
        top = top.min(y);
        bottom = bottom.max(y + h);
        width = width.max(attr("width")?);
    }
    top.is_finite().then_some((top, width, bottom - top))
}

/// [`render_field`] on a canvas `extra` nominal pixels taller than the first guess, the colour
/// bar from `bar_top` (the data area's top, measured) down to the x axis.
fn render_field_at(f: &FieldMap, extra: i32, bar_top: u32) -> String {
    let mut svg = String::new();
    let (data_w, data_h) = (260.0 * f.lx, 260.0 * f.ly);
    // top: the title and 12 px between it and the top tick label of the y axis (which reaches
    // above the data area by half its height: with plotters' caption they overlapped).
    let (left, bottom, top, bar_w) = (56u32, 44u32, 52u32, 110u32);
    let w = left + data_w as u32 + 16 + bar_w;
    let h = (top as i32 + data_h as i32 + bottom as i32 + extra).max(1) as u32;
    let (title, bar_label) = (symbols(&f.title), symbols(&f.bar_label));
    let cells: Vec<Option<RGBColor>>;
    {
        let root = SVGBackend::with_string(&mut svg, (w * S, h * S)).into_drawing_area();
        let _ = root.fill(&WHITE);
        let (main, bar) = root.split_horizontally(((w - bar_w) * S) as i32);
        let (mut lo, mut hi) = f
            .values
            .iter()
            .filter(|v| v.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            });
        if f.symmetric {
            let m = lo.abs().max(hi.abs());
            lo = -m;
            hi = m;
        }
        if hi.is_nan() || lo.is_nan() || hi <= lo {
            hi = lo + 1.0;
        }
        let color = |v: f64| -> RGBColor {
            if f.symmetric {
                diverging((v - lo) / (hi - lo))
            } else {
                ViridisRGB::get_color_normalized(v, lo, hi)
            }
        };
        let main = match main
            .margin(px(8), 0, 0, 0)
            .titled(&title, ("sans-serif", pt(16.0)))
        {
            Ok(m) => m,
            Err(_) => return svg_placeholder(&f.title),
        };
        let mut c = match ChartBuilder::on(&main)
            .margin_top(px(12))
            .margin_right(px(16))
            .x_label_area_size(px(bottom as i32))
            .y_label_area_size(px(left as i32))
            .build_cartesian_2d(0.0..f.lx, -f.ly / 2.0..f.ly / 2.0)
        {
            Ok(c) => c,
            Err(_) => return svg_placeholder(&f.title),
        };
        let _ = c
            .configure_mesh()
            .x_desc("x (nondimensional)")
            .y_desc("y (nondimensional)")
            .disable_mesh()
            .axis_style(BLACK.stroke_width(S))
            .label_style(("sans-serif", pt(13.0)))
            .axis_desc_style(("sans-serif", pt(15.0)))
            .draw();
        // The field itself: a placeholder rectangle over the data area, replaced below by one
        // raster image of the cells (see `raster`).
        let _ = c.draw_series(std::iter::once(Rectangle::new(
            [(0.0, -f.ly / 2.0), (f.lx, f.ly / 2.0)],
            PLACEHOLDER.filled(),
        )));
        let arrow = if f.symmetric { BLACK } else { WHITE };
        for &(x, y, u, v) in &f.arrows {
            let (x1, y1) = (x + u, y + v);
            let _ = c.draw_series(std::iter::once(PathElement::new(
                vec![(x, y), (x1, y1)],
                arrow.stroke_width(S),
            )));
            // Arrow head: two short strokes back from the tip.
            let (l, a) = ((u * u + v * v).sqrt(), 0.35);
            if l > 0.0 {
                let (ux, uy) = (u / l, v / l);
                let h = 0.3 * l;
                for s in [a, -a] {
                    let (c_, s_) = (
                        f64::cos(std::f64::consts::PI - s),
                        f64::sin(std::f64::consts::PI - s),
                    );
                    let hx = x1 + h * (ux * c_ - uy * s_);
                    let hy = y1 + h * (ux * s_ + uy * c_);
                    let _ = c.draw_series(std::iter::once(PathElement::new(
                        vec![(x1, y1), (hx, hy)],
                        arrow.stroke_width(S),
                    )));
                }
            }
        }
        if !f.curve.is_empty() {
            let _ = c.draw_series(LineSeries::new(f.curve.clone(), BLACK.stroke_width(3 * S)));
        }
        // Colour bar from the data area's top to its bottom, with its label above it (drawn
        // here: as plotters' caption it pushed the bar below the data area's top).
        let label_style = TextStyle::from(("sans-serif", pt(13.0)).into_font()).pos(
            plotters::style::text_anchor::Pos::new(
                plotters::style::text_anchor::HPos::Center,
                plotters::style::text_anchor::VPos::Bottom,
            ),
        );
        let _ = bar.draw_text(
            &bar_label,
            &label_style,
            (px(bar_w as i32 / 2), px(bar_top as i32 - 6)),
        );
        if let Ok(mut b) = ChartBuilder::on(&bar)
            .margin_top(px(bar_top as i32))
            .margin_bottom(px(bottom as i32))
            .margin_left(px(4))
            .margin_right(px(8))
            // The tick labels right of the bar: on its left the bar covered their last digits.
            .right_y_label_area_size(px(62))
            .build_cartesian_2d(0.0..1.0, lo..hi)
        {
            let _ = b
                .configure_mesh()
                .disable_mesh()
                .disable_x_axis()
                .y_labels(6)
                .y_label_formatter(&|v| tick(false, *v))
                .label_style(("sans-serif", pt(11.0)))
                .axis_style(BLACK.stroke_width(S))
                .draw();
            let steps = 128;
            let _ = b.draw_series((0..steps).map(|k| {
                let v0 = lo + (hi - lo) * k as f64 / steps as f64;
                let v1 = lo + (hi - lo) * (k as f64 + 2.0) / steps as f64;
                Rectangle::new(
                    [(0.0, v0), (1.0, v1.min(hi))],
                    color(0.5 * (v0 + v1)).filled(),
                )
            }));
        }
        cells = f
            .values
            .iter()
            .map(|&v| v.is_finite().then(|| color(v)))
            .collect();
        let _ = root.present();
    }
    nominal(raster(&svg, f.nx, f.ny, &cells, f.jump_at_zero), w, h)
}

/// The colour of the placeholder that [`raster`] replaces (no colour map produces it).
const PLACEHOLDER: RGBColor = RGBColor(1, 2, 3);

/// Replace the placeholder rectangle of `svg` by the cells as one image: an `nx` x `ny` PNG
/// (rows from the bottom, as the field's j) stretched over the rectangle.
/// One image, not a rectangle per cell: renderers draw it without seams between cells,
/// interpolate between the cell centres (a smooth field, not blocks), and the file is a tenth of
/// the size. Plotters' SVG backend has no bitmap without the `image` crate; the png crate
/// encodes it.
///
/// With `split` (a field that jumps across y = 0, as the linearized fields do) the lower and
/// upper halves are two images, so that no renderer interpolates across the jump.
fn raster(svg: &str, nx: usize, ny: usize, cells: &[Option<RGBColor>], split: bool) -> String {
    let mark = format!(
        "fill=\"#{:02X}{:02X}{:02X}\"",
        PLACEHOLDER.0, PLACEHOLDER.1, PLACEHOLDER.2
    );
    let Some(at) = svg.find(&mark) else {
        return svg.to_string();
    };
    let start = svg[..at].rfind("<rect").unwrap_or(at);
    let end = svg[at..].find("/>").map_or(at, |k| at + k + 2);
    let attr = |name: &str| attribute(&svg[start..end], name).unwrap_or(0.0);
    // A cell without a value takes a known neighbour's colour (first left, right, below, above;
    // repeated while any is filled): transparent cells showed as white specks where the
    // image's interpolation blended them in. Only the picture: the CSV keeps them NaN.
    let mut cells = cells.to_vec();
    loop {
        let before = cells.iter().filter(|c| c.is_none()).count();
        let last = cells.clone();
        for j in 0..ny {
            for i in 0..nx {
                if last[j * nx + i].is_some() {
                    continue;
                }
                let near = [
                    (i > 0).then(|| j * nx + i - 1),
                    (i + 1 < nx).then(|| j * nx + i + 1),
                    (j > 0).then(|| (j - 1) * nx + i),
                    (j + 1 < ny).then(|| (j + 1) * nx + i),
                ];
                cells[j * nx + i] = near.iter().flatten().find_map(|&k| last[k]);
            }
        }
        let after = cells.iter().filter(|c| c.is_none()).count();
        if after == 0 || after == before {
            break;
        }
    }
    // Rows [from, to) as one image over its share of the rectangle.
    let (x, y, width, height) = (attr("x"), attr("y"), attr("width"), attr("height"));
    let image = |from: usize, to: usize| -> Option<String> {
        let mut rgba = Vec::with_capacity(4 * nx * (to - from));
        for j in (from..to).rev() {
            for i in 0..nx {
                match cells[j * nx + i] {
                    Some(RGBColor(r, g, b)) => rgba.extend_from_slice(&[r, g, b, 255]),
                    None => rgba.extend_from_slice(&[255, 255, 255, 0]),
                }
            }
        }
        let mut png_bytes = Vec::new();
        {
            let mut encoder = png::Encoder::new(&mut png_bytes, nx as u32, (to - from) as u32);
            encoder.set_color(png::ColorType::Rgba);
            encoder.set_depth(png::BitDepth::Eight);
            let mut writer = encoder.write_header().ok()?;
            writer.write_image_data(&rgba).ok()?;
        }
        use base64::Engine;
        let (top, h) = (
            y + height * (ny - to) as f64 / ny as f64,
            height * (to - from) as f64 / ny as f64,
        );
        Some(format!(
            "<image x=\"{x}\" y=\"{top}\" width=\"{width}\" height=\"{h}\" preserveAspectRatio=\"none\" href=\"data:image/png;base64,{}\"/>",
            base64::engine::general_purpose::STANDARD.encode(&png_bytes)
        ))
    };
    let images = if split && ny % 2 == 0 {
        image(ny / 2, ny).and_then(|up| Some(up + &image(0, ny / 2)?))
    } else {
        image(0, ny)
    };
    match images {
        Some(images) => format!("{}{images}{}", &svg[..start], &svg[end..]),
        None => svg.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::{scripts, symbols};

    #[test]
    fn scripts_are_tspans_and_the_rest_returns_to_the_baseline() {
        assert_eq!(
            scripts("t_p (nondimensional)", 10.0),
            "t<tspan xml:space=\"preserve\" dy=\"2.50\" font-size=\"7.00\">p</tspan><tspan xml:space=\"preserve\" dy=\"-2.50\"> (nondimensional)</tspan>"
        );
        // A subscript then a superscript: the second moves from the first's height.
        assert_eq!(
            scripts("E_sh^k", 10.0),
            "E<tspan xml:space=\"preserve\" dy=\"2.50\" font-size=\"7.00\">sh</tspan><tspan xml:space=\"preserve\" dy=\"-6.50\" font-size=\"7.00\">k</tspan>"
        );
        assert_eq!(
            scripts("σ^(-1/2) &lt; 0.1", 10.0),
            "σ<tspan xml:space=\"preserve\" dy=\"-4.00\" font-size=\"7.00\">\u{2212}1/2</tspan><tspan xml:space=\"preserve\" dy=\"4.00\"> &lt; 0.1</tspan>"
        );
        assert_eq!(scripts("v0 = 0.01 v_cr", 10.0).matches("<tspan").count(), 3);
        assert_eq!(scripts("y_hat(x)", 10.0), "\u{177}(x)");
        // No script after a space or at the end, and text without scripts is left alone.
        assert_eq!(scripts("a _b c^", 10.0), "a _b c^");
        assert_eq!(scripts("peak time against λ", 10.0), "peak time against λ");
    }

    #[test]
    fn symbols_replace_whole_words_but_not_equation_labels() {
        assert_eq!(symbols("sigma t_p against lambda"), "σ t_p against λ");
        assert_eq!(symbols("E / (pi^2 Delta), L_y = 2"), "E / (π^2 Δ), L_y = 2");
        assert_eq!(
            symbols("eq. sigma-tp-analytic, v0 = 0.01"),
            "eq. sigma-tp-analytic, v0 = 0.01"
        );
        assert_eq!(symbols("eq. omega-1st-mode-N2"), "eq. omega-1st-mode-N2");
        assert_eq!(symbols("lambdas"), "lambdas");
    }
}
