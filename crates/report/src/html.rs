//! The report folder: every figure's SVG and an `index.html` showing them
//! with the key figures.

use std::fmt::Write as _;
use std::path::Path;

use crate::{Figure, ReportError};

/// A report: sections of key figures and pictures.
#[derive(Debug, Clone, Default)]
pub struct Report {
    title: String,
    sections: Vec<Section>,
}

/// A heading, key figures (name, value with unit) and pictures.
#[derive(Debug, Clone, Default)]
struct Section {
    heading: String,
    keys: Vec<(String, String)>,
    figures: Vec<Figure>,
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

impl Report {
    /// An empty report.
    pub fn new(title: &str) -> Self {
        Report {
            title: title.to_string(),
            sections: Vec::new(),
        }
    }

    /// Adds a section: a heading, key figures (name, value with unit) and
    /// pictures.
    pub fn section(&mut self, heading: &str, key_figures: Vec<(String, String)>, figures: Vec<Figure>) -> &mut Self {
        self.sections.push(Section {
            heading: heading.to_string(),
            keys: key_figures,
            figures,
        });
        self
    }

    /// The `index.html` text.
    pub fn index_html(&self) -> String {
        let mut s = String::new();
        let _ = write!(
            s,
            "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{t}</title>\n<style>body{{font-family:sans-serif;margin:2em;max-width:1100px}}table{{border-collapse:collapse;margin:1em 0}}td,th{{border:1px solid #ccc;padding:3px 10px;text-align:left}}figure{{margin:1.5em 0}}img{{max-width:100%;border:1px solid #eee}}</style>\n</head>\n<body>\n<h1>{t}</h1>\n",
            t = escape(&self.title)
        );
        for Section { heading, keys, figures } in &self.sections {
            let _ = writeln!(s, "<h2>{}</h2>", escape(heading));
            if !keys.is_empty() {
                s.push_str("<table>\n");
                for (k, v) in keys {
                    let _ = writeln!(s, "<tr><th>{}</th><td>{}</td></tr>", escape(k), escape(v));
                }
                s.push_str("</table>\n");
            }
            for f in figures {
                let _ = writeln!(
                    s,
                    "<figure><img src=\"{}\" alt=\"{c}\"><figcaption>{c}</figcaption></figure>",
                    escape(&f.file_name),
                    c = escape(&f.caption)
                );
            }
        }
        s.push_str("</body>\n</html>\n");
        s
    }

    /// All figures of all sections.
    pub fn figures(&self) -> impl Iterator<Item = &Figure> {
        self.sections.iter().flat_map(|s| s.figures.iter())
    }

    /// Writes every figure and `index.html` into `dir` (created if missing;
    /// existing files of the same names are replaced).
    pub fn write(&self, dir: &Path) -> Result<(), ReportError> {
        let io = |path: &Path| {
            let path = path.to_path_buf();
            move |source| ReportError::Io { path, source }
        };
        std::fs::create_dir_all(dir).map_err(io(dir))?;
        for f in self.figures() {
            let path = dir.join(&f.file_name);
            std::fs::write(&path, &f.svg).map_err(io(&path))?;
        }
        let index = dir.join("index.html");
        std::fs::write(&index, self.index_html()).map_err(io(&index))
    }
}
