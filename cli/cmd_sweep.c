/* cmd_sweep.c - `ptsim sweep SPEC.yaml --out RESULTS.sqlite`: every design of a spec into an
 * SQLite database over threads (and over MPI ranks, cli/sweep_mpi.c), resumable chunk by chunk,
 * and the Pareto front of two outputs. The work is in the pt_app library (src/app); this file
 * checks the arguments, reports progress on a terminal and prints the summary. */
#define _GNU_SOURCE /* dladdr */
#include "cli.h"
#include "commands.h"
#include "pt/pt_sweep.h"

#include <dlfcn.h>
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static void progress(void *ctx, int done, int n)
{
    (void)ctx;
    fprintf(stderr, "\rsweep: %d / %d designs", done, n);
    if (done == n) fprintf(stderr, "\n");
}

/* ---- MPI: the module is loaded only when mpirun or srun started this process ---------------- */

typedef int (*mpi_init_fn)(pt_sweep_comm *comm);
typedef void (*mpi_finish_fn)(int failed);

typedef struct mpi_module {
    void *handle;
    mpi_finish_fn finish;
    pt_sweep_comm comm;
} mpi_module;

static int launched_by_mpi(void)
{
    return getenv("OMPI_COMM_WORLD_SIZE") || getenv("PMIX_RANK") || getenv("PMI_RANK");
}

/* loads ptsim_mpi.so and starts MPI; 0, or CLI_BAD_INPUT with the message. The module lies
 * beside the code of the sweep (the build tree: ptsim, or libptsim_app when ptsim links the
 * shared libraries) or in the installed libdir. */
static int mpi_start(mpi_module *m)
{
    memset(m, 0, sizeof m[0]);
    Dl_info dl;
    void *self = NULL;
    int (*probe)(void) = pt_sweep_output_count;
    memcpy(&self, &probe, sizeof self < sizeof probe ? sizeof self : sizeof probe);
    char path[PT_DIAG_FILE_MAX + 32];
    if (!dladdr(self, &dl) || !dl.dli_fname) return cli_usage_error("sweep: started by mpirun, but the MPI module cannot be found");
    const char *slash = strrchr(dl.dli_fname, '/');
    snprintf(path, sizeof path, "%.*s/ptsim_mpi.so", slash ? (int)(slash - dl.dli_fname) : 1, slash ? dl.dli_fname : ".");
    if (access(path, R_OK) != 0) snprintf(path, sizeof path, "%s/ptsim_mpi.so", PTSIM_INSTALL_LIBDIR);
    m->handle = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!m->handle) return cli_usage_error("sweep: started by mpirun, but the MPI module does not load (%s)", dlerror());
    void *pi = dlsym(m->handle, "ptsim_mpi_init"), *pf = dlsym(m->handle, "ptsim_mpi_finish");
    mpi_init_fn init = NULL;
    if (pi) memcpy(&init, &pi, sizeof init);
    if (pf) memcpy(&m->finish, &pf, sizeof m->finish);
    if (!init || !m->finish || init(&m->comm) != 0) {
        dlclose(m->handle);
        m->handle = NULL;
        return cli_usage_error("sweep: started by mpirun, but MPI did not start");
    }
    /* one voice: rank 0 prints, the others compute */
    if (m->comm.rank != 0 && (!freopen("/dev/null", "w", stdout) || !freopen("/dev/null", "w", stderr))) return CLI_RUN_FAILED;
    return CLI_OK;
}

static void mpi_stop(mpi_module *m)
{
    if (!m->handle) return;
    m->finish(0);
    /* the module stays loaded: Open MPI's atexit handlers live in it */
}

/* the folder of path ("." for a bare name) into dir */
static void folder_of(const char *path, char *dir, size_t cap)
{
    const char *slash = strrchr(path, '/');
    if (!slash)
        snprintf(dir, cap, ".");
    else if (slash == path)
        snprintf(dir, cap, "/");
    else
        snprintf(dir, cap, "%.*s", (int)(slash - path), path);
}

int cli_sweep_load(const char *spec_path, pt_sweep_spec **spec, pt_sweep_base **base)
{
    pt_diag diag;
    pt_diag_clear(&diag);
    *spec = NULL;
    *base = NULL;
    if (pt_sweep_spec_load(spec_path, spec, &diag) != PT_OK) return cli_fail(&diag, CLI_BAD_INPUT);
    if (pt_sweep_base_create(*spec, base, &diag) != PT_OK) {
        pt_sweep_spec_destroy(*spec);
        *spec = NULL;
        return cli_fail(&diag, CLI_BAD_INPUT);
    }
    return CLI_OK;
}

/* splits "A,B" into a and b (each at most cap bytes); 0 or CLI_BAD_INPUT */
static int split_pair(const char *s, char *a, char *b, size_t cap)
{
    const char *comma = strchr(s, ',');
    if (!comma || comma == s || !comma[1] || strchr(comma + 1, ',') || (size_t)(comma - s) >= cap || strlen(comma + 1) >= cap)
        return cli_usage_error("sweep: --pareto takes two outputs OUT1,OUT2 (got '%s')", s);
    snprintf(a, cap, "%.*s", (int)(comma - s), s);
    snprintf(b, cap, "%s", comma + 1);
    return 0;
}

static int pareto_plot(const char *dir, const char *xn, const char *yn, const double *x, const double *y, const int *front,
                       int n)
{
    double *fx = pt_malloc((size_t)(n > 0 ? n : 1) * 2 * sizeof *fx);
    if (!fx) return cli_out_of_memory();
    double *fy = fx + n;
    int m = 0;
    for (int i = 0; i < n; i++)
        if (front[i]) {
            fx[m] = x[i];
            fy[m++] = y[i];
        }
    /* the front sorted by x for its line (the points are few: insertion sort) */
    for (int i = 1; i < m; i++)
        for (int j = i; j > 0 && fx[j - 1] > fx[j]; j--) {
            double t = fx[j];
            fx[j] = fx[j - 1];
            fx[j - 1] = t;
            t = fy[j];
            fy[j] = fy[j - 1];
            fy[j - 1] = t;
        }
    pt_plot_series s[2] = {{x, y, n, "designs", PT_PLOT_POINTS, 0}, {fx, fy, m, "Pareto front", PT_PLOT_LINE, 0}};
    pt_plot_spec spec;
    memset(&spec, 0, sizeof spec);
    spec.title = "Pareto front";
    spec.x_label = xn;
    spec.y_label = yn;
    spec.series = s;
    spec.n_series = 2;
    int rc = cli_write_plot(dir, "pareto", &spec);
    pt_free(fx);
    return rc;
}

int cmd_sweep(int argc, char **argv)
{
    static const cli_command_info info = {
        "sweep", "SPEC.yaml --out RESULTS.sqlite [--jobs N] [--pareto OUT1,OUT2] [--out-dir DIR] [--json]",
        "Run every design of a sweep spec (parameters, design, analyses, outputs) into an SQLite database.",
        "The database holds the spec text (table spec) and one row per design and analysis (table results).\n"
        "Designs are written in chunks, one transaction each: a sweep that is stopped resumes where it\n"
        "stopped when run again with the same spec and --out (the file is RESULTS.sqlite.partial until\n"
        "the last chunk is in). A design that fails is a row with status 'failed' and its message.\n"
        "--pareto OUT1,OUT2 marks the designs on the Pareto front of two outputs (both minimised; a\n"
        "leading '-' maximises one) in table pareto and plots it (pareto.svg, .png beside the database\n"
        "or in --out-dir). Under mpirun the designs are split over the ranks (docs/sweeps.md).",
        1, 1};
    const char *out = NULL, *pareto = NULL, *out_dir = NULL;
    int jobs = 1;
    cli_option opts[] = {
        {"--out", OPT_STRING, &out, "RESULTS.sqlite", "the results database (required)", NULL},
        {"--jobs", OPT_INT, &jobs, "N", "threads (default 1)", NULL},
        {"--pareto", OPT_STRING, &pareto, "OUT1,OUT2", "mark and plot the Pareto front of two outputs", NULL},
        {"--out-dir", OPT_STRING, &out_dir, "DIR", "where the Pareto plot goes (default: beside the database)", NULL},
    };
    cli_common c;
    int rc = cli_parse_using(argc, argv, &info, opts, (int)(sizeof opts / sizeof opts[0]), CLI_NO_OUT | CLI_NO_SET, &c);
    if (rc) return rc == CLI_HELP_SHOWN ? CLI_OK : rc;
    if (!out) return cli_usage_error("sweep: --out RESULTS.sqlite is required");
    if (!*out) return cli_usage_error("sweep: --out needs a file name");
    cli_note_output(out);
    if (out_dir) cli_note_output(out_dir);
    if (jobs < 1 || jobs > 64) return cli_usage_error("sweep: --jobs: must be 1 to 64 (got %d)", jobs);
    char p1[PT_SWEEP_NAME_MAX + 1], p2[PT_SWEEP_NAME_MAX + 1];
    if (pareto && split_pair(pareto, p1, p2, sizeof p1)) return CLI_BAD_INPUT;

    mpi_module mpi;
    memset(&mpi, 0, sizeof mpi);
    if (launched_by_mpi()) {
        rc = mpi_start(&mpi);
        if (rc) return rc;
    }
    int root = !mpi.handle || mpi.comm.rank == 0;
    pt_sweep_spec *spec;
    pt_sweep_base *base;
    rc = cli_sweep_load(c.positional[0], &spec, &base);
    if (rc) {
        mpi_stop(&mpi);
        return rc;
    }
    pt_diag diag;
    pt_diag_clear(&diag);
    /* an optimize spec may have continuous ranges; a full-factorial sweep of them has no points */
    for (int j = 0; rc == CLI_OK && spec->design == PT_SWEEP_FULL_FACTORIAL && j < spec->n_params; j++) {
        const pt_sweep_param *p = &spec->params[j];
        if (!p->continuous) continue;
        pt_diag_fail(&diag, PT_ERR_MISSING, "", "a full factorial design needs steps or step in a range", "{from: a, to: b, steps: n}");
        snprintf(diag.field, sizeof diag.field, "parameters.%s", p->path);
        snprintf(diag.file, sizeof diag.file, "%s", spec->source);
        diag.line = p->line;
        diag.column = p->column;
        rc = cli_fail(&diag, CLI_BAD_INPUT);
    }
    if (pareto) {
        for (int i = 0; i < 2 && rc == CLI_OK; i++) {
            const char *ref = i ? p2 : p1;
            if (pt_sweep_resolve_output(spec, ref + (ref[0] == '-'), NULL, &diag) < 0) {
                snprintf(diag.field, sizeof diag.field, "--pareto");
                rc = cli_fail(&diag, CLI_BAD_INPUT);
            }
        }
    }
    /* the database's folder must be writable before anything is computed */
    char dir[PT_DIAG_FILE_MAX];
    folder_of(out, dir, sizeof dir);
    struct stat sb;
    if (rc == CLI_OK && (stat(dir, &sb) != 0 || !S_ISDIR(sb.st_mode) || access(dir, W_OK) != 0))
        rc = cli_usage_error("sweep: --out: cannot write into the folder '%s' (%s)", dir,
                             stat(dir, &sb) != 0 ? strerror(errno) : !S_ISDIR(sb.st_mode) ? "not a folder" : strerror(errno));
    pt_sweep_run_info ri;
    memset(&ri, 0, sizeof ri);
    if (rc == CLI_OK) {
        pt_sweep_run_opts ro = {jobs, 0, cli_stderr_is_tty() ? progress : NULL, NULL, mpi.handle ? &mpi.comm : NULL};
        const char *stop = getenv("PTSIM_SWEEP_STOP_AFTER"); /* test hook (docs/sweeps.md) */
        if (stop) ro.stop_after_chunks = atoi(stop);
        pt_status st = pt_sweep_run(base, out, &ro, &ri, &diag);
        if (st != PT_OK) rc = cli_fail(&diag, st == PT_ERR_INVALID_ARG ? CLI_BAD_INPUT : CLI_RUN_FAILED);
    }
    double *px = NULL, *py = NULL;
    int *front = NULL, npts = 0, nfront = 0;
    if (rc == CLI_OK && !root) { /* a worker rank: rank 0 reports */
        pt_sweep_base_destroy(base);
        pt_sweep_spec_destroy(spec);
        mpi_stop(&mpi);
        return CLI_OK;
    }
    if (rc == CLI_OK && pareto && !ri.stopped) {
        if (pt_sweep_pareto(spec, out, p1, p2, &px, &py, &front, &npts, &diag) != PT_OK) {
            rc = cli_fail(&diag, CLI_RUN_FAILED);
        } else {
            for (int i = 0; i < npts; i++) nfront += front[i];
            if (npts > 0) rc = pareto_plot(out_dir ? out_dir : dir, p1, p2, px, py, front, npts);
            if (rc == CLI_OK) rc = cli_outputs_commit();
        }
    }
    if (rc == CLI_OK) {
        if (c.json) {
            cJSON *o = cJSON_CreateObject();
            cJSON_AddStringToObject(o, "database", ri.stopped ? "" : out);
            cli_json_number(o, "designs", ri.n_designs);
            cli_json_number(o, "analyses", spec->n_analyses);
            cli_json_number(o, "chunks", ri.n_chunks);
            cli_json_number(o, "chunks_before", ri.chunks_before);
            cli_json_number(o, "chunks_written", ri.chunks_written);
            cli_json_number(o, "rows_failed", ri.rows_failed);
            cli_json_number(o, "ranks", mpi.handle ? mpi.comm.size : 1);
            cli_json_number(o, "jobs", jobs);
            cJSON_AddBoolToObject(o, "stopped", ri.stopped);
            if (pareto && !ri.stopped) {
                cJSON *p = cJSON_AddObjectToObject(o, "pareto");
                cJSON_AddStringToObject(p, "x", p1);
                cJSON_AddStringToObject(p, "y", p2);
                cli_json_number(p, "points", npts);
                cli_json_number(p, "front", nfront);
            }
            rc = cli_print_json(o);
        } else {
            printf("sweep                    %s\n", cli_esc(c.positional[0]));
            printf("designs                  %d x %d analyses, %d chunks (%d already in the database)\n", ri.n_designs,
                   spec->n_analyses, ri.n_chunks, ri.chunks_before);
            printf("written                  %d chunks, %d failed rows\n", ri.chunks_written, ri.rows_failed);
            if (ri.stopped)
                printf("stopped                  early (test hook); run again to resume: %s.partial\n", cli_esc(out));
            else
                printf("database                 %s\n", cli_esc(out));
            if (pareto && !ri.stopped)
                printf("pareto                   %d of %d designs on the front of %s, %s (%s/pareto.svg, .png)\n", nfront, npts,
                       cli_esc(p1), cli_esc(p2), cli_esc(out_dir ? out_dir : dir));
        }
    }
    pt_free(px);
    pt_free(py);
    pt_free(front);
    pt_sweep_base_destroy(base);
    pt_sweep_spec_destroy(spec);
    mpi_stop(&mpi);
    return rc;
}
