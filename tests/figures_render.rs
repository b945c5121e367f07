//! Every generated figure renders: each `docs/figures/*.svg` is parsed by usvg and
//! drawn by resvg (pure Rust, no system libraries) into a pixmap at its nominal size, and the
//! drawing must put ink on the page: enough non-white pixels that a figure whose data failed to
//! draw (NaN coordinates, an empty series, a placeholder) is caught. Text needs fonts, which
//! this test does not load: it checks the drawing, not the labels. The field maps' colours are
//! one embedded PNG image (two where the field jumps at y = 0): resvg must decode and draw it,
//! so their coloured share of the page is bounded below too.

fn figures() -> Vec<std::path::PathBuf> {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/docs/figures");
    let mut out: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "svg"))
        .collect();
    out.sort();
    out
}

#[test]
fn every_figure_renders_with_ink() {
    let files = figures();
    assert!(files.len() >= 30, "only {} figures", files.len());
    for path in files {
        let data = std::fs::read(&path).unwrap();
        let tree = resvg::usvg::Tree::from_data(&data, &resvg::usvg::Options::default())
            .unwrap_or_else(|e| panic!("{}: does not parse: {e}", path.display()));
        let size = tree.size().to_int_size();
        assert!(
            size.width() >= 300 && size.height() >= 200,
            "{}: nominal size {}x{}",
            path.display(),
            size.width(),
            size.height()
        );
        let mut pixmap = resvg::tiny_skia::Pixmap::new(size.width(), size.height()).unwrap();
        pixmap.fill(resvg::tiny_skia::Color::WHITE);
        resvg::render(
            &tree,
            resvg::tiny_skia::Transform::default(),
            &mut pixmap.as_mut(),
        );
        // The share of the page's pixels that `drawn` accepts.
        let page = (size.width() * size.height()) as f64;
        let share_of = |drawn: &dyn Fn(&resvg::tiny_skia::PremultipliedColorU8) -> bool| {
            pixmap.pixels().iter().filter(|p| drawn(p)).count() as f64 / page
        };
        let share = share_of(&|p| p.red() < 200 || p.green() < 200 || p.blue() < 200);
        // Measured: the line charts put ink on 1.4% (sigma-1st-mode-b) and more of the page
        // (axes, grid, curves), the field maps on up to 59%: the bound is a third of the sparsest.
        assert!(
            share > 0.005,
            "{}: only {:.2}% of the pixels drawn",
            path.display(),
            100.0 * share
        );
        if String::from_utf8_lossy(&data).contains("<image ") {
            // Coloured, not grey: the colour maps' pixels (axes, text, arrows are grey, black
            // or white; the diverging map's centre is grey and not counted).
            let share = share_of(&|p| {
                let (r, g, b) = (p.red() as i32, p.green() as i32, p.blue() as i32);
                (r - g).abs() + (g - b).abs() + (r - b).abs() > 60
            });
            // Measured: 24% (pressure-1st-mode, the most grey) to 58% of the page; without the
            // image (a renderer that skipped it) only the colour bar, 7%.
            assert!(
                share > 0.15,
                "{}: the field's image drew only {:.2}% of the page in colour",
                path.display(),
                100.0 * share
            );
        }
    }
}
