/*
 * metrics.c — the Prometheus text of GET /metrics: requests and their
 * latency, jobs by state and the queue (from the store, so they are right
 * for every process sharing it), worker utilisation, and the table cache
 * (hits and misses the finished jobs reported, the file's size).
 */
#include "daemon.h"
#include "util.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static const double latency_bounds[RVD_LATENCY_BUCKETS] = {0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025,
                                                           0.05,   0.1,   0.25,   0.5,   1.0,  5.0};

void rvd_metrics_init(rvd_metrics *m)
{
    memset(m, 0, sizeof *m);
    pthread_mutex_init(&m->lock, NULL);
}

void rvd_metrics_request(rvd_metrics *m, int status, double seconds)
{
    pthread_mutex_lock(&m->lock);
    int cls = status / 100;
    if (cls >= 1 && cls <= 5) m->requests_by_class[cls]++;
    size_t b = 0;
    while (b < RVD_LATENCY_BUCKETS && seconds > latency_bounds[b]) b++;
    m->latency_count[b]++;
    m->latency_sum += seconds;
    m->latency_n++;
    pthread_mutex_unlock(&m->lock);
}

void rvd_metrics_job(rvd_metrics *m, long hits, long misses, double seconds)
{
    pthread_mutex_lock(&m->lock);
    m->cache_hits += (unsigned long)(hits > 0 ? hits : 0);
    m->cache_misses += (unsigned long)(misses > 0 ? misses : 0);
    m->jobs_run++;
    m->busy_seconds += seconds;
    pthread_mutex_unlock(&m->lock);
}

void rvd_metrics_store_write(rvd_metrics *m, int rc)
{
    double now = rvd_monotonic();
    pthread_mutex_lock(&m->lock);
    if (rc == RVD_STORE_ERROR) {
        m->store_write_failed = now;
        m->store_write_errors++;
    } else {
        m->store_write_ok = now;
    }
    pthread_mutex_unlock(&m->lock);
}

int rvd_metrics_store_failing(rvd_metrics *m)
{
    pthread_mutex_lock(&m->lock);
    int failing = m->store_write_failed > 0 && m->store_write_failed >= m->store_write_ok;
    pthread_mutex_unlock(&m->lock);
    return failing;
}

void rvd_metrics_busy(rvd_metrics *m, int delta)
{
    pthread_mutex_lock(&m->lock);
    m->busy_workers += delta;
    pthread_mutex_unlock(&m->lock);
}

static long file_size(const char *path, const char *suffix)
{
    char p[4200];
    struct stat st;
    snprintf(p, sizeof p, "%s%s", path, suffix);
    return stat(p, &st) == 0 ? (long)st.st_size : 0;
}

char *rvd_metrics_text(rvd_metrics *m, const rvd_config *cfg, rvd_store *store, double uptime)
{
    char *text = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&text, &len);
    if (!f) return NULL;
    long counts[RVD_STATE_COUNT] = {0};
    int have_counts = store && rvd_store_counts(store, counts) == RVD_STORE_OK;

    rvd_metrics c;
    pthread_mutex_lock(&m->lock);
    c = *m;
    pthread_mutex_unlock(&m->lock);

    fputs("# HELP railvib_jobs Jobs in the store by state.\n# TYPE railvib_jobs gauge\n", f);
    for (int i = 0; have_counts && i < RVD_STATE_COUNT; i++)
        fprintf(f, "railvib_jobs{state=\"%s\"} %ld\n", rvd_state_name((rvd_state)i), counts[i]);
    fprintf(f, "# HELP railvib_store_write_errors_total Writes to the job store that failed "
               "(full disk, read-only or busy database).\n"
               "# TYPE railvib_store_write_errors_total counter\nrailvib_store_write_errors_total %lu\n",
            c.store_write_errors);
    fputs("# HELP railvib_queue_length Jobs waiting for a worker.\n# TYPE railvib_queue_length gauge\n", f);
    fprintf(f, "railvib_queue_length %ld\n", have_counts ? counts[RVD_ACCEPTED] : 0);
    fprintf(f, "# HELP railvib_queue_capacity The queue's limit (--queue-max).\n"
               "# TYPE railvib_queue_capacity gauge\nrailvib_queue_capacity %ld\n",
            cfg->queue_max);

    long workers = cfg->role_worker ? cfg->workers : 0;
    fprintf(f, "# HELP railvib_workers Worker threads of this process.\n# TYPE railvib_workers gauge\n"
               "railvib_workers %ld\n", workers);
    fprintf(f, "# HELP railvib_workers_busy Workers running a job now.\n"
               "# TYPE railvib_workers_busy gauge\nrailvib_workers_busy %ld\n", c.busy_workers);
    fprintf(f, "# HELP railvib_worker_utilisation Busy worker-seconds over available worker-seconds "
               "since start.\n# TYPE railvib_worker_utilisation gauge\nrailvib_worker_utilisation %.6f\n",
            workers > 0 && uptime > 0 ? c.busy_seconds / (uptime * (double)workers) : 0.0);
    fprintf(f, "# HELP railvib_worker_busy_seconds_total Time workers spent on jobs.\n"
               "# TYPE railvib_worker_busy_seconds_total counter\nrailvib_worker_busy_seconds_total %.3f\n",
            c.busy_seconds);
    fprintf(f, "# HELP railvib_jobs_run_total Jobs this process ran to an end.\n"
               "# TYPE railvib_jobs_run_total counter\nrailvib_jobs_run_total %lu\n", c.jobs_run);

    fprintf(f, "# HELP railvib_cache_hits_total Table-cache hits the finished jobs reported.\n"
               "# TYPE railvib_cache_hits_total counter\nrailvib_cache_hits_total %lu\n", c.cache_hits);
    fprintf(f, "# HELP railvib_cache_misses_total Table-cache misses the finished jobs reported.\n"
               "# TYPE railvib_cache_misses_total counter\nrailvib_cache_misses_total %lu\n",
            c.cache_misses);
    fprintf(f, "# HELP railvib_cache_bytes Size of the table cache file (with its WAL).\n"
               "# TYPE railvib_cache_bytes gauge\nrailvib_cache_bytes %ld\n",
            file_size(cfg->cache_path, "") + file_size(cfg->cache_path, "-wal"));

    fputs("# HELP railvib_http_requests_total Requests answered, by status class.\n"
          "# TYPE railvib_http_requests_total counter\n", f);
    for (int k = 1; k <= 5; k++)
        fprintf(f, "railvib_http_requests_total{code=\"%dxx\"} %lu\n", k, c.requests_by_class[k]);
    fputs("# HELP railvib_http_request_duration_seconds Time to answer a request.\n"
          "# TYPE railvib_http_request_duration_seconds histogram\n", f);
    unsigned long cum = 0;
    for (int b = 0; b < RVD_LATENCY_BUCKETS; b++) {
        cum += c.latency_count[b];
        fprintf(f, "railvib_http_request_duration_seconds_bucket{le=\"%g\"} %lu\n", latency_bounds[b], cum);
    }
    cum += c.latency_count[RVD_LATENCY_BUCKETS];
    fprintf(f, "railvib_http_request_duration_seconds_bucket{le=\"+Inf\"} %lu\n", cum);
    fprintf(f, "railvib_http_request_duration_seconds_sum %.6f\n", c.latency_sum);
    fprintf(f, "railvib_http_request_duration_seconds_count %lu\n", c.latency_n);
    fprintf(f, "# HELP railvib_uptime_seconds Since the process started.\n"
               "# TYPE railvib_uptime_seconds gauge\nrailvib_uptime_seconds %.3f\n", uptime);
    if (fclose(f) != 0) {
        free(text);
        return NULL;
    }
    return text;
}
