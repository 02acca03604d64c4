/* bondgraph_dot.c - a bond graph drawn for Graphviz: the DOT text (pure text) and its SVG
 * rendering by the `dot` program.
 *
 * Every bond is one edge from its first end to its second (the power direction) with a half
 * arrow at the head; the causal stroke, a bar, is at the end that receives the effort (the end
 * away from the element that sets it): arrowhead "teelhalfopen" (stroke and half arrow at the
 * head) or arrowtail "tee" (stroke at the tail). The label of an element is its type and name, an
 * MTF or MGY marked as such, a nonlinear R or C with its law.
 */
#define _POSIX_C_SOURCE 200809L
#include "io_internal.h"
#include "pt/pt_alloc.h"
#include "pt/pt_bondgraph_io.h"
#include "pt/pt_io.h"

#include <errno.h>
#include <fcntl.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

extern char **environ;

/* a DOT string literal's text: quotes and backslashes escaped */
static void dot_text(pt_strbuf *sb, const char *s)
{
    char buf[2 * PT_BG_NAME_MAX + 2];
    size_t n = 0;
    for (; *s && n + 3 < sizeof buf; s++) {
        if (*s == '"' || *s == '\\') buf[n++] = '\\';
        buf[n++] = *s;
    }
    buf[n] = '\0';
    pt_strbuf_append(sb, buf);
}

void pt_io_bg_dot(const pt_bg_model *m, const char *title, pt_strbuf *sb)
{
    pt_strbuf_append(sb, "digraph bondgraph {\n  label=\"");
    dot_text(sb, title ? title : "");
    pt_strbuf_append(sb, "\";\n  rankdir=LR;\n  node [shape=plaintext];\n");
    int ne = pt_bg_model_element_count(m);
    for (int k = 0; k < ne; k++) {
        pt_bg_kind kind = pt_bg_model_element_kind(m, k);
        const pt_bg_law *law = pt_bg_model_element_law(m, k);
        const char *type = pt_bg_kind_name(kind);
        if (pt_bg_model_element_modulated(m, k)) type = kind == PT_BG_TF ? "MTF" : "MGY";
        pt_strbuf_printf(sb, "  %s [label=\"%s: %s", pt_bg_model_element_name(m, k), type, pt_bg_model_element_name(m, k));
        if (law->kind != PT_BG_LAW_LINEAR) pt_strbuf_printf(sb, " (%s)", pt_bg_law_name(law->kind));
        pt_strbuf_append(sb, "\"];\n");
    }
    for (int b = 0; b < pt_bg_model_bond_count(m); b++) {
        int from, to;
        pt_bg_model_bond_ends(m, b, &from, &to);
        int setter = pt_bg_model_bond_effort_from(m, b);
        /* the stroke is at the end away from the setter */
        pt_strbuf_printf(sb, "  %s -> %s [dir=both, arrowhead=%s, arrowtail=%s, label=\"%d\"];\n",
                         pt_bg_model_element_name(m, from), pt_bg_model_element_name(m, to),
                         setter == from ? "teelhalfopen" : "lhalfopen", setter == to ? "tee" : "none", b);
    }
    pt_strbuf_append(sb, "}\n");
}

pt_status pt_io_dot_render_svg(const char *dot, size_t len, pt_strbuf *svg, pt_diag *diag)
{
    char in_path[] = "/tmp/ptsim_dot_XXXXXX";
    int fd = mkstemp(in_path);
    if (fd < 0) return pt_diag_fail(diag, PT_ERR_IO, "graph.dot", "cannot create a temporary file", strerror(errno));
    size_t done = 0;
    while (done < len) {
        ssize_t w = write(fd, dot + done, len - done);
        if (w <= 0) break;
        done += (size_t)w;
    }
    close(fd);
    char out_path[sizeof in_path + 4];
    snprintf(out_path, sizeof out_path, "%s.svg", in_path);
    pt_status st = PT_OK;
    if (done != len) st = pt_diag_fail(diag, PT_ERR_IO, "graph.dot", "cannot write a temporary file", NULL);
    pid_t pid = 0;
    char a0[] = "dot", a1[] = "-Tsvg", a3[] = "-o";
    char *argv[] = {a0, a1, in_path, a3, out_path, NULL};
    posix_spawn_file_actions_t fa;
    int spawn_rc = 0;
    if (st == PT_OK) {
        posix_spawn_file_actions_init(&fa);
        posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
        posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
        spawn_rc = posix_spawnp(&pid, "dot", &fa, NULL, argv, environ);
        posix_spawn_file_actions_destroy(&fa);
        if (spawn_rc != 0)
            st = pt_diag_fail(diag, PT_ERR_UNSUPPORTED, "dot", "the Graphviz program `dot` is not available",
                              strerror(spawn_rc));
    }
    int status = 0;
    if (st == PT_OK && (waitpid(pid, &status, 0) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0))
        st = pt_diag_fail(diag, WIFEXITED(status) && WEXITSTATUS(status) == 127 ? PT_ERR_UNSUPPORTED : PT_ERR_IO, "dot",
                          "the Graphviz program `dot` failed", NULL);
    if (st == PT_OK) {
        FILE *f = fopen(out_path, "rb");
        if (!f) {
            st = pt_diag_fail(diag, PT_ERR_IO, "dot", "`dot` wrote no SVG", NULL);
        } else {
            char buf[4096];
            size_t n;
            while ((n = fread(buf, 1, sizeof buf - 1, f)) > 0) {
                buf[n] = '\0';
                pt_strbuf_append(svg, buf);
            }
            fclose(f);
            if (svg->failed) st = pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
        }
    }
    unlink(in_path);
    unlink(out_path);
    return st;
}
