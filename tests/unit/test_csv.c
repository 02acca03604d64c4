/* CSV tables and cycle files: metadata and comments, quoting, a UTF-8 byte-order mark, CRLF,
 * empty cells, the line and column of every error, and the cycle columns with their units.
 *
 * Expected values are read off the CSV text of each test (line and column counted by hand in
 * the comments) and from exact unit definitions (1 km/h = 1/3.6 m/s, 1 mph = 0.44704 m/s);
 * tolerances are round-off (1e-12 relative).
 */
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "pt/pt_io.h"
#include "pt/pt_series.h"

static pt_status parse(const char *text, pt_csv **csv, pt_diag *diag)
{
    pt_diag_clear(diag);
    return pt_csv_parse(text, strlen(text), "t.csv", csv, diag);
}

/* expects a parse failure at line:column */
static void expect_error(const char *text, int line, int column, const char *reason_part)
{
    pt_csv *csv = NULL;
    pt_diag diag;
    pt_status st = parse(text, &csv, &diag);
    assert_int_equal(st, PT_ERR_PARSE);
    assert_null(csv);
    assert_string_equal(diag.file, "t.csv");
    assert_int_equal(diag.line, line);
    assert_int_equal(diag.column, column);
    assert_non_null(diag.reason);
    if (!strstr(diag.reason, reason_part)) fail_msg("reason '%s' lacks '%s'", diag.reason, reason_part);
}

static void test_metadata_and_comments(void **state)
{
    (void)state;
    const char *text = "# name: udds\n"          /* 1 */
                       "#  source: EPA  \n"     /* 2: value trimmed */
                       "# just a remark\n"      /* 3: no colon, not metadata */
                       "time_s,speed_mps\n"     /* 4 */
                       "0,0\n"                  /* 5 */
                       "# a comment between rows\n"
                       "1,2.5\n"                /* 7 */
                       "\n"                     /* 8: blank */
                       "2,3\n";                 /* 9 */
    pt_csv *csv;
    pt_diag diag;
    assert_int_equal(parse(text, &csv, &diag), PT_OK);
    assert_int_equal(csv->ncols, 2);
    assert_int_equal(csv->nrows, 3);
    assert_string_equal(pt_csv_meta(csv, "name"), "udds");
    assert_string_equal(pt_csv_meta(csv, "source"), "EPA");
    assert_null(pt_csv_meta(csv, "just"));
    assert_int_equal(csv->header_line, 4);
    assert_int_equal(csv->row_line[0], 5);
    assert_int_equal(csv->row_line[1], 7);
    assert_int_equal(csv->row_line[2], 9);
    assert_int_equal(pt_csv_column(csv, "speed_mps"), 1);
    assert_int_equal(pt_csv_column(csv, "grade"), -1);
    assert_near(pt_csv_at(csv, 1, 1), 2.5, 0);
    assert_int_equal(pt_csv_cell_column(csv, 1, 1), 3);
    pt_csv_destroy(csv);
}

static void test_quoting_bom_crlf_empty(void **state)
{
    (void)state;
    const char *text = "\xEF\xBB\xBF"                       /* byte-order mark */
                       "time_s, \"speed, in km/h\" ,grade\r\n" /* quoted name with a comma */
                       "0,\"1.5\",\r\n"                     /* quoted number, empty last cell */
                       " 1 , 2 ,0.01\r\n";                  /* spaces around numbers */
    pt_csv *csv;
    pt_diag diag;
    assert_int_equal(parse(text, &csv, &diag), PT_OK);
    assert_string_equal(csv->names[0], "time_s"); /* the BOM is not part of the name */
    assert_string_equal(csv->names[1], "speed, in km/h");
    assert_string_equal(csv->names[2], "grade");
    assert_int_equal(csv->nrows, 2);
    assert_near(pt_csv_at(csv, 0, 1), 1.5, 0);
    assert_true(isnan(pt_csv_at(csv, 0, 2))); /* empty cell */
    assert_near(pt_csv_at(csv, 1, 0), 1, 0);
    assert_near(pt_csv_at(csv, 1, 2), 0.01, 0);
    /* header columns: "time_s," is 7 characters, so the second name starts at column 8 */
    assert_int_equal(csv->header_col[1], 8);
    pt_csv_destroy(csv);
}

/* old Mac files end lines with a lone CR: rows still get their own line numbers (found by
 * fuzz_csv: every row was reported on line 1) */
static void test_cr_line_endings(void **state)
{
    (void)state;
    pt_csv *csv;
    pt_diag diag;
    assert_int_equal(parse("a,b\r1,2\r3,4\r", &csv, &diag), PT_OK);
    assert_int_equal(csv->nrows, 2);
    assert_int_equal(csv->header_line, 1);
    assert_int_equal(csv->row_line[0], 2);
    assert_int_equal(csv->row_line[1], 3);
    pt_csv_destroy(csv);
    expect_error("a,b\r1,2\r3,x\r", 3, 3, "not a number");
    /* mixed endings: LF, CR LF, CR */
    assert_int_equal(parse("a,b\n1,2\r\n3,4\r5,6", &csv, &diag), PT_OK);
    assert_int_equal(csv->nrows, 3);
    assert_int_equal(csv->row_line[2], 4);
    pt_csv_destroy(csv);
}

static void test_errors_with_position(void **state)
{
    (void)state;
    expect_error("", 1, 1, "empty file");
    expect_error("# only a comment\n", 1, 1, "empty file");
    expect_error("a,b\n", 1, 1, "no data rows");
    expect_error("a,b\n1,2\n3,x\n", 3, 3, "not a number");          /* x: line 3, column 3 */
    expect_error("a,b\n1,2\n\"3,0\",4\n", 3, 1, "not a number");    /* "3,0" is one quoted cell */
    expect_error("a,b\n1,2\n\"3\",y\n", 3, 5, "not a number");      /* after a quoted cell */
    expect_error("a,b\n1,2\n3,4,5\n", 3, 5, "ragged");              /* the extra field */
    expect_error("a,b\n1,2\n3\n", 3, 2, "ragged");                  /* the end of a short row */
    expect_error("a,b\n1,1e999\n", 2, 3, "out of range"); /* a number, too large for a double */
    expect_error("a,b\n1,-1e999\n", 2, 3, "out of range");
    expect_error("a,b\n1,inf\n", 2, 3, "finite");
    expect_error("a,b\n1,\"2\n", 2, 3, "unterminated"); /* at the opening quote */
    expect_error("a,a\n1,2\n", 1, 3, "duplicate column");
    expect_error("a,,b\n1,2,3\n", 1, 3, "empty column name");
    expect_error("a,b\n1,2\n\x01\x02", 3, 1, "binary");
    /* an embedded NUL (size given explicitly) */
    pt_csv *csv = NULL;
    pt_diag diag;
    pt_diag_clear(&diag);
    const char nul[] = "a,b\n1,2\n3,\0\n";
    assert_int_equal(pt_csv_parse(nul, sizeof nul - 1, "t.csv", &csv, &diag), PT_ERR_PARSE);
    assert_int_equal(diag.line, 3);
    assert_int_equal(diag.column, 3);
    assert_non_null(strstr(diag.reason, "binary"));
    /* the message names the column of a bad cell */
    assert_int_equal(parse("time_s,speed_kmh\n0,0\n1,fast\n", &csv, &diag), PT_ERR_PARSE);
    assert_string_equal(diag.field, "speed_kmh");
    assert_string_equal(diag.got_text, "fast");
    char line[512];
    pt_io_format_diag(&diag, line, sizeof line);
    assert_string_equal(line, "t.csv:3:3: speed_kmh: not a number (got fast, expected a decimal number)");
}

static pt_status cycle(const char *text, pt_series **s, pt_diag *diag)
{
    pt_diag_clear(diag);
    return pt_io_cycle_parse(text, strlen(text), "c.csv", s, diag);
}

static void test_cycle_columns(void **state)
{
    (void)state;
    pt_series *s;
    pt_diag diag;
    assert_int_equal(cycle("time_s,speed_kmh\n0,0\n1,36\n2,72\n", &s, &diag), PT_OK);
    assert_int_equal(s->n, 3);
    assert_rel(s->speed_mps[1], 10.0, 1e-12); /* 36 km/h = 10 m/s */
    assert_false(s->has_grade);
    pt_series_destroy(s);
    assert_int_equal(cycle("time_s,speed_mph,grade_pct\n0,0,0\n1,10,5\n", &s, &diag), PT_OK);
    assert_rel(s->speed_mps[1], 4.4704, 1e-12); /* 10 mph */
    assert_rel(s->grade[1], 0.05, 1e-12);       /* 5 % */
    assert_true(s->has_grade);
    pt_series_destroy(s);
    assert_int_equal(cycle("speed_mps,time_s,grade\n0,0,0\n3,1,-0.02\n", &s, &diag), PT_OK); /* any order */
    assert_near(s->speed_mps[1], 3, 0);
    assert_near(s->grade[1], -0.02, 0);
    pt_series_destroy(s);

    /* unknown column: lists the accepted ones, at the header cell */
    assert_int_equal(cycle("time_s,speed_kph\n0,0\n1,1\n", &s, &diag), PT_ERR_PARSE);
    assert_int_equal(diag.line, 1);
    assert_int_equal(diag.column, 8);
    assert_string_equal(diag.got_text, "speed_kph");
    assert_non_null(strstr(diag.expected, "speed_kmh"));
    assert_non_null(strstr(diag.expected, "grade_pct"));
    /* time going backwards: the line and column of the offending cell */
    assert_int_equal(cycle("time_s,speed_kmh\n0,0\n2,5\n1,3\n", &s, &diag), PT_ERR_NOT_MONOTONIC);
    assert_string_equal(diag.field, "time_s");
    assert_int_equal(diag.line, 4);
    assert_int_equal(diag.column, 1);
    assert_near(diag.got_value, 1, 0);
    /* a negative speed is reported in the file's unit (km/h), at its cell */
    assert_int_equal(cycle("time_s,speed_kmh\n0,0\n1,-18\n", &s, &diag), PT_ERR_OUT_OF_RANGE);
    assert_string_equal(diag.field, "speed_kmh");
    assert_rel(diag.got_value, -18, 1e-12);
    assert_int_equal(diag.column, 3);
    /* a percentage in the fraction column */
    assert_int_equal(cycle("time_s,speed_kmh,grade\n0,0,0\n1,5,3\n", &s, &diag), PT_ERR_OUT_OF_RANGE);
    assert_string_equal(diag.field, "grade");
    assert_int_equal(diag.line, 3);
    /* an empty speed cell */
    assert_int_equal(cycle("time_s,speed_kmh\n0,0\n1,\n", &s, &diag), PT_ERR_PARSE);
    assert_int_equal(diag.line, 3);
    assert_int_equal(diag.column, 3);
    /* missing columns, two speeds, one sample */
    assert_int_equal(cycle("time_s,grade\n0,0\n1,0\n", &s, &diag), PT_ERR_PARSE);
    assert_int_equal(cycle("time_s,speed_kmh,speed_mps\n0,0,0\n1,1,1\n", &s, &diag), PT_ERR_PARSE);
    assert_int_equal(cycle("time_s,speed_kmh\n0,0\n", &s, &diag), PT_ERR_SIZE);
}

/* Every cell must read back as strtod reads its text, bit for bit (the sign of zero too): the
 * parser's fast path (short decimals, |exponent| <= 22) and its fall-back to strtod (long
 * significands, large exponents, hexadecimal) both. The cells are drawn from a fixed-seed
 * generator over those forms, one per row, with quoted rows mixed in (libcsv's path). */
static unsigned next_rand(unsigned *s)
{
    *s = *s * 1103515245u + 12345u;
    return (*s >> 16) & 0x7FFFu;
}

static void random_number_text(unsigned *seed, char *out, size_t cap)
{
    char digits[40];
    int nd = 1 + (int)(next_rand(seed) % 24); /* 1..24 digits: some past 19, some past 2^53 */
    for (int i = 0; i < nd; i++) digits[i] = (char)('0' + next_rand(seed) % 10);
    digits[nd] = '\0';
    int point = (int)(next_rand(seed) % (unsigned)(nd + 2)) - 1; /* -1: none; nd: trailing point */
    const char *sign = (const char *[]){"", "-", "+", ""}[next_rand(seed) % 4];
    char mant[48];
    if (point < 0) snprintf(mant, sizeof mant, "%s%s", sign, digits);
    else snprintf(mant, sizeof mant, "%s%.*s.%s", sign, point, digits, digits + point);
    int ekind = (int)(next_rand(seed) % 4);
    if (ekind == 0) {
        snprintf(out, cap, "%s", mant);
    } else {
        int e = (int)(next_rand(seed) % 70) - 35; /* inside and outside |e| <= 22 */
        snprintf(out, cap, "%s%c%s%d", mant, ekind == 1 ? 'e' : 'E', ekind == 3 && e >= 0 ? "+" : "", e);
    }
}

static void test_numbers_read_as_strtod(void **state)
{
    (void)state;
    enum { N = 20000 };
    static char text[N * 64 + 64];
    static char cells[N][48];
    size_t pos = (size_t)snprintf(text, sizeof text, "a,b\n");
    unsigned seed = 20261218u;
    const char *fixed[] = {"-0", "0", "0.0", "-0.0", "9007199254740992", "9007199254740993", "1e22", "1e23",
                           "123456789012345678e-22", "0x1p3", "4.9e-324", "1.7976931348623157e308",
                           ".5", "5.", "-.25e1", "00000000000000000000001", "1e-22"};
    int nfixed = (int)(sizeof fixed / sizeof *fixed);
    for (int i = 0; i < N; i++) {
        if (i < nfixed) snprintf(cells[i], sizeof cells[i], "%s", fixed[i]);
        else random_number_text(&seed, cells[i], sizeof cells[i]);
        /* every 7th row quoted: those rows go through libcsv */
        pos += (size_t)snprintf(text + pos, sizeof text - pos, i % 7 == 3 ? "%d,\"%s\"\n" : "%d, %s\n", i, cells[i]);
    }
    pt_csv *csv;
    pt_diag diag;
    assert_int_equal(parse(text, &csv, &diag), PT_OK);
    assert_int_equal(csv->nrows, N);
    for (int i = 0; i < N; i++) {
        double want = strtod(cells[i], NULL), got = pt_csv_at(csv, i, 1);
        if (memcmp(&want, &got, sizeof want) != 0)
            fail_msg("row %d: '%s' read as %.17g, strtod gives %.17g", i, cells[i], got, want);
        assert_int_equal(pt_csv_cell_column(csv, i, 1), (int)snprintf(NULL, 0, "%d,", i) + 1);
    }
    pt_csv_destroy(csv);
}

static void test_builtin_cycles(void **state)
{
    (void)state;
    assert_true(pt_io_builtin_cycle_count() >= 20);
    assert_true(pt_io_builtin_cycle_exists("udds"));
    assert_true(pt_io_builtin_cycle_exists("wltc3b")); /* aliases */
    assert_true(pt_io_builtin_cycle_exists("wltc3a"));
    assert_false(pt_io_builtin_cycle_exists("no_such_cycle"));
    const char *prev = "";
    for (int i = 0; i < pt_io_builtin_cycle_count(); i++) { /* alphabetical */
        const char *name = pt_io_builtin_cycle_name(i);
        assert_true(strcmp(prev, name) < 0);
        prev = name;
    }
    assert_null(pt_io_builtin_cycle_name(-1));
    pt_series *s;
    pt_diag diag;
    pt_diag_clear(&diag);
    /* UDDS: 1369 s (40 CFR 86 App. I) */
    assert_int_equal(pt_io_cycle_load("udds", &s, &diag), PT_OK);
    assert_near(s->time_s[s->n - 1] - s->time_s[0], 1369, 0);
    pt_series_destroy(s);
    assert_int_equal(pt_io_cycle_load("no_such_cycle", &s, &diag), PT_ERR_INVALID_ARG);
    assert_string_equal(diag.got_text, "no_such_cycle");
    pt_diag_clear(&diag);
    assert_int_equal(pt_io_cycle_load("/no/such/file.csv", &s, &diag), PT_ERR_IO);
    assert_string_equal(diag.file, "/no/such/file.csv");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_metadata_and_comments), cmocka_unit_test(test_quoting_bom_crlf_empty),
        cmocka_unit_test(test_errors_with_position),  cmocka_unit_test(test_cr_line_endings),
        cmocka_unit_test(test_cycle_columns),
        cmocka_unit_test(test_builtin_cycles),        cmocka_unit_test(test_numbers_read_as_strtod),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
