/*
 * store.c — the job store's public functions (store.h): the choice of an
 * implementation by the --store value, then one call through its ops
 * (store_impl.h). Also what every implementation shares: state names.
 */
#include "store_impl.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const state_names[RVD_STATE_COUNT] = {"accepted", "running", "successful",
                                                         "failed", "dismissed"};

const char *rvd_state_name(rvd_state s)
{
    return (unsigned)s < RVD_STATE_COUNT ? state_names[s] : "unknown";
}

int rvd_state_parse(const char *name)
{
    for (int i = 0; i < RVD_STATE_COUNT; i++)
        if (name && strcmp(name, state_names[i]) == 0) return i;
    return -1;
}

void rvd_job_clear(rvd_job *j)
{
    free(j->problem);
    memset(j, 0, sizeof *j);
}

int rvd_store_url_check(const char *url, char *why, size_t why_size)
{
    if (!url || !*url || strcmp(url, "sqlite") == 0) return RVD_STORE_OK;
    const char *rest = NULL;
    if (strncmp(url, "postgresql://", 13) == 0)
        rest = url + 13;
    else if (strncmp(url, "postgres://", 11) == 0)
        rest = url + 11;
    if (!rest) {
        /* the value may be a mistyped URL with a password in it: never echo
         * what comes after the scheme when the URL names a user */
        const char *sep = strstr(url, "://");
        int shown = strchr(url, '@') && sep ? (int)(sep - url) + 3 : 80;
        snprintf(why, why_size,
                 "--store is \"sqlite\" (the default: jobs.db in --data) or a PostgreSQL URL "
                 "postgresql://[USER[:PASSWORD]@]HOST[:PORT]/DATABASE[?PARAMS], not \"%.*s%s\"",
                 shown, url, (int)strlen(url) > shown ? "..." : "");
        return RVD_STORE_ERROR;
    }
    /* libpq checks the rest at connect time; what can be told here is told here */
    for (const char *p = url; *p; p++)
        if ((unsigned char)*p <= ' ') {
            snprintf(why, why_size, "--store: the URL contains a space or control character");
            return RVD_STORE_ERROR;
        }
    return RVD_STORE_OK;
}

int rvd_store_is_shared(const char *url)
{
    return url && *url && strcmp(url, "sqlite") != 0;
}

int rvd_store_open(const char *url, const char *dir, rvd_store **out, char *why, size_t why_size)
{
    *out = NULL;
    if (rvd_store_url_check(url, why, why_size) != RVD_STORE_OK) return RVD_STORE_ERROR;
    if (rvd_store_is_shared(url)) return rvd_store_pg_open(url, out, why, why_size);
    return rvd_store_sqlite_open(dir, out, why, why_size);
}

void rvd_store_close(rvd_store *s)
{
    if (s) s->ops->close(s);
}

const char *rvd_store_error(const rvd_store *s)
{
    return s->error;
}

const char *rvd_store_kind(const rvd_store *s)
{
    return s->ops->name;
}

int rvd_store_create(rvd_store *s, const rvd_new_job *nj, long queue_max, long per_owner_max,
                     int64_t quota_bytes, rvd_job *j, int *existed, int *reused, int *full,
                     int64_t *stored_bytes)
{
    return s->ops->create(s, nj, queue_max, per_owner_max, quota_bytes, j, existed, reused, full,
                          stored_bytes);
}

int rvd_store_get(rvd_store *s, const char *owner, const char *id, rvd_job *j)
{
    return s->ops->get(s, owner, id, j);
}

int rvd_store_list(rvd_store *s, const char *owner, int state, long limit, long offset,
                   rvd_job **jobs, size_t *n, long *total)
{
    return s->ops->list(s, owner, state, limit, offset, jobs, n, total);
}

int rvd_store_result(rvd_store *s, const char *owner, const char *id, char **result)
{
    return s->ops->result(s, owner, id, result);
}

int rvd_store_result_locate(rvd_store *s, const char *owner, const char *id, int64_t *ref,
                            int64_t *size)
{
    return s->ops->result_locate(s, owner, id, ref, size);
}

int rvd_store_result_read(rvd_store *s, int64_t ref, int64_t offset, void *buf, size_t n)
{
    return s->ops->result_read(s, ref, offset, buf, n);
}

int rvd_store_request(rvd_store *s, const char *id, char **request)
{
    return s->ops->request(s, id, request);
}

int rvd_store_claim(rvd_store *s, long max_running_per_owner, rvd_job *j)
{
    return s->ops->claim(s, max_running_per_owner, j);
}

int rvd_store_progress(rvd_store *s, const char *id, double fraction, const char *stage,
                       int *dismissed)
{
    return s->ops->progress(s, id, fraction, stage, dismissed);
}

int rvd_store_finish(rvd_store *s, const char *id, const char *result, const char *problem,
                     long cache_hits, long cache_misses)
{
    return s->ops->finish(s, id, result, problem, cache_hits, cache_misses);
}

int rvd_store_requeue(rvd_store *s, const char *id)
{
    return s->ops->requeue(s, id);
}

int rvd_store_cancel(rvd_store *s, const char *owner, const char *id, rvd_job *j, int *removed)
{
    return s->ops->cancel(s, owner, id, j, removed);
}

int rvd_store_renew(rvd_store *s, const char *const *ids, const int *attempts, size_t n)
{
    return s->ops->renew(s, ids, attempts, n);
}

int rvd_store_recover(rvd_store *s, int max_attempts, int64_t stale_ms, long *requeued,
                      long *failed)
{
    return s->ops->recover(s, max_attempts, stale_ms, requeued, failed);
}

int rvd_store_sweep(rvd_store *s, int64_t older_than_ms, long *removed)
{
    return s->ops->sweep(s, older_than_ms, removed);
}

int rvd_store_counts(rvd_store *s, long *counts)
{
    return s->ops->counts(s, counts);
}

int rvd_store_probe_write(rvd_store *s)
{
    return s->ops->probe_write(s);
}

int rvd_store_key_add(rvd_store *s, const char *name, const char *key_hash)
{
    return s->ops->key_add(s, name, key_hash);
}

int rvd_store_key_find(rvd_store *s, const char *key_hash, char *owner)
{
    return s->ops->key_find(s, key_hash, owner);
}

int rvd_store_key_revoke(rvd_store *s, const char *name, long *dismissed)
{
    return s->ops->key_revoke(s, name, dismissed);
}

int rvd_store_key_list(rvd_store *s, rvd_key_info **keys, size_t *n)
{
    return s->ops->key_list(s, keys, n);
}

int rvd_store_wait(rvd_store *s, int timeout_ms)
{
    return s->ops->wait ? s->ops->wait(s, timeout_ms) : -1;
}
