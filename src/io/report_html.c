/* report_html.c - the HTML page of ptsim report: tables, inline SVG figures, a data block.
 *
 * The page is one file that needs nothing else: the style sheet and the self-check script are
 * inline, the figures are PLplot's SVG text (pt_plot_svg) copied into the page, the numbers are
 * in a JSON block beside the tables. Layout: a single column at most 1200 px wide; tables sit
 * in boxes that scroll sideways on a narrow screen; figures scale to the width of their column
 * (their viewBox keeps the aspect); a grid of columns (two vehicles side by side) folds into
 * one column under 760 px. Printing: no navigation, each section from a new page, no figure
 * or table row cut across pages.
 *
 * Inlining an SVG document: the XML prologue and DOCTYPE go (they are not HTML), so do the
 * namespace declarations (the HTML parser puts <svg> in the SVG namespace itself) and the fixed
 * width and height (the style sheet sizes figures); runs of indentation become one space (PLplot
 * writes each attribute on its own line; text content sits on one line in <tspan>s, so it is not
 * touched); every id="X" and url(#X) becomes f<index>-X, since PLplot names its clip paths
 * text-clipping0, 1, ... in every figure and ids must be unique in one page.
 *
 * The self-check script (for the browser test, harmless otherwise) records script errors and
 * console.error calls from the moment the head is parsed; on load it writes into the element
 * #ptsim-selfcheck a JSON object: the rendered size of every svg element, the errors, the
 * table cells that carry a data-key with their shown text, and whether the data block parses.
 */
#include "pt/pt_report.h"

#include <stdio.h>
#include <string.h>

/* s with each character that rep replaces written as its replacement */
static void put_replaced(pt_strbuf *sb, const char *s, const char *(*rep)(char))
{
    const char *run = s;
    for (const char *p = s;; p++) {
        const char *r = *p ? rep(*p) : NULL;
        if (!r && *p) continue;
        if (p > run) pt_strbuf_printf(sb, "%.*s", (int)(p - run), run);
        if (!*p) return;
        pt_strbuf_append(sb, r);
        run = p + 1;
    }
}

static const char *html_entity(char c)
{
    switch (c) {
    case '&': return "&amp;";
    case '<': return "&lt;";
    case '>': return "&gt;";
    case '"': return "&quot;";
    case '\'': return "&#39;";
    default: return NULL;
    }
}

/* in JSON, < > & occur only inside strings, where \u escapes mean the same characters: the HTML
 * parser then never meets a "</script" or "<!--" in the data block */
static const char *json_escape(char c)
{
    return c == '<' ? "\\u003c" : c == '>' ? "\\u003e" : c == '&' ? "\\u0026" : NULL;
}

/* text as HTML character data or a quoted attribute value */
static void put_text(pt_strbuf *sb, const char *s)
{
    if (s) put_replaced(sb, s, html_entity);
}

static const char style_sheet[] =
    "*{box-sizing:border-box}"
    "body{font-family:system-ui,-apple-system,'Segoe UI',Roboto,Helvetica,Arial,sans-serif;color:#222;"
    "background:#fff;line-height:1.45;margin:0 auto;padding:0 1rem 3rem;max-width:1200px}"
    "h1{font-size:1.6rem;margin:1rem 0 .2rem}h2{font-size:1.3rem;margin:0;padding-top:1rem}"
    "h3{font-size:1.05rem;margin:1.2rem 0 .4rem}"
    ".sub{color:#555;margin:0 0 .6rem}"
    "nav ul{display:flex;flex-wrap:wrap;gap:.2rem 1.2rem;list-style:none;padding:0;margin:.4rem 0}"
    "a{color:#0072b2}"
    "section{border-top:1px solid #ccc;margin-top:1.6rem}"
    ".tw{overflow-x:auto;-webkit-overflow-scrolling:touch;margin:.4rem 0 1rem}"
    "table{border-collapse:collapse;font-variant-numeric:tabular-nums}"
    "caption{text-align:left;font-weight:600;padding:.2rem 0}"
    "th,td{padding:.25rem .7rem;border-bottom:1px solid #e2e2e2;text-align:right}"
    "thead th{border-bottom:2px solid #999;vertical-align:bottom}"
    "th[scope=row],td.t{text-align:left}"
    ".grid{display:grid;gap:1rem;grid-template-columns:repeat(var(--cols,1),minmax(0,1fr))}"
    "@media (max-width:760px){.grid{grid-template-columns:minmax(0,1fr)}body{font-size:15px;padding:0 .6rem 2rem}"
    "th,td{padding:.2rem .4rem}}"
    "figure{margin:.5rem 0;break-inside:avoid;page-break-inside:avoid}"
    "svg.fig{display:block;width:100%;height:auto;aspect-ratio:3/2;max-width:900px;border:1px solid #eee}"
    "figcaption{font-size:.85rem;color:#555;margin-top:.2rem}"
    ".note{background:#fff6e0;border-left:4px solid #e69f00;padding:.4rem .7rem}"
    "@media print{nav{display:none}body{max-width:none;padding:0}"
    "section{break-before:page;page-break-before:always;border:0;margin:0}"
    ".tw{overflow:visible}tr{break-inside:avoid;page-break-inside:avoid}"
    "svg.fig{max-width:100%;border:0}}";

static const char self_check[] =
    "(function(){var errs=[];"
    "window.addEventListener('error',function(e){errs.push(String(e.message||e));});"
    "var ce=console.error;console.error=function(){errs.push(Array.prototype.join.call(arguments,' '));"
    "return ce.apply(console,arguments);};"
    "window.addEventListener('load',function(){"
    "var figs=Array.prototype.map.call(document.querySelectorAll('svg'),function(s){"
    "var r=s.getBoundingClientRect();return [r.width,r.height];});"
    "var cells=Array.prototype.map.call(document.querySelectorAll('[data-key]'),function(c){"
    "return [c.getAttribute('data-key'),c.textContent];});"
    "var ok=false;try{JSON.parse(document.getElementById('ptsim-data').textContent);ok=true;}"
    "catch(e){errs.push('ptsim-data: '+e.message);}"
    "document.getElementById('ptsim-selfcheck').textContent="
    "JSON.stringify({figures:figs,errors:errs,cells:cells,data:ok});});})();";

void pt_report_begin(pt_strbuf *sb, const char *title, const char *subtitle, const char *const *ids,
                     const char *const *titles, int n)
{
    pt_strbuf_append(sb, "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
                         "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>");
    put_text(sb, title);
    pt_strbuf_printf(sb, "</title>\n<style>%s</style>\n<script>%s</script>\n</head>\n<body>\n<header>\n<h1>",
                     style_sheet, self_check);
    put_text(sb, title);
    pt_strbuf_append(sb, "</h1>\n");
    if (subtitle) {
        pt_strbuf_append(sb, "<p class=\"sub\">");
        put_text(sb, subtitle);
        pt_strbuf_append(sb, "</p>\n");
    }
    pt_strbuf_append(sb, "<nav><ul>");
    for (int k = 0; k < n; k++) {
        pt_strbuf_append(sb, "<li><a href=\"#");
        put_text(sb, ids[k]);
        pt_strbuf_append(sb, "\">");
        put_text(sb, titles[k]);
        pt_strbuf_append(sb, "</a></li>");
    }
    pt_strbuf_append(sb, "</ul></nav>\n</header>\n<main>\n");
}

/* the position of the last "<section" not followed by its "</section>" in sb: 1 when open */
static int section_open(const pt_strbuf *sb)
{
    if (!sb->data) return 0;
    const char *open = NULL, *close = NULL;
    for (const char *p = strstr(sb->data, "<section"); p; p = strstr(p + 1, "<section")) open = p;
    for (const char *p = strstr(sb->data, "</section>"); p; p = strstr(p + 1, "</section>")) close = p;
    return open && (!close || close < open);
}

void pt_report_section(pt_strbuf *sb, const char *id, const char *title)
{
    if (section_open(sb)) pt_strbuf_append(sb, "</section>\n");
    pt_strbuf_append(sb, "<section id=\"");
    put_text(sb, id);
    pt_strbuf_append(sb, "\">\n<h2>");
    put_text(sb, title);
    pt_strbuf_append(sb, "</h2>\n");
}

void pt_report_heading(pt_strbuf *sb, const char *text)
{
    pt_strbuf_append(sb, "<h3>");
    put_text(sb, text);
    pt_strbuf_append(sb, "</h3>\n");
}

void pt_report_paragraph(pt_strbuf *sb, const char *text, int note)
{
    pt_strbuf_append(sb, note ? "<p class=\"note\">" : "<p>");
    put_text(sb, text);
    pt_strbuf_append(sb, "</p>\n");
}

void pt_report_table_begin(pt_strbuf *sb, const char *caption, const char *const *headers, int n)
{
    pt_strbuf_append(sb, "<div class=\"tw\"><table>");
    if (caption) {
        pt_strbuf_append(sb, "<caption>");
        put_text(sb, caption);
        pt_strbuf_append(sb, "</caption>");
    }
    pt_strbuf_append(sb, "\n<thead><tr>");
    for (int k = 0; k < n; k++) {
        pt_strbuf_append(sb, "<th scope=\"col\">");
        put_text(sb, headers[k]);
        pt_strbuf_append(sb, "</th>");
    }
    pt_strbuf_append(sb, "</tr></thead>\n<tbody>\n");
}

void pt_report_table_row(pt_strbuf *sb, const pt_report_cell *cells, int n)
{
    pt_strbuf_append(sb, "<tr>");
    for (int k = 0; k < n; k++) {
        const pt_report_cell *c = &cells[k];
        pt_strbuf_append(sb, c->header ? "<th scope=\"row\"" : "<td");
        if (c->key) {
            pt_strbuf_append(sb, " data-key=\"");
            put_text(sb, c->key);
            pt_strbuf_append(sb, "\"");
        }
        if (c->scale != 0.0) pt_strbuf_printf(sb, " data-scale=\"%.17g\"", c->scale);
        pt_strbuf_append(sb, ">");
        put_text(sb, c->text);
        pt_strbuf_append(sb, c->header ? "</th>" : "</td>");
    }
    pt_strbuf_append(sb, "</tr>\n");
}

void pt_report_table_end(pt_strbuf *sb) { pt_strbuf_append(sb, "</tbody></table></div>\n"); }

void pt_report_grid_begin(pt_strbuf *sb, int columns)
{
    pt_strbuf_printf(sb, "<div class=\"grid\" style=\"--cols:%d\">\n", columns > 0 ? columns : 1);
}

void pt_report_grid_end(pt_strbuf *sb) { pt_strbuf_append(sb, "</div>\n"); }

/* 1 when s[0..n) at p starts with the literal lit */
static int at(const char *p, const char *end, const char *lit)
{
    size_t k = strlen(lit);
    return (size_t)(end - p) >= k && memcmp(p, lit, k) == 0;
}

/* skips one attribute name="value" at p (p at its name); returns the position after it */
static const char *skip_attribute(const char *p, const char *end)
{
    while (p < end && *p != '"') p++;
    if (p < end) p++;
    while (p < end && *p != '"') p++;
    return p < end ? p + 1 : end;
}

pt_status pt_report_figure(pt_strbuf *sb, int index, const char *svg, size_t n, const char *caption, pt_diag *diag)
{
    const char *end = svg + n, *p = svg;
    while (p < end && !at(p, end, "<svg")) p++;
    if (p == end) return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "figure", "not an SVG document", NULL);
    pt_strbuf_append(sb, "<figure>\n<svg class=\"fig\" role=\"img\"");
    p += 4;
    /* the root element's attributes: namespaces and the fixed size dropped, the rest kept */
    while (p < end && *p != '>') {
        if (*p == ' ' || *p == '\n' || *p == '\t' || *p == '\r') {
            p++;
            continue;
        }
        if (at(p, end, "xmlns") || at(p, end, "width=") || at(p, end, "height=") || at(p, end, "version=")) {
            p = skip_attribute(p, end);
            continue;
        }
        const char *q = skip_attribute(p, end);
        pt_strbuf_printf(sb, " %.*s", (int)(q - p), p);
        p = q;
    }
    pt_strbuf_append(sb, ">");
    if (p < end) p++;
    /* the body: indentation collapsed, ids prefixed */
    const char *run = p;
    while (p < end) {
        if (*p == '\n') {
            if (p > run) pt_strbuf_printf(sb, "%.*s", (int)(p - run), run);
            while (p < end && (*p == '\n' || *p == ' ' || *p == '\t' || *p == '\r')) p++;
            pt_strbuf_append(sb, " ");
            run = p;
        } else if ((p > svg && (p[-1] == ' ' || p[-1] == '\n') && at(p, end, "id=\"")) || at(p, end, "url(#")) {
            p += *p == 'i' ? 4 : 5; /* past id=" or url(# */
            pt_strbuf_printf(sb, "%.*sf%d-", (int)(p - run), run, index);
            run = p;
        } else {
            p++;
        }
    }
    if (p > run) pt_strbuf_printf(sb, "%.*s", (int)(p - run), run);
    pt_strbuf_append(sb, "\n");
    if (caption) {
        pt_strbuf_append(sb, "<figcaption>");
        put_text(sb, caption);
        pt_strbuf_append(sb, "</figcaption>\n");
    }
    pt_strbuf_append(sb, "</figure>\n");
    return PT_OK;
}

void pt_report_figure_missing(pt_strbuf *sb, const char *text)
{
    pt_strbuf_append(sb, "<figure><p class=\"note\">");
    put_text(sb, text);
    pt_strbuf_append(sb, "</p></figure>\n");
}

void pt_report_end(pt_strbuf *sb, const char *data_json)
{
    if (section_open(sb)) pt_strbuf_append(sb, "</section>\n");
    pt_strbuf_append(sb, "</main>\n<script type=\"application/json\" id=\"ptsim-data\">");
    put_replaced(sb, data_json ? data_json : "null", json_escape);
    pt_strbuf_append(sb, "</script>\n<pre id=\"ptsim-selfcheck\" hidden></pre>\n</body>\n</html>\n");
}
