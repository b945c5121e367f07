//! The generated docs render as a book and on GitHub: every page is parsed as Markdown with
//! math the way mdbook-katex and GitHub read it (math first, then Markdown: pulldown-cmark with
//! `ENABLE_MATH`), and every formula must come out as a math span, with its matrix rows intact.
//! (mdBook's own MathJax path would run Markdown over the formulas first and eat `\\`, `\,`: the
//! book uses the katex preprocessor, `docs/book.toml`.)

use pulldown_cmark::{Event, Options, Parser};

fn pages() -> Vec<(String, String)> {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/docs");
    let mut out: Vec<(String, String)> = std::fs::read_dir(dir)
        .unwrap()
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

/// The labels page's list of the paper's labels is the paper's: every `\label` once, and no
/// label without a check has no reason (checked when the paper is beside the repository, as in
/// CI and the developers' checkouts).
#[test]
fn the_label_list_is_the_papers() {
    let paper = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../shared/paper/fluttering-induced-flow.tex"
    );
    let Ok(tex) = std::fs::read_to_string(paper) else {
        eprintln!("the paper is not beside the repository: skipped");
        return;
    };
    let mut in_paper: Vec<&str> = tex
        .split("\\label{")
        .skip(1)
        .filter_map(|rest| rest.split('}').next())
        .collect();
    in_paper.sort();
    in_paper.dedup();
    let list = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/src/docs/templates/paper_labels.tsv"
    ))
    .unwrap();
    let mut listed: Vec<&str> = list
        .lines()
        .filter(|l| !l.starts_with('#') && !l.is_empty())
        .filter_map(|l| l.split('\t').next())
        .collect();
    listed.sort();
    assert_eq!(listed, in_paper);
}
