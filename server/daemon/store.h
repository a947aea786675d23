/*
 * store.h — the job store of railvibd: jobs (request, status, progress,
 * result or problem) and API keys, in one durable place.
 *
 * The store IS the queue: a job is accepted by writing it here, a worker
 * claims the next one here, and a restart (or a crash) finds every job where
 * it was — nothing lives only in memory. The interface is small and speaks
 * only in rvd_job records and JSON text; two implementations sit behind it
 * (store_impl.h): SQLite, DIR/jobs.db (the default, one machine), and
 * PostgreSQL (--store postgresql://..., store_pg.c), which API and worker
 * processes on any number of machines share.
 *
 * Threads: an rvd_store handle is used by one thread at a time (one
 * database connection per handle); open one per worker, and a small pool for the
 * HTTP threads. Every function returns 0 on success, RVD_STORE_NOTFOUND when
 * the job or key does not exist (or is not the caller's), RVD_STORE_CONFLICT
 * where noted, or RVD_STORE_ERROR (the database failed: a 500/503).
 */
#ifndef RVD_STORE_H
#define RVD_STORE_H

#include <stddef.h>
#include <stdint.h>

enum { RVD_STORE_OK = 0, RVD_STORE_NOTFOUND = 1, RVD_STORE_CONFLICT = 2, RVD_STORE_ERROR = -1 };

/* The job states of OGC API – Processes. */
typedef enum {
    RVD_ACCEPTED = 0, /* queued */
    RVD_RUNNING,
    RVD_SUCCESSFUL,
    RVD_FAILED,
    RVD_DISMISSED, /* cancelled by its owner */
    RVD_STATE_COUNT
} rvd_state;

const char *rvd_state_name(rvd_state s);
/* -1 for an unknown name. */
int rvd_state_parse(const char *name);

#define RVD_ID_LEN   32 /* hex digits of a job id */
#define RVD_HASH_LEN 64 /* hex digits of a SHA-256 */
#define RVD_NAME_MAX 64 /* owner (key) names, kinds, stages */

/* A job as the status document shows it (result and request kept apart). */
typedef struct {
    char id[RVD_ID_LEN + 1];
    char owner[RVD_NAME_MAX];
    char kind[RVD_NAME_MAX];
    rvd_state state;
    double fraction;
    char stage[RVD_NAME_MAX];
    int64_t created, started, finished; /* ms since the epoch; 0: not yet */
    char *problem;                      /* JSON text, malloc'ed, or NULL */
    long cache_hits, cache_misses;
    int from_store; /* the result is another job's (identical request) */
    int attempts;   /* times a worker started it */
} rvd_job;

void rvd_job_clear(rvd_job *j); /* frees problem */

typedef struct rvd_store rvd_store;

/* Whether url is a --store value: NULL, "" or "sqlite" (DIR/jobs.db), or
 * postgresql://... (postgres://...). RVD_STORE_ERROR with why[] naming the
 * option otherwise. */
int rvd_store_url_check(const char *url, char *why, size_t why_size);
/* 1 when url names a shared (PostgreSQL) store. */
int rvd_store_is_shared(const char *url);

/* Opens the store url names (see rvd_store_url_check): with SQLite, DIR/jobs.db
 * (created when needed); with PostgreSQL, a connection, the schema created
 * or migrated first. RVD_STORE_ERROR with why[] (for the log) on failure. */
int rvd_store_open(const char *url, const char *dir, rvd_store **out, char *why, size_t why_size);
void rvd_store_close(rvd_store *s);
/* A description of the last error (for logs). */
const char *rvd_store_error(const rvd_store *s);
/* "sqlite" or "postgresql". */
const char *rvd_store_kind(const rvd_store *s);

/* ---- jobs ---- */

/* What a new job is. idem_key may be NULL. */
typedef struct {
    const char *owner, *kind, *request, *request_hash, *idem_key;
} rvd_new_job;

/* Creates a queued job, in one transaction:
 *   - idem_key given and already used by owner: *j is that job, *existed = 1
 *     (RVD_STORE_CONFLICT when its request hash differs);
 *   - a successful job of the same owner with the same request hash exists:
 *     the new job is created already successful with that job's result
 *     (from_store), *reused = 1 (another owner's results are never reused:
 *     that would tell who ran what);
 *   - otherwise, when owner has per_owner_max queued jobs or the queue holds
 *     queue_max jobs (0: no limit), nothing is created and *full is 1 (per
 *     owner) or 2 (global); when the results the owner's jobs hold are
 *     quota_bytes or more (0: no quota), *full is 3 and *stored_bytes (may
 *     be NULL) their size;
 *   - else a new accepted job. */
int rvd_store_create(rvd_store *s, const rvd_new_job *nj, long queue_max, long per_owner_max,
                     int64_t quota_bytes, rvd_job *j, int *existed, int *reused, int *full,
                     int64_t *stored_bytes);

/* owner NULL: any owner (the workers). */
int rvd_store_get(rvd_store *s, const char *owner, const char *id, rvd_job *j);

/* The owner's jobs, newest first; state < 0: every state. *jobs is
 * malloc'ed (free each with rvd_job_clear, then the array). */
int rvd_store_list(rvd_store *s, const char *owner, int state, long limit, long offset,
                   rvd_job **jobs, size_t *n, long *total);

/* The result text of a successful job (malloc'ed) */
int rvd_store_result(rvd_store *s, const char *owner, const char *id, char **result);
/* A successful job's result in pieces, for answering it without a copy of
 * the whole text (GET .../results streams it). rvd_store_result_locate:
 * where the text is, *ref (opaque: a locator valid until the job holding
 * the text is removed) and its *size in bytes. rvd_store_result_read: n
 * bytes of it from offset into buf, each call on its own (a slow reader
 * holds no transaction between calls); RVD_STORE_NOTFOUND when the text is
 * gone (removed meanwhile) or shorter than offset + n. */
int rvd_store_result_locate(rvd_store *s, const char *owner, const char *id, int64_t *ref,
                            int64_t *size);
int rvd_store_result_read(rvd_store *s, int64_t ref, int64_t offset, void *buf, size_t n);
/* The request document of a job (malloc'ed). */
int rvd_store_request(rvd_store *s, const char *id, char **request);

/* Claims the next queued job for a worker, fairly: the owners with queued
 * jobs take turns (round robin), each owner's jobs in the order accepted,
 * skipping the owners that have max_running_per_owner jobs running already
 * (0: no limit), so that one key cannot hold every worker.
 * RVD_STORE_NOTFOUND when no job may start. Marks it running. */
int rvd_store_claim(rvd_store *s, long max_running_per_owner, rvd_job *j);

/* Progress of a running job; *dismissed = 1 when its owner cancelled it. */
int rvd_store_progress(rvd_store *s, const char *id, double fraction, const char *stage,
                       int *dismissed);

/* Ends a running job: result (successful) or problem (failed). A job that
 * was dismissed meanwhile stays dismissed. */
int rvd_store_finish(rvd_store *s, const char *id, const char *result, const char *problem,
                     long cache_hits, long cache_misses);

/* Puts a running job back in the queue (shutdown), not counting the attempt. */
int rvd_store_requeue(rvd_store *s, const char *id);

/* DELETE: an accepted or running job becomes dismissed (the worker notices
 * at its next progress report), *j its new status; a finished one
 * (successful, failed or dismissed) is removed with its result, *removed = 1
 * and *j what it was. Jobs that reused its result keep that result. */
int rvd_store_cancel(rvd_store *s, const char *owner, const char *id, rvd_job *j, int *removed);

/* Leases: a worker process renews the jobs it runs (every few seconds, and
 * with each progress report); a running job whose lease is older than
 * stale_ms has lost its worker (a crash, kill -9, a lost machine) and is
 * queued again — or failed with the reason once it has been started
 * max_attempts times. Any worker process may recover any job, so several
 * worker processes can share the store. */
/* attempts[i] is the attempt of ids[i] the caller runs (rvd_job.attempts at
 * its claim): a job taken over by another worker since is not renewed
 * (PostgreSQL; SQLite renews by id alone). */
int rvd_store_renew(rvd_store *s, const char *const *ids, const int *attempts, size_t n);
int rvd_store_recover(rvd_store *s, int max_attempts, int64_t stale_ms, long *requeued, long *failed);

/* Retention: removes the finished jobs (successful, failed, dismissed)
 * that finished more than older_than_ms ago, with their results (a few
 * hundred a call; 0: none), *removed of them; then gives free pages back
 * to the file system (incremental vacuum) and truncates the WAL. */
int rvd_store_sweep(rvd_store *s, int64_t older_than_ms, long *removed);

/* Waits up to timeout_ms for a job to be queued, requeued or to end (any
 * process, any machine) on a store that can tell: 1 when told, 0 at the
 * timeout, -1 when this store cannot tell (SQLite: the caller waits on its
 * own). Only a worker's handle should wait (PostgreSQL: LISTEN). */
int rvd_store_wait(rvd_store *s, int timeout_ms);

/* Jobs per state (counts[RVD_STATE_COUNT]). */
int rvd_store_counts(rvd_store *s, long *counts);

/* Writes and commits one small row: whether the store can take writes now
 * (a full disk or a read-only file answers RVD_STORE_ERROR). */
int rvd_store_probe_write(rvd_store *s);

/* ---- API keys (only their SHA-256 is stored) ---- */

/* RVD_STORE_CONFLICT: the name exists. */
int rvd_store_key_add(rvd_store *s, const char *name, const char *key_hash);
/* The owner name of an active key, in owner[RVD_NAME_MAX]. */
int rvd_store_key_find(rvd_store *s, const char *key_hash, char *owner);
/* Revokes the key and dismisses its queued and running jobs (*dismissed of
 * them; a running one stops at its worker's next look). Its finished jobs
 * stay until they expire (rvd_store_sweep). */
int rvd_store_key_revoke(rvd_store *s, const char *name, long *dismissed);

typedef struct {
    char name[RVD_NAME_MAX];
    int64_t created, revoked; /* ms; revoked 0: active */
} rvd_key_info;
int rvd_store_key_list(rvd_store *s, rvd_key_info **keys, size_t *n);

#endif
