//! `maglaunch view`: one self-contained HTML file that replays a run in 3-D (three.js) beside
//! linked time plots (uPlot). The libraries (fetched once from npm at pinned versions by
//! `tools/fetch_viewer_assets.sh`, committed with their licences under `assets/viewer/`) and
//! the run's data are inlined, so the page opens offline and fetches nothing.
//!
//! The page's frames, the exaggeration of the cart's millimetre motion and the attitude
//! convention are described at the top of `assets/viewer/viewer.js`.

use crate::{PlotError, RunTable};
use std::fmt::Write;

const THREE_MODULE: &str = include_str!("../assets/viewer/three.module.min.js");
const UPLOT: &str = include_str!("../assets/viewer/uPlot.iife.min.js");
const UPLOT_CSS: &str = include_str!("../assets/viewer/uPlot.min.css");
const VIEWER: &str = include_str!("../assets/viewer/viewer.js");

/// The columns the page uses (those the run has are inlined; the others are absent).
const COLUMNS: [&str; 26] = [
    "t_s",
    "attached",
    "cart_x_m",
    "cart_y_m",
    "cart_h_m",
    "cart_vx_m_s",
    "cart_roll_rad",
    "cart_pitch_rad",
    "cart_yaw_rad",
    "gap_fl_m",
    "gap_fr_m",
    "gap_rl_m",
    "gap_rr_m",
    "uav_x_m",
    "uav_y_m",
    "uav_h_m",
    "uav_vx_m_s",
    "uav_roll_rad",
    "uav_pitch_rad",
    "uav_yaw_rad",
    "uav_airspeed_m_s",
    "wind_x_m_s",
    "wind_y_m_s",
    "wind_h_m_s",
    "lev_force_n",
    "thrust_n",
];

/// More rows than this are thinned to every k-th (the last row kept): a replay needs no more.
const MAX_ROWS: usize = 20_000;

/// What the scene is built from besides the time series.
#[derive(Debug, Clone, PartialEq)]
pub struct Geometry {
    pub half_wheelbase_m: f64,
    pub half_gauge_m: f64,
    pub track_length_m: Option<f64>,
    pub uav_span_m: Option<f64>,
    pub uav_length_m: Option<f64>,
}

impl Geometry {
    /// From a resolved `scenario.toml` (the paper cart's layout where a value is absent).
    pub fn of_scenario(scenario: Option<&toml::Table>) -> Self {
        let num = |table: &str, key: &str| {
            scenario
                .and_then(|s| s.get(table))
                .and_then(|t| t.get(key))
                .and_then(|v| v.as_float().or_else(|| v.as_integer().map(|i| i as f64)))
        };
        let uav_aero = |key: &str| {
            scenario
                .and_then(|s| s.get("uav"))
                .and_then(|u| u.get("aero"))
                .and_then(|a| a.get(key))
                .and_then(|v| v.as_float())
        };
        Self {
            half_wheelbase_m: num("cart", "half_wheelbase_m").unwrap_or(0.257),
            half_gauge_m: num("cart", "half_gauge_m").unwrap_or(0.08),
            track_length_m: num("track", "length_m"),
            uav_span_m: uav_aero("span_m"),
            uav_length_m: uav_aero("length_m"),
        }
    }
}

/// What the page shows: the run, its geometry, its separation or touchdown time and the exaggeration of
/// the cart's offsets and angles.
pub struct Replay<'a> {
    pub run: &'a RunTable,
    pub geometry: Geometry,
    pub separation_t_s: Option<f64>,
    /// A landing's touchdown: from it on the UAV rides the (exaggerated) cart.
    pub touchdown_t_s: Option<f64>,
    pub exaggeration: f64,
}

/// A finite number as the shortest text that reads back as the same `f32` (a replay needs no
/// more than 7 digits), `null` otherwise.
/// A number as the page's JSON holds it: as an `f32` (half the text), or as the `f64` where
/// the `f32` would overflow (1e308 is not `inf`); `null` for a non-finite value. JSON has no
/// `inf` or `NaN`.
fn push_number(out: &mut String, v: f64) {
    let short = v as f32;
    if short.is_finite() {
        let _ = write!(out, "{short}");
    } else if v.is_finite() {
        let _ = write!(out, "{v:e}");
    } else {
        out.push_str("null");
    }
}

/// Text for an HTML element's content or a quoted attribute.
fn html_text(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
        .replace('\'', "&#39;")
}

fn push_option(out: &mut String, v: Option<f64>) {
    match v {
        Some(v) => push_number(out, v),
        None => out.push_str("null"),
    }
}

/// The page's data as JSON (safe inside a `<script>` element: no `<`, `>` or `&`).
fn data_json(r: &Replay<'_>) -> Result<String, PlotError> {
    let t = r.run.column("t_s")?;
    let step = t.len().div_ceil(MAX_ROWS).max(1);
    let rows: Vec<usize> = (0..t.len()).step_by(step).chain(std::iter::once(t.len() - 1)).collect();
    let mut rows = rows;
    rows.dedup();
    let mut s = String::from("{\"name\":");
    s += &serde_json::to_string(&r.run.name).unwrap_or_else(|_| "\"run\"".into());
    s += ",\"exaggeration\":";
    push_number(&mut s, r.exaggeration);
    s += ",\"separation_t_s\":";
    push_option(&mut s, r.separation_t_s);
    s += ",\"touchdown_t_s\":";
    push_option(&mut s, r.touchdown_t_s);
    let g = &r.geometry;
    s += ",\"geometry\":{\"half_wheelbase_m\":";
    push_number(&mut s, g.half_wheelbase_m);
    s += ",\"half_gauge_m\":";
    push_number(&mut s, g.half_gauge_m);
    s += ",\"track_length_m\":";
    push_option(&mut s, g.track_length_m);
    s += ",\"uav_span_m\":";
    push_option(&mut s, g.uav_span_m);
    s += ",\"uav_length_m\":";
    push_option(&mut s, g.uav_length_m);
    s += "},\"columns\":{";
    let mut first = true;
    for name in COLUMNS.iter().filter(|c| r.run.has(c)) {
        let column = r.run.column(name)?;
        if !first {
            s.push(',');
        }
        first = false;
        let _ = write!(s, "\"{name}\":[");
        for (k, &i) in rows.iter().enumerate() {
            if k > 0 {
                s.push(',');
            }
            push_number(&mut s, column[i]);
        }
        s.push(']');
    }
    s += "}}";
    // Inside a <script> element no `<` may appear at all (`<!--` and `<script` in a string
    // change how the HTML parser reads the rest of the element): JSON's \u escapes instead.
    Ok(s.replace('<', "\\u003c").replace('>', "\\u003e").replace('&', "\\u0026"))
}

/// three.js's ES module as a classic script defining `window.THREE`: its one `export{a as B,
/// ...}` statement becomes an object, and the module's top-level names stay in a function
/// scope. (A module script cannot be inlined and imported by another inline script without a
/// network or blob URL; this keeps the page a plain file that any browser opens.)
pub fn module_as_global(module: &str, global: &str) -> Result<String, PlotError> {
    let bad = |m: &str| PlotError::Draw { path: "three.module.min.js".into(), message: m.into() };
    let at = module.rfind("export{").ok_or_else(|| bad("no export statement"))?;
    let rest = &module[at + "export{".len()..];
    let end = rest.find('}').ok_or_else(|| bad("unterminated export statement"))?;
    if !rest[end + 1..].trim().trim_start_matches(';').trim().is_empty() {
        return Err(bad("code after the export statement"));
    }
    let mut fields = Vec::new();
    for item in rest[..end].split(',').map(str::trim).filter(|s| !s.is_empty()) {
        match item.split_once(" as ") {
            Some((local, exported)) => fields.push(format!("{}:{}", exported.trim(), local.trim())),
            None => fields.push(format!("{item}:{item}")),
        }
    }
    Ok(format!("(function(){{{}\nwindow.{global}={{{}}};}})();", &module[..at], fields.join(",")))
}

/// `js` safe inside a `<script>` element.
fn script(js: &str) -> String {
    js.replace("</script", "<\\/script")
}

/// The replay page.
pub fn html(r: &Replay<'_>) -> Result<String, PlotError> {
    let three = module_as_global(THREE_MODULE, "THREE")?;
    let data = data_json(r)?;
    let name = html_text(&r.run.name);
    let mut page = String::with_capacity(three.len() + UPLOT.len() + data.len() + 8192);
    let _ = write!(
        page,
        r#"<!doctype html>
<html lang="en"><head><meta charset="utf-8">
<title>maglaunch replay: {name}</title>
<style>{UPLOT_CSS}
html,body{{margin:0;height:100%;font:13px/1.4 system-ui,sans-serif;background:#f4f6f8;color:#1b2733}}
#app{{display:flex;height:calc(100% - 92px)}}
#scene{{flex:1;min-width:300px;position:relative}}
#scene canvas{{width:100%;height:100%;display:block}}
#side{{width:450px;overflow-y:auto;padding:4px 8px;background:#fff;border-left:1px solid #ccd}}
#bar{{height:44px;display:flex;gap:12px;align-items:center;padding:0 12px;background:#fff;border-top:1px solid #ccd}}
#bar input[type=range]{{flex:1}}
#hud{{height:48px;padding:4px 12px;font-family:ui-monospace,monospace;font-size:12px;white-space:pre-wrap;background:#fff;border-top:1px solid #ccd}}
h1{{font-size:15px;margin:4px 0}}
</style></head>
<body>
<div id="app"><div id="scene"></div>
<div id="side"><h1>{name}</h1>
<div>Cart heights, lateral offsets and angles drawn <b id="exaggeration-note"></b> (they are millimetres); the UAV at true scale. The green gate and the dashed green line mark the separation, an orange gate a landing's touchdown.</div>
<div id="plots"></div></div></div>
<div id="hud"></div>
<div id="bar">
<button id="play">Play</button>
<input id="time" type="range" min="0" max="0" step="1" value="0" aria-label="time">
<label>speed <select id="speed"><option value="0.1">0.1x</option><option value="0.25">0.25x</option><option value="0.5">0.5x</option><option value="1" selected>1x</option><option value="2">2x</option></select></label>
<label><input id="follow" type="checkbox" checked> follow</label>
<select id="target" aria-label="camera target"><option value="uav">UAV</option><option value="cart">cart</option></select>
<label>exaggeration <input id="exaggeration" type="number" min="1" max="1000" step="1" style="width:5em"></label>
</div>
<script id="run-data" type="application/json">{data}</script>
<script>{uplot}</script>
<script>{three}</script>
<script>{viewer}</script>
</body></html>
"#,
        uplot = script(UPLOT),
        three = script(&three),
        viewer = script(VIEWER),
    );
    Ok(page)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn analytic_a_module_becomes_a_global_object() {
        let js = module_as_global("const a=1,b=2;function c(){return a}export{a as One,b as Two,c};", "LIB")
            .unwrap();
        assert_eq!(
            js,
            "(function(){const a=1,b=2;function c(){return a}\nwindow.LIB={One:a,Two:b,c:c};})();"
        );
        assert!(module_as_global("const a=1;", "LIB").is_err(), "no export: refused, not guessed");
        assert!(module_as_global("export{a};a()", "LIB").is_err());
        let three = module_as_global(THREE_MODULE, "THREE").unwrap();
        for name in ["WebGLRenderer:", "PerspectiveCamera:", "BoxGeometry:", "ArrowHelper:"] {
            assert!(three.contains(name), "three.js exports {name}");
        }
    }

    #[test]
    fn analytic_the_data_cannot_close_its_script_element() {
        // `<!--<script>` in a name once made the parser read the rest of the page as script.
        let run = RunTable {
            name: "a</script>b <!--<script> & \"q\"".into(),
            markers: Vec::new(),
            columns: vec!["t_s".into(), "cart_x_m".into()],
            data: vec![vec![0.0, 0.5, 1.0], vec![0.0, f64::NAN, 1e308]],
        };
        let g = Geometry::of_scenario(None);
        let page = html(&Replay {
            run: &run,
            geometry: g,
            separation_t_s: None,
            touchdown_t_s: None,
            exaggeration: 50.0,
        })
        .unwrap();
        let data = &page[page.find("id=\"run-data\"").unwrap()..];
        let data = &data[data.find('>').unwrap() + 1..data.find("</script>").unwrap()];
        assert!(!data.contains('<') && !data.contains('&'), "{data}");
        let v: serde_json::Value = serde_json::from_str(data).unwrap();
        assert_eq!(v["name"], "a</script>b <!--<script> & \"q\"");
        // f32 text for 0; 1e308 overflows an f32 and stays a number (it was a bare `inf`).
        assert_eq!(v["columns"]["cart_x_m"], serde_json::json!([0, null, 1e308]));
        assert!(page.contains(
            "<title>maglaunch replay: a&lt;/script&gt;b &lt;!--&lt;script&gt; &amp; &quot;q&quot;</title>"
        ));
        assert_eq!(v["geometry"]["half_gauge_m"], 0.08);
    }
}
