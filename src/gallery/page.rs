//! `index.html`: the contact sheet of a gallery, each figure with its title and caption,
//! and the figures this build cannot draw listed as missing.

/// One figure written to the gallery directory.
pub struct Entry<'a> {
    pub file: String,
    pub title: &'a str,
    pub caption: &'a str,
    pub panels: Vec<String>,
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

pub fn index_html(entries: &[Entry], missing: &[(&str, &str)]) -> String {
    let mut h = String::from(
        "<!doctype html>\n<html><head><meta charset=\"utf-8\"><title>senka: the lecture's figures</title>\n\
         <style>body{font-family:sans-serif;background:#282828;color:#ddd;max-width:1400px;margin:auto}\
         figure{margin:2em 0}img{image-rendering:pixelated;max-width:100%}figcaption{margin-top:.5em}\
         .panels{color:#aaa;font-size:90%}</style></head><body>\n\
         <h1>The lecture's figures, rendered by senka</h1>\n",
    );
    for e in entries {
        h.push_str(&format!(
            "<figure><h2>{}</h2><img src=\"{}\" alt=\"{}\"><figcaption>{}<div class=\"panels\">Panels, left to right: {}.</div></figcaption></figure>\n",
            escape(e.title),
            escape(&e.file),
            escape(e.title),
            escape(e.caption),
            escape(&e.panels.join("; "))
        ));
    }
    if !missing.is_empty() {
        h.push_str("<h2>Missing (not built yet)</h2><ul>\n");
        for (what, why) in missing {
            h.push_str(&format!("<li>{}: {}</li>\n", escape(what), escape(why)));
        }
        h.push_str("</ul>\n");
    }
    h.push_str("</body></html>\n");
    h
}
