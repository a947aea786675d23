/*
 * main.c — bin/railvibd, the prediction service.
 *
 *   railvibd [options]                 serve (see usage_text)
 *   railvibd keys create|list|revoke   manage API keys (--data DIR)
 *
 * Every option may also come from the environment: --queue-max N is
 * RAILVIBD_QUEUE_MAX=N (flags win). Signals: SIGTERM and SIGINT stop the
 * service gently — no new connections, no new jobs claimed, running jobs get
 * --grace seconds to finish, and whatever is unfinished stays in the store
 * to run after the next start. All threads block the signals and the main
 * thread waits for them with sigwait, so no handler runs inside SQLite or
 * the core.
 */
#include "daemon.h"

#include "util.h"

#include <ctype.h>
#include <errno.h>
#ifdef __GLIBC__
#include <malloc.h>
#endif
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

/* OpenBLAS would start its own threads in every worker: the workers are the
 * parallelism here. */
void openblas_set_num_threads(int n);

static const char usage_text[] =
    "usage: railvibd [options]                 run the service\n"
    "       railvibd keys create NAME [--data DIR | --store URL]   print a new API key (shown once)\n"
    "       railvibd keys list [--data DIR | --store URL]\n"
    "       railvibd keys revoke NAME [--data DIR | --store URL]\n"
    "\n"
    "options (each also as an environment variable, e.g. RAILVIBD_LISTEN):\n"
    "  --listen HOST:PORT      address to serve (default 127.0.0.1:8080)\n"
    "  --data DIR              jobs.db (jobs and keys) and cache.db (tables); default var/\n"
    "  --store URL             the job store: sqlite (default: jobs.db in --data), or\n"
    "                          postgresql://USER[:PASSWORD]@HOST[:PORT]/DB[?PARAMS], shared\n"
    "                          by API and worker processes on many machines (jobs, keys,\n"
    "                          leases; the tables' second cache level); see docs/service.md\n"
    "  --workers N             worker threads (default: the number of online CPUs)\n"
    "  --open                  no API keys: a single-user machine\n"
    "  --role api|worker|all   serve HTTP, run jobs, or both (default all)\n"
    "  --queue-max N           queued jobs in all before 503 (default 10000)\n"
    "  --per-key-queued-max N  queued jobs per key before 429 (default 1000)\n"
    "  --max-running-per-key N running jobs per key; the workers take the next key's job\n"
    "                          when a key is at its limit, 0 = none (default: workers - 1,\n"
    "                          at least 1; none with --open)\n"
    "  --quota-mib MIB         stored results per key; a submission over it gets 507,\n"
    "                          0 = none (default 1024)\n"
    "  --retention-days D      finished jobs and their results are removed D days after\n"
    "                          they finished (fractions allowed), 0 = kept (default 30)\n"
    "  --rate R                requests per second per key, 0 = unlimited (default 50)\n"
    "  --max-body BYTES        request body limit (default 16777216)\n"
    "  --max-json-values N     values (numbers, strings, arrays, objects) in a job document,\n"
    "                          counted before it is parsed: more is a 422 (default 200000;\n"
    "                          the largest legitimate jobs have about 160000)\n"
    "  --parse-budget BYTES    bytes of job documents parsed and validated at once; others\n"
    "                          wait up to 5 s, then 503 (default 4 x --max-body)\n"
    "  --receive-budget BYTES  bytes of request bodies over 64 KiB being received at once; a\n"
    "                          larger one declared beyond it gets 503 on its headers\n"
    "                          (default 4 x --max-body)\n"
    "  --max-connections-per-address N\n"
    "                          open connections from one client address; more are closed\n"
    "                          at once, 0 = unlimited (default 32; behind a reverse proxy\n"
    "                          every client has the proxy's address: raise it or use 0)\n"
    "  --header-timeout SECONDS\n"
    "                          time a connection has to send a request's headers, from its\n"
    "                          opening or the end of its previous request; then it is\n"
    "                          closed, 0 = unlimited (default 10)\n"
    "  --job-budget SECONDS    computing time of one job, 0 = unlimited (default 3600)\n"
    "  --run-budget SECONDS    wall time of POST /v1/run; then it is killed, 413 (default 10)\n"
    "  --run-memory MIB        memory of POST /v1/run: estimated at submission (422 naming\n"
    "                          the field) and its data limit while it runs (default 512,\n"
    "                          at most --job-memory)\n"
    "  --max-run-result BYTES  result of POST /v1/run; a larger one is cut, 413 (default\n"
    "                          67108864)\n"
    "  --job-memory MIB        memory one job may need, estimated from its sizes when it is\n"
    "                          submitted; larger jobs get a 422 naming the field, 0 = unlimited\n"
    "                          (default 4096); with process isolation also enforced while\n"
    "                          it runs (data limit MIB + 16 MiB + 8 MiB per thread)\n"
    "  --job-threads N         threads one job may use (default: the CPUs divided among the\n"
    "                          workers, at least 1)\n"
    "  --job-isolation process|thread\n"
    "                          run each queued job in its own railvib process (default:\n"
    "                          --job-memory is then also its data limit while it runs, a\n"
    "                          crash fails only that job, a cancelled job stops at once),\n"
    "                          or inside the worker thread\n"
    "  --solver PATH           the railvib executable for process isolation (default: the\n"
    "                          one beside railvibd)\n"
    "  --cors-origin ORIGIN    allow a web page from ORIGIN (repeatable; * for any)\n"
    "  --web DIR               the web page's files (default web/)\n"
    "  --root DIR              where examples/ and openapi.yaml are (default .)\n"
    "  --grace SECONDS         time running jobs get on SIGTERM (default 30)\n"
    "  --lease SECONDS         a running job whose worker process has not renewed it for\n"
    "                          this long (a crash) is queued again (default 10)\n"
    "  --no-cache              build and read no Green's-function tables (benchmarks;\n"
    "                          RAILVIB_CACHE=off in the environment does the same)\n"
    "  --help, --version\n";

typedef struct {
    const char *name; /* without the leading -- */
    int takes_value;
} option_def;

static const option_def options[] = {
    {"listen", 1},
    {"data", 1},
    {"store", 1},
    {"workers", 1},
    {"open", 0},
    {"role", 1},
    {"queue-max", 1},
    {"per-key-queued-max", 1},
    {"rate", 1},
    {"max-body", 1},
    {"max-connections-per-address", 1},
    {"header-timeout", 1},
    {"job-budget", 1},
    {"run-budget", 1},
    {"job-memory", 1},
    {"job-threads", 1},
    {"cors-origin", 1},
    {"web", 1},
    {"root", 1},
    {"grace", 1},
    {"no-cache", 0},
    {"lease", 1},
    {"job-isolation", 1},
    {"solver", 1},
    {"max-json-values", 1},
    {"parse-budget", 1},
    {"receive-budget", 1},
    {"run-memory", 1},
    {"max-run-result", 1},
    {"max-running-per-key", 1},
    {"retention-days", 1},
    {"quota-mib", 1},
};
#define N_OPTIONS (sizeof options / sizeof options[0])

static int usage_error(const char *what, const char *arg)
{
    fprintf(stderr, "railvibd: %s%s%s\n(railvibd --help for usage)\n", what, arg ? " " : "",
            arg ? arg : "");
    return 2;
}

static int parse_number(const char *name, const char *v, double lo, double hi, double *out)
{
    char *end;
    errno = 0;
    double x = strtod(v, &end);
    if (!*v || *end || errno || !(x >= lo && x <= hi)) {
        fprintf(stderr, "railvibd: --%s wants a number from %g to %g, not \"%s\"\n", name, lo, hi, v);
        return -1;
    }
    *out = x;
    return 0;
}

/* Applies one option to cfg; -1 on a bad value. */
static int apply(rvd_config *cfg, const char *name, const char *v)
{
    double x;
    if (strcmp(name, "listen") == 0) {
        cfg->listen = v;
    } else if (strcmp(name, "data") == 0) {
        cfg->data = v;
    } else if (strcmp(name, "store") == 0) {
        char why[300];
        if (rvd_store_url_check(v, why, sizeof why) != RVD_STORE_OK) {
            fprintf(stderr, "railvibd: %s\n", why);
            return -1;
        }
        cfg->store = v;
    } else if (strcmp(name, "web") == 0) {
        cfg->web = v;
    } else if (strcmp(name, "root") == 0) {
        cfg->root = v;
    } else if (strcmp(name, "open") == 0) {
        cfg->open = !v || strcmp(v, "0") != 0;
    } else if (strcmp(name, "no-cache") == 0) {
        cfg->no_cache = !v || strcmp(v, "0") != 0;
    } else if (strcmp(name, "role") == 0) {
        if (strcmp(v, "all") && strcmp(v, "api") && strcmp(v, "worker")) {
            fprintf(stderr, "railvibd: --role is api, worker or all, not \"%s\"\n", v);
            return -1;
        }
        cfg->role_api = strcmp(v, "worker") != 0;
        cfg->role_worker = strcmp(v, "api") != 0;
    } else if (strcmp(name, "job-isolation") == 0) {
        if (strcmp(v, "process") && strcmp(v, "thread")) {
            fprintf(stderr, "railvibd: --job-isolation is process or thread, not \"%s\"\n", v);
            return -1;
        }
        cfg->isolate = strcmp(v, "process") == 0;
    } else if (strcmp(name, "solver") == 0) {
        if (strlen(v) >= sizeof cfg->solver) {
            fprintf(stderr, "railvibd: --solver: the path is too long\n");
            return -1;
        }
        snprintf(cfg->solver, sizeof cfg->solver, "%s", v);
    } else if (strcmp(name, "cors-origin") == 0) {
        if (cfg->n_cors >= RVD_MAX_CORS) {
            fprintf(stderr, "railvibd: at most %d --cors-origin\n", RVD_MAX_CORS);
            return -1;
        }
        cfg->cors[cfg->n_cors++] = v;
    } else {
        static const struct {
            const char *name;
            double lo, hi;
        } numbers[] = {{"workers", 1, 1024},       {"queue-max", 0, 1e9},   {"per-key-queued-max", 0, 1e9},
                       {"rate", 0, 1e9},          {"max-body", 1, 1 << 30}, {"job-budget", 0, 1e7}, {"job-memory", 0, 1e9}, {"job-threads", 0, 1024},
                       {"run-budget", 0.1, 3600}, {"grace", 0, 86400},  {"lease", 0.2, 3600},
                       {"max-connections-per-address", 0, 1000}, {"header-timeout", 0, 3600},
                       {"max-json-values", 100, 1e8}, {"parse-budget", 0, 1e11}, {"receive-budget", 0, 1e11},
                       {"run-memory", 0, 1e9}, {"max-run-result", 1024, 1e11},
                       {"max-running-per-key", 0, 1024}, {"retention-days", 0, 36500},
                       {"quota-mib", 0, 1e9}};
        size_t i = 0;
        while (i < sizeof numbers / sizeof numbers[0] && strcmp(numbers[i].name, name) != 0) i++;
        if (i == sizeof numbers / sizeof numbers[0]) return -1;
        if (parse_number(name, v, numbers[i].lo, numbers[i].hi, &x) != 0) return -1;
        if (strcmp(name, "workers") == 0) cfg->workers = (long)x;
        if (strcmp(name, "queue-max") == 0) cfg->queue_max = (long)x;
        if (strcmp(name, "per-key-queued-max") == 0) cfg->per_key_queued_max = (long)x;
        if (strcmp(name, "rate") == 0) cfg->rate = x;
        if (strcmp(name, "max-body") == 0) cfg->max_body = (size_t)x;
        if (strcmp(name, "max-connections-per-address") == 0) cfg->per_address_max = (long)x;
        if (strcmp(name, "header-timeout") == 0) cfg->header_timeout = x;
        if (strcmp(name, "job-budget") == 0) cfg->job_budget = x;
        if (strcmp(name, "run-budget") == 0) cfg->run_budget = x;
        if (strcmp(name, "job-memory") == 0) cfg->job_memory = x;
        if (strcmp(name, "job-threads") == 0) cfg->job_threads = (long)x;
        if (strcmp(name, "grace") == 0) cfg->grace = x;
        if (strcmp(name, "lease") == 0) cfg->lease = x;
        if (strcmp(name, "max-json-values") == 0) cfg->max_json_values = (long)x;
        if (strcmp(name, "parse-budget") == 0) cfg->parse_budget = (size_t)x;
        if (strcmp(name, "receive-budget") == 0) cfg->receive_budget = (size_t)x;
        if (strcmp(name, "run-memory") == 0) cfg->run_memory = x;
        if (strcmp(name, "max-run-result") == 0) cfg->max_run_result = (size_t)x;
        if (strcmp(name, "max-running-per-key") == 0) cfg->max_running_per_key = (long)x;
        if (strcmp(name, "retention-days") == 0) cfg->retention_days = x;
        if (strcmp(name, "quota-mib") == 0) cfg->quota_mib = x;
    }
    return 0;
}

static void defaults(rvd_config *cfg)
{
    memset(cfg, 0, sizeof *cfg);
    cfg->listen = "127.0.0.1:8080";
    cfg->data = "var";
    cfg->web = "web";
    cfg->root = ".";
    long ncpu = sysconf(_SC_NPROCESSORS_ONLN);
    cfg->workers = ncpu > 0 ? ncpu : 1;
    cfg->role_api = cfg->role_worker = 1;
    cfg->queue_max = 10000;
    cfg->per_key_queued_max = 1000;
    cfg->rate = 50;
    cfg->max_body = 16u << 20;
    cfg->per_address_max = 32;
    cfg->header_timeout = 10;
    cfg->job_budget = 3600;
    cfg->run_budget = 10;
    cfg->job_memory = 4096;
    cfg->grace = 30;
    cfg->lease = 10;
    cfg->isolate = 1;
    cfg->max_json_values = 200000;
    cfg->parse_budget = 0;        /* 4 x max_body (derived) */
    cfg->receive_budget = 0;      /* 4 x max_body (derived) */
    cfg->run_memory = 512;
    cfg->max_run_result = 64u << 20;
    cfg->max_running_per_key = -1; /* workers - 1, at least 1 (derived) */
    cfg->retention_days = 30;
    cfg->quota_mib = 1024;
}

/* The defaults that depend on other options. */
static void derived(rvd_config *cfg)
{
    if (cfg->parse_budget == 0) cfg->parse_budget = 4 * cfg->max_body;
    if (cfg->parse_budget < cfg->max_body) cfg->parse_budget = cfg->max_body;
    /* at least one body of --max-body can always be received */
    if (cfg->receive_budget == 0) cfg->receive_budget = 4 * cfg->max_body;
    if (cfg->receive_budget < cfg->max_body) cfg->receive_budget = cfg->max_body;
    if (cfg->job_memory > 0 && (cfg->run_memory == 0 || cfg->run_memory > cfg->job_memory))
        cfg->run_memory = cfg->job_memory;
    /* with --open every job is "local"'s: a per-key limit would only idle workers */
    if (cfg->max_running_per_key < 0)
        cfg->max_running_per_key = cfg->open ? 0 : cfg->workers > 1 ? cfg->workers - 1 : 1;
}

/* railvib beside this executable, for --job-isolation process. */
static void default_solver(rvd_config *cfg)
{
    if (cfg->solver[0]) return;
    char self[4096];
    ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
    if (n <= 0) return;
    self[n] = '\0';
    char *slash = strrchr(self, '/');
    if (!slash) return;
    *slash = '\0';
    snprintf(cfg->solver, sizeof cfg->solver, "%.4080s/railvib", self);
}

/* The environment first, then the flags (which win). args collects what is
 * not an option (the subcommand and its arguments). */
static int configure(rvd_config *cfg, int argc, char **argv, const char **args, int *nargs)
{
    defaults(cfg);
    for (size_t i = 0; i < N_OPTIONS; i++) {
        char env[64] = "RAILVIBD_";
        size_t n = strlen(env);
        for (const char *p = options[i].name; *p && n + 1 < sizeof env; p++)
            env[n++] = *p == '-' ? '_' : (char)toupper((unsigned char)*p);
        env[n] = '\0';
        const char *v = getenv(env);
        if (v && *v && apply(cfg, options[i].name, v) != 0) {
            /* the store's URL may hold a password: its name only */
            if (strcmp(options[i].name, "store") == 0)
                fprintf(stderr, "railvibd: in the environment: %s\n", env);
            else
                fprintf(stderr, "railvibd: in the environment: %s=%s\n", env, v);
            return -1;
        }
    }
    *nargs = 0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (strncmp(a, "--", 2) != 0) {
            args[(*nargs)++] = a;
            continue;
        }
        const char *name = a + 2, *eq = strchr(name, '=');
        size_t len = eq ? (size_t)(eq - name) : strlen(name);
        size_t k = 0;
        while (k < N_OPTIONS && (strlen(options[k].name) != len || strncmp(options[k].name, name, len) != 0))
            k++;
        if (k == N_OPTIONS) return usage_error("unknown option", a);
        const char *v = NULL;
        if (options[k].takes_value) {
            if (eq)
                v = eq + 1;
            else if (i + 1 < argc)
                v = argv[++i];
            else
                return usage_error("a value is needed after", a);
        } else if (eq) {
            v = eq + 1;
        }
        if (apply(cfg, options[k].name, v) != 0) return -1;
    }
    derived(cfg);
    return 0;
}

static int ensure_dir(const char *dir)
{
    if (mkdir(dir, 0777) == 0 || errno == EEXIST) return 0;
    fprintf(stderr, "railvibd: cannot create %s: %s\n", dir, strerror(errno));
    return -1;
}

/* The data files hold every user's jobs, results and key hashes: only the
 * service's user may read them. New files get that from the umask (main);
 * these were perhaps made by an earlier version with the default umask.
 * SQLite gives a database's -wal and -shm the database's own mode. */
static void private_files(const char *dir)
{
    static const char *const names[] = {"jobs.db", "jobs.db-wal", "jobs.db-shm",
                                        "cache.db", "cache.db-wal", "cache.db-shm"};
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
        char path[4096];
        snprintf(path, sizeof path, "%s/%s", dir, names[i]);
        struct stat st;
        if (stat(path, &st) == 0 && (st.st_mode & 077) && chmod(path, st.st_mode & 0700) != 0)
            fprintf(stderr, "railvibd: warning: cannot make %s private: %s\n", path,
                    strerror(errno));
    }
}

/* ---- keys ------------------------------------------------------------------------- */

static int valid_key_name(const char *name)
{
    size_t n = strlen(name);
    if (n == 0 || n >= RVD_NAME_MAX) return 0;
    for (const char *p = name; *p; p++)
        if (!isalnum((unsigned char)*p) && *p != '-' && *p != '_' && *p != '.' && *p != '@') return 0;
    return 1;
}

static int keys_command(const rvd_config *cfg, const char **args, int nargs)
{
    if (nargs < 2) return usage_error("keys wants create NAME, list or revoke NAME", NULL);
    const char *sub = args[1];
    int needs_name = strcmp(sub, "create") == 0 || strcmp(sub, "revoke") == 0;
    if (!needs_name && strcmp(sub, "list") != 0) return usage_error("unknown keys command", sub);
    if (needs_name && (nargs != 3 || !valid_key_name(args[2])))
        return usage_error("keys create/revoke wants one NAME of letters, digits, - _ . @ (at most 63)",
                           NULL);
    if (!needs_name && nargs != 2) return usage_error("keys list takes no argument", NULL);
    if (ensure_dir(cfg->data) != 0) return 1;
    private_files(cfg->data);
    rvd_store *s = NULL;
    char why[256];
    if (rvd_store_open(cfg->store, cfg->data, &s, why, sizeof why) != RVD_STORE_OK) {
        fprintf(stderr, "railvibd: %s\n", why);
        return 1;
    }
    int status = 0;
    if (strcmp(sub, "create") == 0) {
        char hex[49], key[64], hash[RVD_HASH_LEN + 1];
        if (rvd_random_hex(hex, 24) != 0) {
            fprintf(stderr, "railvibd: no randomness for a key\n");
            status = 1;
        } else {
            snprintf(key, sizeof key, "rvk_%s", hex);
            rvd_sha256_hex(key, strlen(key), hash);
            int rc = rvd_store_key_add(s, args[2], hash);
            if (rc == RVD_STORE_OK) {
                printf("%s\n", key);
                fprintf(stderr, "railvibd: key \"%s\" created; it is shown only this once\n", args[2]);
            } else if (rc == RVD_STORE_CONFLICT) {
                fprintf(stderr, "railvibd: a key named \"%s\" exists already\n", args[2]);
                status = 1;
            } else {
                fprintf(stderr, "railvibd: %s\n", rvd_store_error(s));
                status = 1;
            }
        }
    } else if (strcmp(sub, "revoke") == 0) {
        long dismissed = 0;
        int rc = rvd_store_key_revoke(s, args[2], &dismissed);
        if (rc == RVD_STORE_OK) {
            fprintf(stderr, "railvibd: key \"%s\" revoked; %ld queued or running job(s) dismissed\n",
                    args[2], dismissed);
        } else {
            fprintf(stderr, "railvibd: %s\n",
                    rc == RVD_STORE_NOTFOUND ? "no such active key" : rvd_store_error(s));
            status = 1;
        }
    } else {
        rvd_key_info *keys = NULL;
        size_t n = 0;
        if (rvd_store_key_list(s, &keys, &n) != RVD_STORE_OK) {
            fprintf(stderr, "railvibd: %s\n", rvd_store_error(s));
            status = 1;
        }
        for (size_t i = 0; i < n; i++) {
            char created[32], revoked[32];
            rvd_rfc3339(keys[i].created, created);
            rvd_rfc3339(keys[i].revoked, revoked);
            printf("%-24s created %s  %s%s\n", keys[i].name, created,
                   keys[i].revoked ? "revoked " : "active", revoked);
        }
        free(keys);
    }
    rvd_store_close(s);
    return status;
}

/* ---- serve -------------------------------------------------------------------------- */

/* Waits for SIGTERM or SIGINT (returned), sweeping the store meanwhile:
 * finished jobs older than --retention-days go with their results, and
 * freed pages go back to the file system. Every tenth of the retention
 * period, between 1 s and an hour. */
static int wait_and_sweep(rvd_server *srv, const sigset_t *stop)
{
    double retention = srv->cfg.retention_days * 86400.0;
    double period = retention > 0 ? retention / 10 : 3600;
    if (period < 1) period = 1;
    if (period > 3600) period = 3600;
    double next = rvd_monotonic() + (period < 10 ? period : 10); /* a first sweep soon after the start */
    for (;;) {
        double wait = next - rvd_monotonic();
        if (wait < 0) wait = 0;
        struct timespec t = {(time_t)wait, (long)((wait - (double)(time_t)wait) * 1e9)};
        int sig = sigtimedwait(stop, NULL, &t);
        if (sig > 0) return sig;
        if (rvd_monotonic() < next) continue; /* EINTR */
        next = rvd_monotonic() + period;
        rvd_store *s = rvd_pool_get(srv);
        long removed = 0;
        if (s && rvd_store_sweep(s, (int64_t)(retention * 1000), &removed) != RVD_STORE_OK)
            fprintf(stderr, "railvibd: retention sweep: %s\n", rvd_store_error(s));
        else if (removed)
            fprintf(stderr, "railvibd: retention: %ld finished job(s) older than %g days removed\n",
                    removed, srv->cfg.retention_days);
        rvd_pool_put(srv, s);
    }
}

static int serve(rvd_server *srv)
{
    rvd_config *cfg = &srv->cfg;
    if (ensure_dir(cfg->data) != 0) return 1;
    private_files(cfg->data);
    snprintf(cfg->cache_path, sizeof cfg->cache_path, "%s/cache.db", cfg->data);
    /* as for the CLI, RAILVIB_CACHE=off turns the table cache off (scripts, tests) */
    const char *env = getenv("RAILVIB_CACHE");
    if (env && strcmp(env, "off") == 0) cfg->no_cache = 1;

    if (cfg->role_worker && cfg->isolate) {
        default_solver(cfg);
        if (!cfg->solver[0] || access(cfg->solver, X_OK) != 0) {
            fprintf(stderr,
                    "railvibd: the solver \"%s\" is not an executable (--solver PATH, or "
                    "--job-isolation thread)\n",
                    cfg->solver);
            return 1;
        }
    }
    /* the store must open before anything is promised */
    rvd_store *s = NULL;
    char why[256];
    if (rvd_store_open(cfg->store, cfg->data, &s, why, sizeof why) != RVD_STORE_OK) {
        fprintf(stderr, "railvibd: %s\n", why);
        return 1;
    }
    /* jobs left running by a crash are queued again by the lease keeper
     * (worker.c) once their leases have run out */
    rvd_pool_put(srv, s);

    sigset_t stop;
    sigemptyset(&stop);
    sigaddset(&stop, SIGTERM);
    sigaddset(&stop, SIGINT);
    pthread_sigmask(SIG_BLOCK, &stop, NULL); /* inherited by every thread from here on */
    signal(SIGPIPE, SIG_IGN);

    openblas_set_num_threads(1);
    rvd_workers *workers = NULL;
    if (cfg->role_worker && !(workers = rvd_workers_start(srv))) {
        fprintf(stderr, "railvibd: cannot start the workers\n");
        return 1;
    }
    rvd_http *http = NULL;
    if (cfg->role_api && !(http = rvd_http_start(srv))) {
        rvd_workers_stop(workers, 0);
        return 1;
    }
    char where[300] = "worker only";
    if (http) {
        /* the port bound, which --listen HOST:0 leaves to the system (tests) */
        const char *colon = strrchr(cfg->listen, ':');
        snprintf(where, sizeof where, "listening on http://%.*s:%d", (int)(colon - cfg->listen),
                 cfg->listen, rvd_http_port(http));
    }
    fprintf(stderr, "railvibd %s: %s, data in %s/, job store %s, %ld worker(s), %s, table cache %s\n",
            RVS_VERSION, where, cfg->data, rvd_store_is_shared(cfg->store) ? "postgresql" : "jobs.db",
            cfg->role_worker ? cfg->workers : 0L,
            cfg->open ? "open (no API keys)" : "API keys required", cfg->no_cache ? "off" : "on");
    fflush(stderr);

    int sig = wait_and_sweep(srv, &stop);
    srv->stopping = 1;
    fprintf(stderr, "railvibd: %s: stopping (grace %g s)\n", sig == SIGINT ? "SIGINT" : "SIGTERM",
            cfg->grace);
    rvd_http_quiesce(http);
    rvd_workers_stop(workers, cfg->grace);
    rvd_http_stop(http);
    fprintf(stderr, "railvibd: stopped\n");
    return 0;
}

int main(int argc, char **argv)
{
    /* everything the service creates (the data folder, jobs.db, cache.db
     * and their -wal/-shm, in this process or a job's) is its user's alone:
     * on a shared box the other accounts must not read the jobs, results
     * and key hashes beside the HTTP API's checks */
    umask(077);
    rvs_blas_single_threaded();
#ifdef __GLIBC__
    /* large buffers (request bodies, results) straight from mmap and back
     * to the system when freed: glibc otherwise raises its threshold after
     * the first large free and serves later ones from its per-thread arenas,
     * which keep the memory: ten rounds of tests/soak/hostile.sh (16 MiB
     * bodies on connection threads) left the daemon at 229 MB resident with
     * nothing held; with this it is back to 12 MB after each */
    mallopt(M_MMAP_THRESHOLD, 256 * 1024);
#endif
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0) {
            fputs(usage_text, stdout);
            return 0;
        }
        if (strcmp(argv[i], "--version") == 0) {
            printf("railvibd %s (numerical core %s)\n", RVS_VERSION, RV_CORE_VERSION);
            return 0;
        }
    }
    static rvd_server srv;
    const char **args = calloc((size_t)argc + 1, sizeof *args);
    int nargs = 0;
    if (!args) return 1;
    if (configure(&srv.cfg, argc, argv, args, &nargs) != 0) {
        free(args);
        return 2;
    }
    int status;
    if (nargs > 0 && strcmp(args[0], "keys") == 0) {
        status = keys_command(&srv.cfg, args, nargs);
    } else if (nargs > 0) {
        status = usage_error("unknown command", args[0]);
    } else {
        rvd_metrics_init(&srv.metrics);
        pthread_mutex_init(&srv.pool_lock, NULL);
        pthread_mutex_init(&srv.run_lock, NULL);
        pthread_mutex_init(&srv.parse_lock, NULL);
        pthread_cond_init(&srv.parse_free, NULL);
        pthread_cond_init(&srv.run_free, NULL);
        pthread_mutex_init(&srv.wake_lock, NULL);
        pthread_cond_init(&srv.wake, NULL);
        pthread_mutex_init(&srv.rate_lock, NULL);
        pthread_mutex_init(&srv.presets_lock, NULL);
        srv.started = rvd_monotonic();
        status = serve(&srv);
    }
    free(args);
    return status;
}
