/* Output sets and plots (src/io/outset.c, src/io/plot.c): a set is complete or absent. A set
 * not committed leaves nothing; a commit whose k-th step fails (the fault hook) leaves the
 * directory exactly as it was, old files with their old content; an input is never replaced;
 * PLplot's fatal error (it cannot open its file) comes back as PT_ERR_IO instead of ending the
 * process, and the next figure draws normally. The CLI test tests/cli/test_outputs.py runs the
 * same guarantees through the real binary. */
#define _POSIX_C_SOURCE 200809L
#include "testutil.h"

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "io_internal.h"
#include "pt/pt_io.h"
#include "pt/pt_plot.h"

static char dir[256];

static int setup(void **state)
{
    (void)state;
    snprintf(dir, sizeof dir, "/tmp/pt_outset_XXXXXX");
    return mkdtemp(dir) ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    DIR *d = opendir(dir);
    struct dirent *e;
    char p[600];
    while (d && (e = readdir(d)))
        if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) {
            snprintf(p, sizeof p, "%s/%s", dir, e->d_name);
            unlink(p);
        }
    if (d) closedir(d);
    return rmdir(dir);
}

/* the directory listing as "name=content;" in name order (small files only) */
static void listing(char *out, size_t cap)
{
    struct dirent **names;
    int n = scandir(dir, &names, NULL, alphasort);
    out[0] = '\0';
    for (int i = 0; i < n; i++) {
        if (names[i]->d_name[0] != '.' || strlen(names[i]->d_name) > 2) {
            char p[600], buf[64] = "";
            snprintf(p, sizeof p, "%s/%s", dir, names[i]->d_name);
            FILE *f = fopen(p, "rb");
            size_t k = f ? fread(buf, 1, sizeof buf - 1, f) : 0;
            buf[k] = '\0';
            if (f) fclose(f);
            size_t len = strlen(out);
            snprintf(out + len, cap - len, "%s=%s;", names[i]->d_name, buf);
        }
        free(names[i]);
    }
    free(names);
}

static void put(const char *name, const char *text)
{
    char p[600];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    FILE *f = fopen(p, "wb");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

static void test_uncommitted_set_leaves_nothing(void **state)
{
    (void)state;
    pt_io_outset *s;
    pt_diag d;
    assert_int_equal(pt_io_outset_create(dir, &s, &d), PT_OK);
    assert_int_equal(pt_io_outset_add(s, "a.csv", "new a", 5, &d), PT_OK);
    assert_int_equal(pt_io_outset_add(s, "b.csv", "new b", 5, &d), PT_OK);
    char l[512];
    listing(l, sizeof l);
    assert_non_null(strstr(l, ".a.csv.tmp.")); /* pending as temporaries only */
    assert_null(strstr(l, "a.csv=new a"));
    pt_io_outset_destroy(s);
    listing(l, sizeof l);
    assert_string_equal(l, "");
}

/* every step of a commit of two files (one replacing an old file) fails once: the directory
 * is as before each time; with no fault the set is in place and no temporary or backup left */
static void test_commit_fault_restores_directory(void **state)
{
    (void)state;
    put("a.csv", "old a");
    char before[512], after[512];
    listing(before, sizeof before);
    int k;
    for (k = 1; k < 100; k++) {
        pt_io_outset *s;
        pt_diag d;
        pt_diag_clear(&d);
        assert_int_equal(pt_io_outset_create(dir, &s, &d), PT_OK);
        pt_io_outset_fail_at(s, k);
        pt_status st = pt_io_outset_add(s, "a.csv", "new a", 5, &d);
        if (st == PT_OK) st = pt_io_outset_add(s, "b.csv", "new b", 5, &d);
        if (st == PT_OK) st = pt_io_outset_commit(s, &d);
        pt_io_outset_destroy(s);
        listing(after, sizeof after);
        if (st == PT_OK) break;
        assert_int_equal(st, PT_ERR_IO);
        assert_non_null(strstr(d.got_text, "No space left"));
        assert_string_equal(after, before);
    }
    /* 2 files x (1 write, fsync, close, rename) + the directory fsync */
    assert_int_equal(k, 10);
    assert_string_equal(after, "a.csv=new a;b.csv=new b;");
}

static void test_input_is_not_replaced(void **state)
{
    (void)state;
    put("in.csv", "input");
    char other[600], p[600];
    snprintf(p, sizeof p, "%s/in.csv", dir);
    snprintf(other, sizeof other, "%s/../%s_link.csv", dir, strrchr(dir, '/') + 1);
    assert_int_equal(link(p, other), 0); /* another name of the same file */
    pt_io_outset *s;
    pt_diag d;
    assert_int_equal(pt_io_outset_create(dir, &s, &d), PT_OK);
    assert_int_equal(pt_io_outset_protect(s, other), PT_OK);
    assert_int_equal(pt_io_outset_protect(s, "/no/such/file"), PT_OK); /* not a file: ignored */
    assert_int_equal(pt_io_outset_add(s, "in.csv", "out", 3, &d), PT_ERR_INVALID_ARG);
    assert_int_equal(pt_io_outset_add(s, "other.csv", "out", 3, &d), PT_OK);
    assert_int_equal(pt_io_outset_commit(s, &d), PT_OK);
    pt_io_outset_destroy(s);
    unlink(other);
    char l[512];
    listing(l, sizeof l);
    assert_string_equal(l, "in.csv=input;other.csv=out;");
}

static void test_plot_error_comes_back(void **state)
{
    (void)state;
    double x[3] = {0, 1, 2}, y[3] = {1, 3, 2};
    pt_plot_series ps = {x, y, 3, "y", PT_PLOT_LINE, 0};
    pt_plot_spec spec = {0};
    spec.series = &ps;
    spec.n_series = 1;
    char *data = NULL;
    size_t size = 0;
    pt_diag d;
    pt_diag_clear(&d);
    /* PLplot cannot open this file: without the handler plexit ends the process here */
    assert_int_equal(pti_plot_render(&spec, "svg", "/nonexistent-dir/x.svg", &data, &size, &d), PT_ERR_IO);
    assert_null(data);
    assert_true(d.got_text[0] != '\0');
    /* the next figure draws normally, into memory */
    assert_int_equal(pti_plot_render(&spec, "svg", NULL, &data, &size, &d), PT_OK);
    assert_true(size > 100);
    assert_memory_equal(data, "<?xml", 5);
    free(data);
    assert_int_equal(pt_plot_write(dir, "fig", &spec, &d), PT_OK);
    struct stat sb;
    char p[600];
    snprintf(p, sizeof p, "%s/fig.png", dir);
    assert_int_equal(stat(p, &sb), 0);
    assert_true(sb.st_size > 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_uncommitted_set_leaves_nothing, setup, teardown),
        cmocka_unit_test_setup_teardown(test_commit_fault_restores_directory, setup, teardown),
        cmocka_unit_test_setup_teardown(test_input_is_not_replaced, setup, teardown),
        cmocka_unit_test_setup_teardown(test_plot_error_comes_back, setup, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
