//! `index.html` of a study: one self-contained page (figures inlined as SVG, no external files or
//! scripts) that opens from disk. Written by hand: a page of tables and figures needs only
//! escaping, not a template engine.

use std::fmt::Write;

use crate::config::Config;
use crate::study::{Figure, Table};
use crate::sweep::SweepOutcome;

/// Escape text for HTML.
pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn table_html(t: &Table) -> String {
    let mut h = format!(
        "<h3 id=\"{}\">{}</h3>\n<p class=\"file\">tables/{}.csv</p>\n<table>\n<tr>",
        t.name,
        escape(&t.title),
        t.name
    );
    for c in &t.header {
        let _ = write!(h, "<th>{}</th>", escape(c));
    }
    h.push_str("</tr>\n");
    for r in &t.rows {
        h.push_str("<tr>");
        for c in r {
            let _ = write!(h, "<td>{}</td>", escape(c));
        }
        h.push_str("</tr>\n");
    }
    h.push_str("</table>\n");
    h
}

/// The SVG element of a figure, without its XML prolog.
fn inline_svg(svg: &str) -> &str {
    svg.find("<svg").map_or(svg, |i| &svg[i..])
}

/// The parameters of the motor: every key of the resolved configuration.
fn parameters_html(config: &Config) -> String {
    let table: toml::Table = config
        .to_toml_string()
        .parse()
        .expect("the resolved config parses");
    let mut h = String::from("<table>\n<tr><th>group</th><th>key</th><th>value</th></tr>\n");
    for (group, keys) in &table {
        if let toml::Value::Table(keys) = keys {
            for (k, v) in keys {
                let _ = writeln!(
                    h,
                    "<tr><td>{}</td><td>{}</td><td>{}</td></tr>",
                    escape(group),
                    escape(k),
                    escape(&v.to_string())
                );
            }
        }
    }
    h.push_str("</table>\n");
    h
}

pub fn index_html(
    config: &Config,
    sweep: &SweepOutcome,
    figures: &[Figure],
    tables: &[Table],
) -> String {
    let rows = &sweep.records;
    let values = |c: &str| rows.iter().filter_map(|r| r.value(c)).collect::<Vec<f64>>();
    let steps: f64 = values("steps").iter().sum();
    let rejected: f64 = values("rejected_steps").iter().sum();
    let evaluations: f64 = values("force_evaluations").iter().sum();
    let newton = values("newton_iterations_mean");
    let newton_mean = newton.iter().sum::<f64>() / newton.len().max(1) as f64;
    let newton_max = values("newton_iterations_max")
        .into_iter()
        .fold(0.0, f64::max);
    let cpu: f64 = values("wall_s").iter().sum();
    let mut h = String::new();
    h.push_str(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>motordyn study</title>\n<style>\n\
         body{font-family:sans-serif;max-width:1300px;margin:2em auto;padding:0 1em;color:#222}\n\
         table{border-collapse:collapse;margin:0.5em 0 1.5em;font-size:13px}\n\
         td,th{border:1px solid #bbb;padding:2px 8px;text-align:right}th{background:#eee}\n\
         figure{margin:1em 0 2em}figcaption{font-weight:bold;margin-bottom:0.3em}\n\
         svg{max-width:100%;height:auto}.file{color:#777;font-size:12px;margin:0}\n\
         nav a{margin-right:1em}\n</style>\n</head>\n<body>\n",
    );
    h.push_str("<h1>motordyn study</h1>\n");
    let _ = writeln!(
        h,
        "<p>{} points ({} failed): case 1, the eight speeds of the study's table at room temperature; case 2, \
         30-50 °C at 1196, 1795 and 2394 rpm; each for the ump-only, nbb-only and coupled cases. \
         Sweep wall time {:.2} s.</p>",
        rows.len(),
        sweep.failed,
        sweep.wall_s
    );
    h.push_str("<nav><a href=\"#motor\">motor</a><a href=\"#solver\">solver</a><a href=\"#figures\">figures</a><a href=\"#tables\">tables</a></nav>\n");
    h.push_str("<h2 id=\"motor\">Motor and parameters</h2>\n");
    h.push_str(&parameters_html(config));
    h.push_str("<h2 id=\"solver\">Solver statistics</h2>\n");
    let _ = writeln!(
        h,
        "<p>Integrator {}: {steps:.0} accepted steps and {rejected:.0} rejected in all, {evaluations:.0} force \
         evaluations; Newton iterations per step (Newmark): mean {newton_mean:.3} (mean over points), largest \
         {newton_max:.0}; {cpu:.2} s of single-thread compute.</p>",
        config.solver.method
    );
    h.push_str("<h2 id=\"figures\">Figures</h2>\n");
    for f in figures {
        let _ = writeln!(
            h,
            "<figure id=\"{}\">\n<figcaption>{}</figcaption>\n<p class=\"file\">figures/{}.svg</p>\n{}\n</figure>",
            f.name,
            escape(&f.title),
            f.name,
            inline_svg(&f.svg)
        );
    }
    h.push_str("<h2 id=\"tables\">Tables</h2>\n");
    for t in tables {
        h.push_str(&table_html(t));
    }
    h.push_str("</body>\n</html>\n");
    h
}
