/* Status codes and the one-line diagnostic: every status has a message and a name, the
 * diagnostic helpers keep their strings bounded, and pt_io_format_diag renders
 * "FILE:LINE:COL: field.path: reason (got X, expected Y); hint" with control characters
 * replaced, so an error is always exactly one line. Expected strings are written out by hand
 * from that format. */
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "pt/pt_io.h"
#include "pt/pt_status.h"

static void test_every_status_has_message_and_name(void **state)
{
    (void)state;
    for (int i = 0; i < PT_STATUS_COUNT_; i++) {
        const char *m = pt_status_message((pt_status)i), *n = pt_status_name((pt_status)i);
        assert_non_null(m);
        assert_non_null(n);
        assert_true(strlen(m) > 0);
        assert_true(strncmp(n, "PT_", 3) == 0);
        for (int j = 0; j < i; j++) { /* names and messages are distinct */
            assert_string_not_equal(n, pt_status_name((pt_status)j));
            assert_string_not_equal(m, pt_status_message((pt_status)j));
        }
    }
    assert_string_equal(pt_status_name(PT_OK), "PT_OK");
    assert_string_equal(pt_status_name(PT_ERR_NOT_MONOTONIC), "PT_ERR_NOT_MONOTONIC");
    assert_string_equal(pt_status_message(PT_STATUS_COUNT_), "unknown status");
    assert_string_equal(pt_status_message((pt_status)-1), "unknown status");
    assert_string_equal(pt_status_name((pt_status)999), "PT_UNKNOWN");
}

static void test_diag_helpers(void **state)
{
    (void)state;
    pt_diag d;
    pt_diag_clear(&d);
    assert_int_equal(d.status, PT_OK);
    assert_string_equal(d.field, "");
    assert_int_equal(pt_diag_fail_value(&d, PT_ERR_OUT_OF_RANGE, "vehicle.mass_kg", "must be positive", -1.0, "> 0"),
                     PT_ERR_OUT_OF_RANGE);
    assert_true(d.has_got);
    assert_near(d.got_value, -1.0, 0);
    /* a plain failure drops an earlier number */
    pt_diag_fail(&d, PT_ERR_MISSING, "x", NULL, NULL);
    assert_false(d.has_got);
    assert_null(d.reason);
    pt_diag_set_field_index(&d, "transmission.gear_ratios", 12, NULL);
    assert_string_equal(d.field, "transmission.gear_ratios[12]");
    pt_diag_set_field_index(&d, "engine.curve", 0, ".torque_nm");
    assert_string_equal(d.field, "engine.curve[0].torque_nm");
    pt_diag_prefix_field(&d, "hybrid");
    assert_string_equal(d.field, "hybrid.engine.curve[0].torque_nm");
    /* bounded copies */
    char big[1000];
    memset(big, 'a', sizeof big - 1);
    big[sizeof big - 1] = '\0';
    pt_diag_set_got_text(&d, big);
    assert_int_equal(strlen(d.got_text), PT_DIAG_TEXT_MAX - 1);
    pt_diag_set_hint(&d, big);
    assert_int_equal(strlen(d.hint), PT_DIAG_TEXT_MAX - 1);
    pt_diag_fail(&d, PT_ERR_PARSE, big, NULL, NULL);
    assert_int_equal(strlen(d.field), PT_DIAG_FIELD_MAX - 1);
    pt_diag_set_field_index(&d, big, 3, NULL);
    assert_int_equal(strlen(d.field), PT_DIAG_FIELD_MAX - 1);
    /* NULL diagnostics are allowed everywhere */
    assert_int_equal(pt_diag_fail(NULL, PT_ERR_IO, "f", "r", "e"), PT_ERR_IO);
    assert_int_equal(pt_diag_fail_value(NULL, PT_ERR_IO, "f", "r", 1.0, "e"), PT_ERR_IO);
    pt_diag_clear(NULL);
    pt_diag_set_field_index(NULL, "a", 1, "b");
    pt_diag_prefix_field(NULL, "a");
    pt_diag_set_got_text(NULL, "a");
    pt_diag_set_hint(NULL, "a");
}

static void format(const pt_diag *d, char *buf, size_t cap) { pt_io_format_diag(d, buf, cap); }

static void test_format(void **state)
{
    (void)state;
    pt_diag d;
    char line[512];
    pt_diag_clear(&d);
    pt_diag_fail_value(&d, PT_ERR_OUT_OF_RANGE, "transmission.efficiency", "must be a fraction", 1.5, "0 < value <= 1");
    snprintf(d.file, sizeof d.file, "car.yaml");
    d.line = 14;
    d.column = 15;
    format(&d, line, sizeof line);
    assert_string_equal(line, "car.yaml:14:15: transmission.efficiency: must be a fraction (got 1.5, expected 0 < value <= 1)");
    /* text instead of a number, and a hint */
    pt_diag_clear(&d);
    pt_diag_fail(&d, PT_ERR_UNKNOWN_KEY, "vehicle.mass_gk", "unknown key", NULL);
    pt_diag_set_hint(&d, "did you mean 'vehicle.mass_kg'?");
    snprintf(d.file, sizeof d.file, "car.yaml");
    d.line = 3;
    d.column = 3;
    format(&d, line, sizeof line);
    assert_string_equal(line, "car.yaml:3:3: vehicle.mass_gk: unknown key; did you mean 'vehicle.mass_kg'?");
    /* only expected; only got text */
    pt_diag_clear(&d);
    pt_diag_fail(&d, PT_ERR_MISSING, "a.b", "required key missing", "a number");
    format(&d, line, sizeof line);
    assert_string_equal(line, "a.b: required key missing (expected a number)");
    pt_diag_set_got_text(&d, "nothing");
    d.expected = NULL;
    format(&d, line, sizeof line);
    assert_string_equal(line, "a.b: required key missing (got nothing)");
    /* no reason: the status message; no line: no numbers; a line without a column */
    pt_diag_clear(&d);
    d.status = PT_ERR_IO;
    snprintf(d.file, sizeof d.file, "x.csv");
    format(&d, line, sizeof line);
    assert_string_equal(line, "x.csv: cannot read or write file");
    d.line = 7;
    format(&d, line, sizeof line);
    assert_string_equal(line, "x.csv:7: cannot read or write file");
    /* numbers: shortest exact form, whole numbers in full, NaN and infinities by name */
    pt_diag_clear(&d);
    pt_diag_fail_value(&d, PT_ERR_IO, "", "file too large (bytes)", 4720010.0, NULL);
    format(&d, line, sizeof line);
    assert_string_equal(line, "file too large (bytes) (got 4720010)");
    d.got_value = 0.1;
    format(&d, line, sizeof line);
    assert_string_equal(line, "file too large (bytes) (got 0.1)");
    d.got_value = 1.0 / 3.0;
    format(&d, line, sizeof line);
    assert_string_equal(line, "file too large (bytes) (got 0.3333333333333333)");
    d.got_value = NAN;
    format(&d, line, sizeof line);
    assert_string_equal(line, "file too large (bytes) (got NaN)");
    d.got_value = -INFINITY;
    format(&d, line, sizeof line);
    assert_string_equal(line, "file too large (bytes) (got -inf)");
    d.got_value = 2.5e-7;
    format(&d, line, sizeof line);
    assert_string_equal(line, "file too large (bytes) (got 2.5e-07)");
}

static void test_format_one_line(void **state)
{
    (void)state;
    pt_diag d;
    char line[512];
    pt_diag_clear(&d);
    pt_diag_fail(&d, PT_ERR_TYPE, "name", "expected text", NULL);
    pt_diag_set_got_text(&d, "two\nlines\r\tand\x1b[31m colour\x7f");
    snprintf(d.file, sizeof d.file, "bad\nname.yaml");
    d.line = 1;
    d.column = 7;
    format(&d, line, sizeof line);
    assert_string_equal(line, "bad\\nname.yaml:1:7: name: expected text (got two\\nlines\\r\\tand\\x1b[31m colour\\x7f)");
    for (const char *p = line; *p; p++) assert_true((unsigned char)*p >= 0x20 && *p != 0x7f);
    /* truncation keeps the result terminated, and never cuts an escape */
    char small[12];
    memset(small, 'x', sizeof small);
    format(&d, small, sizeof small);
    assert_string_equal(small, "bad\\nname.y");
    char cut[5];
    format(&d, cut, sizeof cut);
    assert_string_equal(cut, "bad"); /* "bad\n" does not fit in 4 */
    char one[1] = {'x'};
    format(&d, one, 1);
    assert_int_equal(one[0], '\0');
    /* C1 controls, bidi overrides and isolates, line separators and bytes that are not UTF-8
     * become escapes; other UTF-8 text stays as it is */
    pt_diag_clear(&d);
    pt_diag_fail(&d, PT_ERR_TYPE, "name", "expected text", NULL);
    pt_diag_set_got_text(&d, "a\xc2\x85" "b \xe2\x80\xae" "evil\xe2\x81\xa6 \xe2\x80\xa8 caf\xc3\xa9 \xff\xc0\xaf \xe2\x82");
    format(&d, line, sizeof line);
    assert_string_equal(line, "name: expected text (got a\\u0085b \\u202eevil\\u2066 \\u2028 caf\xc3\xa9 \\xff\\xc0\\xaf \\xe2\\x82)");
}

/* the UTF-8 decoder refuses what is not UTF-8 (RFC 3629): overlong forms, surrogates, code
 * points beyond U+10FFFF, stray continuation bytes, sequences cut short */
static void test_utf8_decode(void **state)
{
    (void)state;
    unsigned cp = 0;
    assert_int_equal(pt_utf8_decode("A", 1, &cp), 1);
    assert_int_equal(cp, 'A');
    assert_int_equal(pt_utf8_decode("\xc3\xa9", 2, &cp), 2);
    assert_int_equal(cp, 0xE9);
    assert_int_equal(pt_utf8_decode("\xe2\x80\xae", 3, &cp), 3);
    assert_int_equal(cp, 0x202E);
    assert_int_equal(pt_utf8_decode("\xf4\x8f\xbf\xbf", 4, &cp), 4);
    assert_int_equal(cp, 0x10FFFF);
    const char *bad[] = {"\x80", "\xc0\x80", "\xc1\xbf", "\xe0\x80\x80", "\xed\xa0\x80", "\xf0\x80\x80\x80",
                         "\xf4\x90\x80\x80", "\xf5\x80\x80\x80", "\xff", "\xc3", "\xe2\x80", "\xc3("};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) assert_int_equal(pt_utf8_decode(bad[i], strlen(bad[i]), &cp), 0);
    assert_int_equal(pt_utf8_decode("\xc3\xa9", 1, &cp), 0); /* cut short by n */
    assert_true(pt_text_unsafe(0x1B) && pt_text_unsafe(0x9B) && pt_text_unsafe(0x202D) && pt_text_unsafe(0x2069));
    assert_true(!pt_text_unsafe(' ') && !pt_text_unsafe(0xE9) && !pt_text_unsafe(0x2070) && !pt_text_unsafe(0x2029 + 0x100));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_status_has_message_and_name),
        cmocka_unit_test(test_diag_helpers),
        cmocka_unit_test(test_format),
        cmocka_unit_test(test_format_one_line),
        cmocka_unit_test(test_utf8_decode),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
