//! The generated docs render as a book and on GitHub: every page is parsed as Markdown with
//! math the way mdbook-katex and GitHub read it (math first, then Markdown: pulldown-cmark with
//! `ENABLE_MATH`), and every formula must come out as a math span, with its matrix rows intact.
//! (mdBook's own MathJax path would run Markdown over the formulas first and eat `\\`, `\,`: the
//! book uses the katex preprocessor, `docs/book.toml`.)

use pulldown_cmark::{Event, Options, Parser};

/// Every Markdown page of the book, the method pages in `docs/method/` included.
fn pages() -> Vec<(String, String)> {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/docs");
    let method = concat!(env!("CARGO_MANIFEST_DIR"), "/docs/method");
    let mut out: Vec<(String, String)> = [dir, method]
        .iter()
        .flat_map(|d| std::fs::read_dir(d).unwrap())
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "md"))
        .map(|p| {
            (
                p.display().to_string(),
                std::fs::read_to_string(&p).unwrap(),
            )
        })
        .collect();
    out.sort();
    out
}

#[test]
fn every_formula_is_math_and_matrices_keep_their_rows() {
    let mut matrices = 0;
    let mut formulas = 0;
    for (name, text) in pages() {
        let options = Options::ENABLE_MATH | Options::ENABLE_TABLES;
        for event in Parser::new_ext(&text, options) {
            match event {
                Event::InlineMath(m) | Event::DisplayMath(m) => {
                    formulas += 1;
                    if m.contains("\\begin{pmatrix}") {
                        matrices += 1;
                        let rows = m.matches("\\\\").count();
                        assert!(rows >= 1, "{name}: a matrix lost its rows: {m}");
                    }
                }
                Event::Text(t) => {
                    for cmd in ["\\frac", "\\begin{", "\\sqrt", "\\pi"] {
                        assert!(!t.contains(cmd), "{name}: LaTeX outside math: {t}");
                    }
                }
                _ => {}
            }
        }
    }
    assert!(matrices > 10, "only {matrices} matrices found");
    assert!(formulas > 100, "only {formulas} formulas found");
}

/// The labels page's list of the paper's labels is the paper's: every `\label` once, against
/// the committed list of the paper's label names (`paper_label_names.txt`, taken from the
/// paper's source), so the check runs on every checkout and fails when a label goes missing
/// from either side.
#[test]
fn the_label_list_is_the_papers() {
    let names = |file: &str, column: bool| -> Vec<String> {
        let path = format!("{}/src/docs/templates/{file}", env!("CARGO_MANIFEST_DIR"));
        let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
        let mut out: Vec<String> = text
            .lines()
            .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
            .map(|l| {
                if column {
                    l.split('\t').next().unwrap_or("")
                } else {
                    l.trim()
                }
            })
            .map(str::to_string)
            .collect();
        out.sort();
        out
    };
    let paper = names("paper_label_names.txt", false);
    assert!(paper.len() > 50, "only {} labels", paper.len());
    let mut unique = paper.clone();
    unique.dedup();
    assert_eq!(
        unique, paper,
        "a label listed twice in paper_label_names.txt"
    );
    assert_eq!(names("paper_labels.tsv", true), paper);
}
