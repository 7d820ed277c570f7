//! Force-gap measurements as a testing machine writes them: a CSV with a gap column
//! (`gap_mm` or `gap_m`), a force column (`force_n`, repulsion positive) and, optionally, a
//! `cooling` column naming each row's cooling condition (`zfc`, or the field-cooling height in
//! millimetres). Lines starting with `#` are comments. Rows are grouped by condition and
//! sorted by gap.

/// One cooling condition's measurements, in SI units, sorted by gap.
#[derive(Debug, Clone, PartialEq)]
pub struct Curve {
    /// Field-cooling height; `None` for zero-field cooling.
    pub cooling_height_m: Option<f64>,
    pub gap_m: Vec<f64>,
    pub force_n: Vec<f64>,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("measurements {origin}: {message}")]
pub struct MeasurementError {
    pub origin: String,
    pub message: String,
}

/// Parses the CSV; rows without a `cooling` column get `default_cooling_m` (the
/// `--fc-height` of the command; `None` means zero-field cooled).
pub fn parse(
    text: &str,
    origin: &str,
    default_cooling_m: Option<f64>,
) -> Result<Vec<Curve>, MeasurementError> {
    let err = |message: String| MeasurementError { origin: origin.to_owned(), message };
    let mut rdr =
        csv::ReaderBuilder::new().comment(Some(b'#')).trim(csv::Trim::All).from_reader(text.as_bytes());
    let headers = rdr.headers().map_err(|e| err(e.to_string()))?.clone();
    let find = |name: &str| headers.iter().position(|h| h == name);
    let (gap_col, gap_scale) = match (find("gap_mm"), find("gap_m")) {
        (Some(c), _) => (c, 1e-3),
        (None, Some(c)) => (c, 1.0),
        _ => return Err(err("no gap column: need `gap_mm` or `gap_m`".into())),
    };
    let force_col = find("force_n").ok_or_else(|| err("no `force_n` column".into()))?;
    let cooling_col = find("cooling");
    let mut curves: Vec<Curve> = Vec::new();
    for (n, rec) in rdr.records().enumerate() {
        let rec = rec.map_err(|e| err(e.to_string()))?;
        let row = n + 2;
        let num = |c: usize, what: &str| -> Result<f64, MeasurementError> {
            let raw = rec.get(c).unwrap_or("");
            let v: f64 =
                raw.parse().map_err(|_| err(format!("row {row}: {what} `{raw}` is not a number")))?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(err(format!("row {row}: {what} is not finite")))
            }
        };
        let gap = num(gap_col, "gap")? * gap_scale;
        let force = num(force_col, "force")?;
        let cooling = match cooling_col.map(|c| rec.get(c).unwrap_or("").to_ascii_lowercase()) {
            None => default_cooling_m,
            Some(s) if s == "zfc" || s.is_empty() => None,
            Some(s) => Some(
                s.parse::<f64>().map_err(|_| {
                    err(format!("row {row}: cooling `{s}` is neither zfc nor a height in mm"))
                })? * 1e-3,
            ),
        };
        match curves.iter_mut().find(|c| c.cooling_height_m == cooling) {
            Some(c) => {
                c.gap_m.push(gap);
                c.force_n.push(force);
            }
            None => curves.push(Curve { cooling_height_m: cooling, gap_m: vec![gap], force_n: vec![force] }),
        }
    }
    if curves.is_empty() {
        return Err(err("no measurements".into()));
    }
    for c in &mut curves {
        let mut idx: Vec<usize> = (0..c.gap_m.len()).collect();
        idx.sort_by(|&a, &b| c.gap_m[a].total_cmp(&c.gap_m[b]));
        c.gap_m = idx.iter().map(|&i| c.gap_m[i]).collect();
        c.force_n = idx.iter().map(|&i| c.force_n[i]).collect();
    }
    curves.sort_by(|a, b| {
        a.cooling_height_m
            .unwrap_or(f64::INFINITY)
            .total_cmp(&b.cooling_height_m.unwrap_or(f64::INFINITY))
            .reverse()
    });
    Ok(curves)
}
