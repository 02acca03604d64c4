/* main.c - the ptsim command: dispatch to one file per subcommand. No physics here. */
#include "cli.h"

#include <stdlib.h>
#include <string.h>

#include "commands.h"

/* ---- test hook: PTSIM_FAIL_ALLOC=k makes the k-th allocation fail (docs/testing.md) ---------
 * Counts the requests that reach the library's allocator (pt_alloc.h) and refuses the k-th and
 * every later one (so a callee that answers a refusal by asking again, as libcsv does, fails
 * too); the others go to the C library. After the command, a failure that was injected but not
 * reported (exit code 0) is itself reported, so a test sweeping k can stop at the first k that
 * the command no longer reaches. */
static long fail_at, fail_calls;

static int fail_refuse(void) { return ++fail_calls >= fail_at; }

static void *fail_malloc(size_t n, void *ctx)
{
    (void)ctx;
    return fail_refuse() ? NULL : malloc(n);
}

static void *fail_calloc(size_t count, size_t n, void *ctx)
{
    (void)ctx;
    return fail_refuse() ? NULL : calloc(count, n);
}

static void *fail_realloc(void *p, size_t n, void *ctx)
{
    (void)ctx;
    return fail_refuse() ? NULL : realloc(p, n);
}

static void fail_free(void *p, void *ctx)
{
    (void)ctx;
    free(p);
}

static void install_fail_hook(void)
{
    const char *k = getenv("PTSIM_FAIL_ALLOC");
    if (!k || !*k) return;
    char *end;
    long v = strtol(k, &end, 10);
    if (*end || v < 1) return;
    static const pt_allocator a = {fail_malloc, fail_calloc, fail_realloc, fail_free, NULL};
    fail_at = v;
    pt_set_allocator(&a);
}

static int check_fail_hook(int rc)
{
    if (fail_at > 0 && fail_calls >= fail_at && rc == CLI_OK) {
        fprintf(stderr, "ptsim: test hook: allocation %ld failed but the command succeeded\n", fail_at);
        return CLI_RUN_FAILED;
    }
    return rc;
}

typedef struct command {
    const char *name;
    int (*run)(int argc, char **argv);
    const char *summary;
} command;

static const command commands[] = {
#define PT_CLI_COMMAND(name, fn, summary) {name, fn, summary},
    PT_CLI_COMMANDS
#undef PT_CLI_COMMAND
};

static void usage(FILE *f)
{
    fprintf(f, "usage: ptsim COMMAND [ARGS] [--json] [--out DIR] [--set KEY.PATH=VALUE]...\n\n"
               "ptsim - vehicle powertrain systems simulation (after Mashadi & Crolla, Vehicle Powertrain Systems)\n\n"
               "commands:\n");
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        fprintf(f, "  %-12s %s\n", commands[i].name, commands[i].summary);
    fprintf(f, "\n'ptsim COMMAND --help' describes a command; docs/cli.md describes them all.\n"
               "exit codes: 0 success, 1 the run failed, 2 bad input or usage\n");
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        usage(stderr);
        return CLI_BAD_INPUT;
    }
    const char *name = argv[1];
    if (strcmp(name, "--help") == 0 || strcmp(name, "-h") == 0 || strcmp(name, "help") == 0) {
        usage(stdout);
        return CLI_OK;
    }
    if (strcmp(name, "--version") == 0 || strcmp(name, "version") == 0) {
        printf("ptsim %s\n", PTSIM_VERSION);
        return CLI_OK;
    }
    /* test hook (docs/testing.md): PTSIM_FAIL_WRITE=k fails the k-th write of the outputs */
    const char *fail_write = getenv("PTSIM_FAIL_WRITE");
    if (fail_write && *fail_write) cli_outputs_fail_at(atoi(fail_write));
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++) {
        if (strcmp(commands[i].name, name) == 0) {
            install_fail_hook();
            cli_json_init();
            int rc = cli_outputs_finish(commands[i].run(argc - 2, argv + 2));
            if (fflush(stdout) != 0) {
                fprintf(stderr, "ptsim: cannot write to standard output\n");
                return CLI_RUN_FAILED;
            }
            return check_fail_hook(rc == CLI_HELP_SHOWN ? CLI_OK : rc);
        }
    }
    const char *best = NULL;
    int bd = strlen(name) <= 4 ? 2 : 3; /* a typo: at most 1 edit in a short name, 2 in a longer one */
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++) {
        int d = pt_edit_distance(name, commands[i].name);
        if (d < bd) {
            bd = d;
            best = commands[i].name;
        }
    }
    if (best) return cli_usage_error("unknown command '%s'; did you mean '%s'?", name, best);
    return cli_usage_error("unknown command '%s' (see 'ptsim --help')", name);
}
