//! `report.md` and a self-contained `report.html` (figures embedded as data URIs, no external
//! references): per section of the paper, the claims table, the figures, and the paper's
//! inconsistencies and unreproducible claims with the reason for each.

use crate::paper_figures::Missing;
use maglaunch::analysis::paper::{Claim, ClaimKind, Tally, Unreproducible};
use std::fmt::Write;
use std::path::Path;

/// Everything the report shows.
pub struct ReportInputs<'a> {
    pub claims: &'a [Claim],
    pub unreproducible: &'a [Unreproducible],
    /// `(file stem, title)` of each figure written as `<stem>.png` in the report's directory.
    pub figures: &'a [(String, String)],
    pub missing: &'a [Missing],
}

/// The report's sections: paper section, heading, and which figure stems belong to it.
const SECTIONS: [(&str, &str, &[&str]); 7] = [
    ("1", "The paper's main claim: a low, steady acceleration", &[]),
    ("3", "Section 3: the levitation force", &["fig04", "fig05"]),
    (
        "4.1",
        "Section 4.1: longitudinal motion of the cart",
        &["fig06", "fig07", "fig08", "fig09", "fig10", "fig11"],
    ),
    ("4.2", "Section 4.2: lateral motion of the detached cart", &["fig12", "fig13"]),
    ("5.1", "Section 5.1: UAV takeoff in calm air and constant wind", &["fig14", "fig15", "fig16"]),
    ("5.2", "Section 5.2: UAV takeoff in a gust", &["fig17"]),
    ("6", "Section 6: stability limits", &[]),
];

fn fmt(v: f64) -> String {
    if v != 0.0 && v.abs() < 0.1 {
        format!("{v:.5}")
    } else {
        format!("{v:.3}")
    }
}

fn deviation(c: &Claim) -> String {
    if c.sign_only {
        "sign".into()
    } else if c.paper == 0.0 {
        format!("{:+.3}", c.deviation())
    } else {
        format!("{:+.2} %", 100.0 * c.deviation())
    }
}

/// `text` safe inside a Markdown table cell (`|y|` would split the cell).
fn cell(text: &str) -> String {
    text.replace('|', "\\|")
}

fn kind(k: ClaimKind) -> &'static str {
    match k {
        ClaimKind::Input => "input",
        ClaimKind::Fitted => "fitted",
        ClaimKind::Predicted => "predicted",
    }
}

fn in_section(stem: &str, prefixes: &[&str]) -> bool {
    prefixes.iter().any(|p| stem.starts_with(p))
}

/// The Markdown report (figures referenced by file name).
pub fn markdown(r: &ReportInputs<'_>) -> String {
    let mut s = String::from("# The GABRIEL launcher paper, reproduced by maglaunch\n\n");
    s += "Electronics 2023, 12, 2883. Every number under *ours* comes from the runs of this report; \
          a claim is reproduced when ours lies within its tolerance: half the paper's last printed digit, \
          at least 1 % of the paper's value. Each claim's *kind* says what it tests: *predicted* claims \
          test the model; *fitted* ones are targets a parameter of docs/parameters.md was chosen to hit, \
          *inputs* are set by the scenario. The headline counts predicted claims only.\n\n";
    for (sec, heading, figs) in SECTIONS {
        let _ = writeln!(s, "## {heading}\n");
        let claims: Vec<&Claim> = r.claims.iter().filter(|c| c.section == sec).collect();
        if !claims.is_empty() {
            s += "| claim | unit | paper | ours | deviation | tolerance | kind | reproduced |\n\
                  |---|---|---|---|---|---|---|---|\n";
            for c in &claims {
                let _ = writeln!(
                    s,
                    "| {} | {} | {} | {} | {} | {} | {} | {} |",
                    cell(c.claim),
                    c.unit,
                    fmt(c.paper),
                    fmt(c.ours),
                    deviation(c),
                    c.tolerance_text(),
                    kind(c.kind),
                    if c.reproduced() { "yes" } else { "**no**" }
                );
            }
            s += "\n";
            for c in claims.iter().filter(|c| c.note.is_some()) {
                let _ = writeln!(s, "- *{}*: {}.", cell(c.claim), c.note.unwrap_or_default());
            }
            s += "\n";
        }
        for (stem, title) in r.figures.iter().filter(|(stem, _)| in_section(stem, figs)) {
            let _ = writeln!(s, "![{title}]({stem}.png)\n\n*{title}*\n");
        }
        for m in r.missing.iter().filter(|m| in_section(m.name, figs)) {
            let _ = writeln!(s, "- missing {}: {}", m.name, m.reason);
        }
        s += "\n";
    }
    s += "## The paper's inconsistencies and claims this reconstruction cannot reproduce\n\n";
    for u in r.unreproducible {
        let ours = u.ours.as_deref().map(|o| format!(" Ours: {o}.")).unwrap_or_default();
        let _ =
            writeln!(s, "- **[{}] {}** (paper: {}).{ours} Why: {}.", u.section, u.claim, u.paper, u.reason);
    }
    let _ = writeln!(s, "\n{}.", Tally::of(r.claims).headline());
    s
}

/// Standard base64 (RFC 4648) of `bytes`.
pub fn base64(bytes: &[u8]) -> String {
    const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [chunk[0], *chunk.get(1).unwrap_or(&0), *chunk.get(2).unwrap_or(&0)];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for k in 0..4 {
            if k <= chunk.len() {
                out.push(A[((n >> (18 - 6 * k)) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

/// Inline Markdown emphasis of the report (`**bold**`, `*italic*`) as HTML.
fn inline(s: &str) -> String {
    let mut out = String::new();
    let mut bold = false;
    let mut italic = false;
    let mut chars = escape(s).chars().peekable().collect::<Vec<char>>().into_iter().peekable();
    while let Some(c) = chars.next() {
        if c == '*' && chars.peek() == Some(&'*') {
            chars.next();
            out += if bold { "</b>" } else { "<b>" };
            bold = !bold;
        } else if c == '*' {
            out += if italic { "</i>" } else { "<i>" };
            italic = !italic;
        } else {
            out.push(c);
        }
    }
    out
}

/// The self-contained HTML report; the figures are read from `dir` and embedded.
pub fn html(md: &str, dir: &Path) -> std::io::Result<String> {
    let mut h = String::from("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>maglaunch: the paper reproduced</title>\n<style>body{font-family:sans-serif;max-width:1050px;margin:2em auto;line-height:1.4}table{border-collapse:collapse}td,th{border:1px solid #bbb;padding:3px 8px}img{max-width:100%}</style></head><body>\n");
    let mut in_table = false;
    let mut in_list = false;
    for line in md.lines() {
        if line.starts_with('|') {
            if line.starts_with("|---") {
                continue;
            }
            let cells: Vec<&str> = line.trim_matches('|').split('|').map(str::trim).collect();
            let tag = if in_table { "td" } else { "th" };
            if !in_table {
                h += "<table>\n";
                in_table = true;
            }
            h += "<tr>";
            for c in cells {
                let _ = write!(h, "<{tag}>{}</{tag}>", inline(c));
            }
            h += "</tr>\n";
            continue;
        } else if in_table {
            h += "</table>\n";
            in_table = false;
        }
        if let Some(item) = line.strip_prefix("- ") {
            if !in_list {
                h += "<ul>\n";
                in_list = true;
            }
            let _ = writeln!(h, "<li>{}</li>", inline(item));
            continue;
        } else if in_list {
            h += "</ul>\n";
            in_list = false;
        }
        if let Some(t) = line.strip_prefix("## ") {
            let _ = writeln!(h, "<h2>{}</h2>", escape(t));
        } else if let Some(t) = line.strip_prefix("# ") {
            let _ = writeln!(h, "<h1>{}</h1>", escape(t));
        } else if let Some(rest) = line.strip_prefix("![") {
            let (alt, file) = rest.split_once("](").unwrap_or((rest, ""));
            let file = file.trim_end_matches(')');
            let data = base64(&std::fs::read(dir.join(file))?);
            let _ = writeln!(h, "<p><img alt=\"{}\" src=\"data:image/png;base64,{data}\"></p>", escape(alt));
        } else if !line.trim().is_empty() {
            let _ = writeln!(h, "<p>{}</p>", inline(line));
        }
    }
    if in_table {
        h += "</table>\n";
    }
    if in_list {
        h += "</ul>\n";
    }
    h += "</body></html>\n";
    Ok(h)
}

#[cfg(test)]
mod tests {
    #[test]
    fn analytic_base64_of_rfc4648_vectors() {
        for (i, o) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ] {
            assert_eq!(super::base64(i.as_bytes()), o);
        }
    }
}
