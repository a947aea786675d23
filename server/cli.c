/*
 * cli.c — bin/railvib, the command-line front end.
 *
 *   railvib [--cache FILE | --no-cache] run JOB.json    (or "-" for standard input)
 *   railvib --version | --help
 *
 * The result document goes to stdout with exit status 0. A job that cannot
 * be read, is not JSON or breaks a rule gets a JSON problem document on
 * stdout (problem.h) and exit status 2; a failed computation, exit status 1.
 * Usage mistakes (unknown option, missing argument) print to stderr and exit
 * with status 2 as well.
 */
#include "jobs.h"
#include "validate.h"

#include "rv_common.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char usage_text[] =
    "usage: railvib [options] run JOB.json   run a job file (\"-\": standard input)\n"
    "       railvib --version | --help\n"
    "\n"
    "Writes the result JSON to stdout (exit status 0). A job that cannot be read,\n"
    "is not JSON or breaks a rule of schemas/job.schema.json gets a JSON problem\n"
    "document on stdout naming each offending field (exit status 2); a failed\n"
    "computation exits with status 1.\n"
    "\n"
    "Job kinds: greens (transformed flexibilities Q11..Q33 of a layered ground),\n"
    "           dispersion (P-SV and SH dispersion curves and cut-on frequencies),\n"
    "           receptance (rail and ground receptances and mobilities of a track),\n"
    "           speed_sweep (maximum displacements under a moving load versus speed),\n"
    "           moving_load_field (displacement along the track under moving axles),\n"
    "           ground_point_response, ground_line_response, ground_moving_spectrum,\n"
    "           ground_moving_speed_sweep, ground_wavenumber_map (responses of the bare\n"
    "           ground to surface patch loads, thesis ch. 3).\n"
    "Examples:  examples/*.json\n"
    "\n"
    "options:\n"
    "  --cache FILE   the Green's-function table cache (default var/cache.db): a site's\n"
    "                 table of H(beta, omega) is built once (a minute or two) and read\n"
    "                 back by every later speed_sweep, moving_load_field and\n"
    "                 fixed_point_spectra job on that site\n"
    "  --no-cache     compute everything directly, build and keep no tables\n"
    "                 (without either option, RAILVIB_CACHE=FILE or RAILVIB_CACHE=off\n"
    "                 in the environment decides)\n"
    "  --version      print the versions of railvib and of its numerical core\n"
    "  --help         this text\n";

static int usage_error(const char *fmt, const char *arg)
{
    fputs("railvib: ", stderr);
    fprintf(stderr, fmt, arg);
    fputs("\n(railvib --help for usage)\n", stderr);
    return RVS_EXIT_INPUT;
}

/* Reads at most RVS_MAX_DOCUMENT_BYTES + 1 bytes (one more tells "too large")
 * into a NUL-terminated buffer. Returns NULL with errno set on failure. */
static char *read_all(FILE *in, size_t *len)
{
    const size_t limit = (size_t)RVS_MAX_DOCUMENT_BYTES + 1;
    size_t cap = 64 * 1024, n = 0;
    char *buf = malloc(cap + 1);
    if (!buf) return NULL;
    for (;;) {
        if (n == cap) {
            size_t ncap = cap * 2 > limit ? limit : cap * 2;
            char *nbuf = realloc(buf, ncap + 1);
            if (!nbuf) {
                free(buf);
                errno = ENOMEM;
                return NULL;
            }
            buf = nbuf;
            cap = ncap;
        }
        size_t got = fread(buf + n, 1, cap - n, in);
        n += got;
        if (n >= limit) break;
        if (got == 0) {
            if (ferror(in)) {
                int e = errno ? errno : EIO;
                free(buf);
                errno = e;
                return NULL;
            }
            break;
        }
    }
    buf[n] = '\0';
    *len = n;
    return buf;
}

static int unreadable(const char *path, int err)
{
    char detail[512];
    snprintf(detail, sizeof detail, "%s: %s", path, strerror(err));
    return rvs_problem_emit(stdout, rvs_problem_new(RVS_PROBLEM_UNREADABLE, detail),
                            RVS_PROBLEM_UNREADABLE);
}

static int run_command(const char *path, const rvs_options *opts)
{
    int from_stdin = strcmp(path, "-") == 0;
    FILE *in = from_stdin ? stdin : fopen(path, "rb");
    if (!in) return unreadable(path, errno);
    size_t len = 0;
    errno = 0;
    char *text = read_all(in, &len);
    int err = errno;
    if (!from_stdin) fclose(in);
    if (!text) return unreadable(from_stdin ? "standard input" : path, err ? err : EIO);

    cJSON *problem = NULL;
    rvs_problem_kind kind;
    cJSON *doc = rvs_parse_job(text, len, &problem, &kind);
    free(text);
    if (!doc) return rvs_problem_emit(stdout, problem, kind);
    int status = rvs_run_job(doc, opts, stdout);
    cJSON_Delete(doc);
    return status;
}

int main(int argc, char **argv)
{
    rvs_options opts = {0};
    const char *command = NULL, *job_path = NULL;
    rvs_blas_single_threaded();
    int options_done = 0;

    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (!options_done && strcmp(a, "--") == 0) {
            options_done = 1;
        } else if (!options_done && strcmp(a, "--help") == 0) {
            fputs(usage_text, stdout);
            return RVS_EXIT_OK;
        } else if (!options_done && strcmp(a, "--version") == 0) {
            printf("railvib %s (numerical core %s)\n", RVS_VERSION, RV_CORE_VERSION);
            return RVS_EXIT_OK;
        } else if (!options_done && strcmp(a, "--cache") == 0) {
            if (i + 1 >= argc) return usage_error("%s needs a file name", a);
            opts.cache_path = argv[++i];
        } else if (!options_done && strncmp(a, "--cache=", 8) == 0) {
            opts.cache_path = a + 8;
        } else if (!options_done && strcmp(a, "--no-cache") == 0) {
            opts.no_cache = 1;
        } else if (!options_done && a[0] == '-' && a[1] != '\0') {
            return usage_error("unknown option %s", a);
        } else if (!command) {
            command = a;
        } else if (!job_path) {
            job_path = a;
        } else {
            return usage_error("unexpected argument %s", a);
        }
    }
    if (opts.cache_path && opts.no_cache)
        return usage_error("%s", "--cache and --no-cache contradict each other");
    if (!opts.cache_path && !opts.no_cache) {
        /* RAILVIB_CACHE=FILE or =off stands in for the options (scripts, tests) */
        const char *env = getenv("RAILVIB_CACHE");
        if (env && strcmp(env, "off") == 0)
            opts.no_cache = 1;
        else
            opts.cache_path = env && *env ? env : RVS_DEFAULT_CACHE;
    }
    if (!command) return usage_error("%s", "no command given");
    if (strcmp(command, "run") != 0) return usage_error("unknown command %s", command);
    if (!job_path) return usage_error("%s", "run needs a job file (or - for standard input)");
    return run_command(job_path, &opts);
}
