/*
 * rv_cache.h — the Green's-function table cache: a content-addressed store of
 * double arrays in one SQLite file, shared by the CLI and the daemon (issue 3,
 * "Green's-function tables"; issue 5 for the daemon's var/cache.db).
 *
 * Two halves:
 *
 * 1. Keys. A table is named by the SHA-256 of a canonical encoding of exactly
 *    the inputs it depends on (the ground, the contact width, the grids, ...)
 *    and of RV_CORE_VERSION, written as 64 lowercase hex digits. The caller
 *    feeds the inputs to an incremental hasher:
 *
 *        rv_cache_key k;
 *        char key[RV_CACHE_KEY_LEN + 1];
 *        rv_cache_key_init(&k);                       (hashes RV_CORE_VERSION)
 *        rv_cache_key_add_string(&k, "H(beta,omega)"); (what the table is)
 *        rv_cache_key_add_doubles(&k, omega, n_omega);
 *        ...
 *        if (rv_cache_key_finish(&k, key) != RV_OK) ... (a NaN was added)
 *
 *    The encoding is canonical, so equal inputs give equal keys on any machine
 *    and any compiler: every item is a one-byte type tag followed by its value;
 *    integers and lengths are 8 bytes little-endian; a double is its IEEE-754
 *    bit pattern, little-endian, with -0.0 hashed as 0.0 (they compare equal)
 *    and NaN refused (it has many bit patterns and compares unequal to itself).
 *    Strings and arrays carry their length, and the tags keep a double apart
 *    from a u64 with the same bits, so no two different item sequences share
 *    an encoding. The order of items matters. Exact layout:
 *
 *        double          'd' bits[8]
 *        double array    'D' count[8] bits[8]...   (one item, not count 'd's)
 *        u64             'u' value[8]
 *        string          's' length[8] bytes...    (no terminating NUL)
 *
 *    and rv_cache_key_init adds the string RV_CORE_VERSION first.
 *
 * 2. The store. rv_cache_open(path, max_bytes, &cache) opens (creating it if
 *    need be) an SQLite file in WAL mode with a 5 s busy timeout; every write
 *    is one BEGIN IMMEDIATE transaction. A value is an array of n > 0 doubles
 *    (a complex array is 2n doubles, re/im interleaved as rv_complex is laid
 *    out) stored bit-exactly as a little-endian BLOB with a short "kind" label.
 *    rv_cache_get returns a malloc'ed copy; rv_cache_put inserts or replaces,
 *    then evicts least-recently-used tables (a get counts as a use) while the
 *    tables' total size exceeds max_bytes.
 *
 * Threads and processes: a handle is one SQLite connection and must be used by
 * one thread at a time (give each thread its own handle). Any number of
 * handles in any number of threads and processes may share one file; SQLite's
 * locking serialises the writers and the busy timeout makes them wait for each
 * other instead of failing. max_bytes is enforced by each handle on its own
 * puts, so handles sharing a file should agree on it.
 *
 * The file is a rebuildable cache: a file written by another schema version
 * of this module is emptied and rebuilt on open. A file that is not an SQLite
 * database, is corrupt, or is an SQLite database of something else (e.g. the
 * daemon's jobs.db) is refused with RV_EIO and left untouched; damage found
 * later (a row whose BLOB is not n doubles, a broken page) fails that call with
 * RV_EIO. SQLite keeps no checksums, so bytes flipped inside a stored array
 * would go unnoticed; damage to the file's structure is reported. A file or
 * directory the process may not write is opened read-only: gets work, puts
 * fail with RV_EIO. (SQLite reads a WAL file in a directory it may not write
 * only while another process has the file open, or on a read-only mount;
 * otherwise the open fails with RV_EIO.)
 *
 * Errors are returned, never printed: RV_EINVAL for a broken argument rule,
 * RV_ENOMEM, RV_ERANGE for a table too large for the file or for max_bytes,
 * RV_EIO for anything the file or SQLite refused; rv_cache_error() then holds
 * SQLite's text for the log. No global state: handles are independent.
 */
#ifndef RV_CACHE_H
#define RV_CACHE_H

#include "../rv_common.h"

#include <stdint.h>

/* ---- SHA-256 (FIPS 180-4), incremental ---------------------------------- */

typedef struct {
    uint32_t state[8];
    uint64_t length; /* bytes hashed so far */
    unsigned char block[64];
    size_t fill; /* bytes waiting in block */
} rv_cache_sha256;

#define RV_CACHE_SHA256_SIZE 32 /* digest bytes */

void rv_cache_sha256_init(rv_cache_sha256 *s);
void rv_cache_sha256_add(rv_cache_sha256 *s, const void *data, size_t n);
/* Writes the digest; s must be initialised again before further use. */
void rv_cache_sha256_finish(rv_cache_sha256 *s, unsigned char digest[RV_CACHE_SHA256_SIZE]);

/* ---- keys: the canonical hasher -------------------------------------------- */

#define RV_CACHE_KEY_LEN 64 /* hex digits of a key; buffers need one more for the NUL */

typedef struct {
    rv_cache_sha256 sha;
    rv_status status; /* RV_OK until an item is refused; then sticky */
} rv_cache_key;

/* Starts a key and hashes RV_CORE_VERSION into it. */
void rv_cache_key_init(rv_cache_key *k);

/* Each add returns RV_OK, or RV_EINVAL (NaN, NULL pointer) and then hashes
 * nothing and makes rv_cache_key_finish fail too, so a caller may add many
 * items and check once at the end. rv_cache_key_add_doubles takes x = NULL
 * when n = 0. */
rv_status rv_cache_key_add_double(rv_cache_key *k, double x);
rv_status rv_cache_key_add_doubles(rv_cache_key *k, const double *x, size_t n);
rv_status rv_cache_key_add_u64(rv_cache_key *k, uint64_t v);
rv_status rv_cache_key_add_string(rv_cache_key *k, const char *s);

/* Writes the 64 lowercase hex digits and a NUL to key. Returns RV_OK, or
 * RV_EINVAL (key is then "") when an item was refused. */
rv_status rv_cache_key_finish(rv_cache_key *k, char key[RV_CACHE_KEY_LEN + 1]);

/* ---- the store -------------------------------------------------------------- */

typedef struct rv_cache rv_cache;

/* Opens the cache file at path (created if missing; its directory must
 * exist). max_bytes bounds the total size of the stored arrays (8 bytes per
 * double; the file adds SQLite's overhead, a few percent); 0 means no bound.
 * On success *out is the handle, else NULL: RV_EINVAL (path NULL or empty),
 * RV_ENOMEM, RV_EIO (cannot open or create, not a cache, corrupt). */
rv_status rv_cache_open(const char *path, size_t max_bytes, rv_cache **out);

/* Closes the handle; NULL is allowed. */
void rv_cache_close(rv_cache *cache);

/* 1 if the handle could only open the file read-only (puts then fail). */
int rv_cache_read_only(const rv_cache *cache);

/* Looks key up. A hit returns RV_OK with *data a malloc'ed copy of the n > 0
 * doubles (the caller frees it) and marks the table used; a miss returns RV_OK
 * with *data = NULL and *n = 0. Errors: RV_EINVAL (a NULL argument, key not
 * 64 lowercase hex digits), RV_ENOMEM, RV_EIO (the file failed or the row is
 * corrupt); *data is then NULL too. Failing to mark the table used (read-only
 * file, lock timeout) is not an error: the data is still returned. */
rv_status rv_cache_get(rv_cache *cache, const char *key, double **data, size_t *n);

/* Stores n > 0 doubles under key, replacing any table there, with kind a
 * short label (1–64 bytes, e.g. "H" or "G"; informational — put what the
 * table is into the key too). Then evicts least-recently-used tables until the
 * total fits max_bytes. Errors: RV_EINVAL (NULL, n = 0, bad key or kind),
 * RV_ERANGE (the table alone exceeds max_bytes or SQLite's limit — nothing is
 * stored or evicted), RV_ENOMEM, RV_EIO (read-only, the file failed; nothing
 * changed). */
rv_status rv_cache_put(rv_cache *cache, const char *key, const char *kind, const double *data,
                       size_t n);

/* ---- a second level -------------------------------------------------------------
 *
 * Behind the file a front end may put a second store of the same keys and
 * values (e.g. a database that the workers of many machines share; the core
 * does not know what it is). rv_cache_get then asks it on a miss of the file
 * and keeps what it finds in the file; rv_cache_put writes both. lock/unlock
 * give one caller at a time, across every user of the level, the right to
 * build the table of key (rv_tables_htable: the second caller waits and then
 * finds the first one's table); either may be NULL. The level's failures
 * are misses, never errors: it is an accelerator like the file. user is
 * borrowed and must outlive the handle's use of the level. */
typedef struct {
    void *user;
    /* RV_OK with *data malloc'ed (n doubles) and kind (at most 64 bytes + NUL)
     * on a hit; RV_OK with *data NULL on a miss */
    rv_status (*get)(void *user, const char *key, char kind[65], double **data, size_t *n);
    rv_status (*put)(void *user, const char *key, const char *kind, const double *data, size_t n);
    rv_status (*lock)(void *user, const char *key); /* waits for the holder */
    void (*unlock)(void *user, const char *key);
} rv_cache_level;

/* Attaches a second level (copied; NULL detaches). */
void rv_cache_set_level(rv_cache *cache, const rv_cache_level *level);
/* 1 when a second level is attached. */
int rv_cache_has_level(const rv_cache *cache);
/* Gets the second level answered on this handle (rv_cache_statistics.level_hits). */
uint64_t rv_cache_level_hits(const rv_cache *cache);
/* The level's build lock on key (RV_OK at once without a level or lock). */
rv_status rv_cache_lock(rv_cache *cache, const char *key);
void rv_cache_unlock(rv_cache *cache, const char *key);

typedef struct {
    uint64_t hits;      /* gets that found their key, by this handle since open */
    uint64_t misses;    /* gets that did not */
    uint64_t puts;      /* successful puts */
    uint64_t evictions; /* tables this handle's puts evicted */
    uint64_t rows;      /* tables in the file now (all handles) */
    uint64_t bytes;     /* their total size in bytes, 8 per double */
    uint64_t level_hits; /* misses of the file that the second level answered */
} rv_cache_statistics;

/* Fills *stats. RV_EINVAL for NULL, RV_EIO if the file cannot be read (the
 * per-handle counters are filled anyway, rows and bytes are 0). */
rv_status rv_cache_stats(rv_cache *cache, rv_cache_statistics *stats);

/* SQLite's text for the last failure on this handle ("" if none): for logs. */
const char *rv_cache_error(const rv_cache *cache);

#endif
