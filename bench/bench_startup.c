/* bench_startup.c - a whole ptsim process, start to exit, as a user meets it.
 *
 * Each sample forks and execs the ptsim built beside this benchmark (PTSIM_EXE) with its output
 * sent to /dev/null and waits for it: the figure is the wall time of the process, loader and
 * library start-up included. Rows: an empty C program for the floor of fork + exec (/bin/true),
 * `ptsim --version`, and a UDDS cycle run with --json. The target is a cycle run in 5 ms. */
#define _POSIX_C_SOURCE 200809L
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include "benchutil.h"

#ifndef PTSIM_EXE
#define PTSIM_EXE "ptsim"
#endif

typedef struct proc {
    char *argv[8]; /* writable copies: execv takes char *const[] */
    int failures;
} proc;

static void run_process(void *ctx)
{
    proc *p = ctx;
    pid_t pid = fork();
    if (pid == 0) {
        int fd = open("/dev/null", O_WRONLY);
        if (fd >= 0) dup2(fd, 1), dup2(fd, 2);
        execv(p->argv[0], p->argv);
        _exit(127);
    }
    int status = 0;
    if (pid < 0 || waitpid(pid, &status, 0) < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) p->failures++;
}

static void row(const char *name, const char *const *argv)
{
    static char text[8][512];
    proc p = {{NULL}, 0};
    for (int k = 0; k < 7 && argv[k]; k++) {
        snprintf(text[k], sizeof text[k], "%s", argv[k]);
        p.argv[k] = text[k];
    }
    double lo, hi;
    double med = bench_time(run_process, &p, 1, 41, &lo, &hi);
    bench_report(name, med, lo, hi, "ms", 1e3, (double)p.failures);
}

int main(void)
{
    const char *const empty[] = {"/bin/true", NULL};
    const char *const version[] = {PTSIM_EXE, "--version", NULL};
    const char *const run[] = {PTSIM_EXE, "run", PT_SOURCE_DIR "/data/vehicles/compact_gasoline.yaml",
                               "--cycle",  "udds", "--json", NULL};
    row("process floor: /bin/true (fork + exec + wait)", empty);
    row("ptsim --version, whole process", version);
    row("ptsim run compact_gasoline --cycle udds --json, whole process", run);
    return 0;
}
