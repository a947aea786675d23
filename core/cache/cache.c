/*
 * cache.c — the Green's-function table cache (rv_cache.h): SHA-256, the
 * canonical key encoding, and the SQLite store.
 *
 * Why a hash of the inputs and not the inputs themselves: a table of H(β, ω)
 * depends on a whole ground (any number of layers), a contact width and two
 * grids — hundreds of numbers. Hashing them into 32 bytes gives a fixed-size
 * primary key, and SHA-256 makes an accidental collision (which would return
 * another site's table without any error) impossible in practice, where a
 * 64-bit checksum would merely make it unlikely. It is implemented here
 * (FIPS 180-4, §6.2) because it is a hundred lines and the core takes on no
 * crypto library for it.
 *
 * The store. One table of rows (key, kind, created, last_used, bytes, n,
 * data), data last so that scans of the small columns never read the BLOB's
 * overflow pages, and an index on (last_used, bytes) that both orders the
 * eviction and covers the SUM(bytes) each put makes. last_used is the time in
 * Unix seconds, but forced strictly increasing across the whole file
 * (max(now, newest + 1 µs), inside the write transaction), so the LRU order
 * is exact even for two uses within one clock tick or a clock that stepped
 * back. A get reads outside any transaction (WAL readers never wait for the
 * writer) and then marks the row used in its own short write transaction.
 *
 * Durability: synchronous=NORMAL in WAL mode survives a crash of the process
 * but may lose the last commits on a power cut. For a rebuildable cache that
 * is the right trade: a lost table is recomputed. The file is not vacuumed:
 * pages freed by eviction are reused by later puts, so it stays near
 * max_bytes plus SQLite's overhead.
 *
 * A small table cache_meta holds ("format", "railvib-cache") — which makes a
 * file ours, so that a wrong path pointing at some other database is refused,
 * not wiped — and ("schema_version", "1"); a file of another schema version
 * has all its tables dropped and the schema recreated.
 */
#include "rv_cache.h"

#include <sqlite3.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/statvfs.h>
#include <time.h>

/* ---- SHA-256 ------------------------------------------------------------------ */

static const uint32_t sha256_k[64] = {
    0x428a2f98, 0x71374491, 0xb5c0fbcf, 0xe9b5dba5, 0x3956c25b, 0x59f111f1, 0x923f82a4, 0xab1c5ed5,
    0xd807aa98, 0x12835b01, 0x243185be, 0x550c7dc3, 0x72be5d74, 0x80deb1fe, 0x9bdc06a7, 0xc19bf174,
    0xe49b69c1, 0xefbe4786, 0x0fc19dc6, 0x240ca1cc, 0x2de92c6f, 0x4a7484aa, 0x5cb0a9dc, 0x76f988da,
    0x983e5152, 0xa831c66d, 0xb00327c8, 0xbf597fc7, 0xc6e00bf3, 0xd5a79147, 0x06ca6351, 0x14292967,
    0x27b70a85, 0x2e1b2138, 0x4d2c6dfc, 0x53380d13, 0x650a7354, 0x766a0abb, 0x81c2c92e, 0x92722c85,
    0xa2bfe8a1, 0xa81a664b, 0xc24b8b70, 0xc76c51a3, 0xd192e819, 0xd6990624, 0xf40e3585, 0x106aa070,
    0x19a4c116, 0x1e376c08, 0x2748774c, 0x34b0bcb5, 0x391c0cb3, 0x4ed8aa4a, 0x5b9cca4f, 0x682e6ff3,
    0x748f82ee, 0x78a5636f, 0x84c87814, 0x8cc70208, 0x90befffa, 0xa4506ceb, 0xbef9a3f7, 0xc67178f2};

static uint32_t rotr(uint32_t x, unsigned n)
{
    return (x >> n) | (x << (32 - n));
}

/* One 64-byte block into the state (FIPS 180-4 §6.2.2). */
static void sha256_block(uint32_t h[8], const unsigned char *p)
{
    uint32_t w[64];
    for (int i = 0; i < 16; i++)
        w[i] = (uint32_t)p[4 * i] << 24 | (uint32_t)p[4 * i + 1] << 16 |
               (uint32_t)p[4 * i + 2] << 8 | (uint32_t)p[4 * i + 3];
    for (int i = 16; i < 64; i++) {
        uint32_t s0 = rotr(w[i - 15], 7) ^ rotr(w[i - 15], 18) ^ (w[i - 15] >> 3);
        uint32_t s1 = rotr(w[i - 2], 17) ^ rotr(w[i - 2], 19) ^ (w[i - 2] >> 10);
        w[i] = w[i - 16] + s0 + w[i - 7] + s1;
    }
    uint32_t a = h[0], b = h[1], c = h[2], d = h[3], e = h[4], f = h[5], g = h[6], hh = h[7];
    for (int i = 0; i < 64; i++) {
        uint32_t t1 = hh + (rotr(e, 6) ^ rotr(e, 11) ^ rotr(e, 25)) + ((e & f) ^ (~e & g)) +
                      sha256_k[i] + w[i];
        uint32_t t2 = (rotr(a, 2) ^ rotr(a, 13) ^ rotr(a, 22)) + ((a & b) ^ (a & c) ^ (b & c));
        hh = g;
        g = f;
        f = e;
        e = d + t1;
        d = c;
        c = b;
        b = a;
        a = t1 + t2;
    }
    h[0] += a;
    h[1] += b;
    h[2] += c;
    h[3] += d;
    h[4] += e;
    h[5] += f;
    h[6] += g;
    h[7] += hh;
}

void rv_cache_sha256_init(rv_cache_sha256 *s)
{
    static const uint32_t h0[8] = {0x6a09e667, 0xbb67ae85, 0x3c6ef372, 0xa54ff53a,
                                   0x510e527f, 0x9b05688c, 0x1f83d9ab, 0x5be0cd19};
    memcpy(s->state, h0, sizeof h0);
    s->length = 0;
    s->fill = 0;
}

void rv_cache_sha256_add(rv_cache_sha256 *s, const void *data, size_t n)
{
    const unsigned char *p = data;
    s->length += n;
    if (s->fill > 0) {
        size_t take = 64 - s->fill < n ? 64 - s->fill : n;
        memcpy(s->block + s->fill, p, take);
        s->fill += take;
        p += take;
        n -= take;
        if (s->fill < 64) return;
        sha256_block(s->state, s->block);
        s->fill = 0;
    }
    for (; n >= 64; p += 64, n -= 64)
        sha256_block(s->state, p);
    memcpy(s->block, p, n);
    s->fill = n;
}

void rv_cache_sha256_finish(rv_cache_sha256 *s, unsigned char digest[RV_CACHE_SHA256_SIZE])
{
    /* Padding (§5.1.1): a 1 bit, zeros to 56 mod 64 bytes, the length in bits
     * as a big-endian 64-bit number. */
    uint64_t bits = s->length * 8;
    unsigned char pad[72] = {0x80};
    size_t npad = (s->fill < 56 ? 56 : 120) - s->fill;
    for (int i = 0; i < 8; i++)
        pad[npad + (size_t)i] = (unsigned char)(bits >> (56 - 8 * i));
    rv_cache_sha256_add(s, pad, npad + 8);
    for (int i = 0; i < 8; i++) {
        digest[4 * i] = (unsigned char)(s->state[i] >> 24);
        digest[4 * i + 1] = (unsigned char)(s->state[i] >> 16);
        digest[4 * i + 2] = (unsigned char)(s->state[i] >> 8);
        digest[4 * i + 3] = (unsigned char)s->state[i];
    }
}

/* ---- keys --------------------------------------------------------------------- */

static void put_le64(unsigned char *out, uint64_t v)
{
    for (int i = 0; i < 8; i++)
        out[i] = (unsigned char)(v >> (8 * i));
}

static uint64_t get_le64(const unsigned char *in)
{
    uint64_t v = 0;
    for (int i = 0; i < 8; i++)
        v |= (uint64_t)in[i] << (8 * i);
    return v;
}

/* The bits hashed for x: -0.0 as +0.0. The caller has refused NaN. */
static uint64_t canonical_bits(double x)
{
    uint64_t bits;
    if (x == 0) x = 0.0;
    memcpy(&bits, &x, sizeof bits);
    return bits;
}

static void add_tagged(rv_cache_key *k, char tag, uint64_t v)
{
    unsigned char item[9];
    item[0] = (unsigned char)tag;
    put_le64(item + 1, v);
    rv_cache_sha256_add(&k->sha, item, sizeof item);
}

static rv_status refuse(rv_cache_key *k)
{
    k->status = RV_EINVAL;
    return RV_EINVAL;
}

void rv_cache_key_init(rv_cache_key *k)
{
    rv_cache_sha256_init(&k->sha);
    k->status = RV_OK;
    rv_cache_key_add_string(k, RV_CORE_VERSION);
}

rv_status rv_cache_key_add_double(rv_cache_key *k, double x)
{
    if (x != x) return refuse(k);
    add_tagged(k, 'd', canonical_bits(x));
    return RV_OK;
}

rv_status rv_cache_key_add_doubles(rv_cache_key *k, const double *x, size_t n)
{
    if (!x && n > 0) return refuse(k);
    for (size_t i = 0; i < n; i++)
        if (x[i] != x[i]) return refuse(k);
    add_tagged(k, 'D', (uint64_t)n);
    unsigned char chunk[8 * 64];
    for (size_t i = 0; i < n;) {
        size_t m = 0;
        for (; m < 64 && i < n; m++, i++)
            put_le64(chunk + 8 * m, canonical_bits(x[i]));
        rv_cache_sha256_add(&k->sha, chunk, 8 * m);
    }
    return RV_OK;
}

rv_status rv_cache_key_add_u64(rv_cache_key *k, uint64_t v)
{
    add_tagged(k, 'u', v);
    return RV_OK;
}

rv_status rv_cache_key_add_string(rv_cache_key *k, const char *s)
{
    if (!s) return refuse(k);
    size_t len = strlen(s);
    add_tagged(k, 's', (uint64_t)len);
    rv_cache_sha256_add(&k->sha, s, len);
    return RV_OK;
}

rv_status rv_cache_key_finish(rv_cache_key *k, char key[RV_CACHE_KEY_LEN + 1])
{
    static const char hex[] = "0123456789abcdef";
    unsigned char digest[RV_CACHE_SHA256_SIZE];
    key[0] = '\0';
    if (k->status != RV_OK) return k->status;
    rv_cache_sha256_finish(&k->sha, digest);
    for (int i = 0; i < RV_CACHE_SHA256_SIZE; i++) {
        key[2 * i] = hex[digest[i] >> 4];
        key[2 * i + 1] = hex[digest[i] & 15];
    }
    key[RV_CACHE_KEY_LEN] = '\0';
    return RV_OK;
}

/* ---- the store: statements ----------------------------------------------------- */

#define SCHEMA_VERSION  "1"
#define BUSY_TIMEOUT_MS 5000
#define MAX_KIND_LEN    64
#define NOT_A_CACHE     "an SQLite database, but not a railvib table cache"

enum {
    ST_BEGIN,
    ST_COMMIT,
    ST_ROLLBACK,
    ST_SELECT,
    ST_TOUCH,
    ST_INSERT,
    ST_TOTAL,
    ST_LRU,
    ST_DELETE,
    ST_COUNT
};

/* "Newest + 1 µs" is several ulps of a present-day Unix time (ulp 2.4e-7 s),
 * so the stamp is strictly larger than every other in the file. */
static const char *const statement_sql[ST_COUNT] = {
    [ST_BEGIN] = "BEGIN IMMEDIATE",
    [ST_COMMIT] = "COMMIT",
    [ST_ROLLBACK] = "ROLLBACK",
    [ST_SELECT] = "SELECT n, data FROM tables WHERE key = ?1",
    [ST_TOUCH] = "UPDATE tables SET last_used = "
                 "max(?2, coalesce((SELECT max(last_used) FROM tables), 0) + 1e-6) "
                 "WHERE key = ?1",
    [ST_INSERT] = "INSERT OR REPLACE INTO tables (key, kind, created, last_used, bytes, n, data) "
                  "VALUES (?1, ?2, ?3, "
                  "max(?3, coalesce((SELECT max(last_used) FROM tables), 0) + 1e-6), ?4, ?5, ?6)",
    [ST_TOTAL] = "SELECT count(*), coalesce(sum(bytes), 0) FROM tables",
    [ST_LRU] = "SELECT rowid, bytes FROM tables WHERE key <> ?1 ORDER BY last_used LIMIT 1",
    [ST_DELETE] = "DELETE FROM tables WHERE rowid = ?1",
};

static const char schema_sql[] =
    "CREATE TABLE tables (key TEXT PRIMARY KEY, kind TEXT NOT NULL, created REAL NOT NULL, "
    "last_used REAL NOT NULL, bytes INTEGER NOT NULL, n INTEGER NOT NULL, data BLOB NOT NULL);"
    "CREATE INDEX tables_lru ON tables (last_used, bytes);"
    "CREATE TABLE cache_meta (name TEXT PRIMARY KEY, value TEXT NOT NULL);"
    "INSERT INTO cache_meta VALUES ('format', 'railvib-cache'), "
    "('schema_version', '" SCHEMA_VERSION "');";

struct rv_cache {
    sqlite3 *db;
    size_t max_bytes; /* 0: no bound */
    int read_only;
    int sqlite_rc; /* primary SQLite code of the last failure */
    rv_cache_statistics counters;
    rv_cache_level level; /* get == NULL: none */
    sqlite3_stmt *stmt[ST_COUNT]; /* prepared on first use */
    char error[256];
};

static void set_error_text(rv_cache *c, const char *text)
{
    snprintf(c->error, sizeof c->error, "%s", text);
}

/* Records SQLite's failure rc and maps it to a status. */
static rv_status fail(rv_cache *c, int rc)
{
    c->sqlite_rc = rc & 0xff;
    set_error_text(c, c->db ? sqlite3_errmsg(c->db) : sqlite3_errstr(rc));
    switch (rc & 0xff) {
    case SQLITE_NOMEM: return RV_ENOMEM;
    case SQLITE_TOOBIG: return RV_ERANGE;
    default: return RV_EIO;
    }
}

/* The statement `which`, reset and with its bindings cleared; NULL on failure
 * (*status says why). */
static sqlite3_stmt *statement(rv_cache *c, int which, rv_status *status)
{
    sqlite3_stmt **st = &c->stmt[which];
    if (!*st) {
        int rc = sqlite3_prepare_v3(c->db, statement_sql[which], -1, SQLITE_PREPARE_PERSISTENT, st,
                                    NULL);
        if (rc != SQLITE_OK) {
            *status = fail(c, rc);
            *st = NULL;
            return NULL;
        }
    }
    sqlite3_reset(*st);
    sqlite3_clear_bindings(*st);
    return *st;
}

/* Runs a statement that returns no rows. */
static rv_status run(rv_cache *c, int which)
{
    rv_status s = RV_OK;
    sqlite3_stmt *st = statement(c, which, &s);
    if (!st) return s;
    int rc = sqlite3_step(st);
    sqlite3_reset(st);
    return rc == SQLITE_DONE ? RV_OK : fail(c, rc);
}

static void rollback(rv_cache *c)
{
    if (sqlite3_get_autocommit(c->db)) return;
    rv_status s = RV_OK;
    sqlite3_stmt *st = statement(c, ST_ROLLBACK, &s);
    if (st) {
        sqlite3_step(st);
        sqlite3_reset(st);
    }
}

static double now_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int valid_key(const char *key)
{
    if (!key) return 0;
    for (int i = 0; i < RV_CACHE_KEY_LEN; i++)
        if (!((key[i] >= '0' && key[i] <= '9') || (key[i] >= 'a' && key[i] <= 'f'))) return 0;
    return key[RV_CACHE_KEY_LEN] == '\0';
}

static int host_is_little_endian(void)
{
    const uint16_t one = 1;
    unsigned char first;
    memcpy(&first, &one, 1);
    return first == 1;
}

/* ---- the store: opening and the schema ------------------------------------------ */

typedef enum { SCHEMA_EMPTY, SCHEMA_CURRENT, SCHEMA_OTHER_VERSION, SCHEMA_FOREIGN } schema_state;

/* One integer or text from a one-row query (text copied into buf). */
static rv_status query_one(rv_cache *c, const char *sql, sqlite3_int64 *value, char *buf,
                           size_t size)
{
    sqlite3_stmt *st = NULL;
    int rc = sqlite3_prepare_v2(c->db, sql, -1, &st, NULL);
    if (rc != SQLITE_OK) return fail(c, rc);
    rc = sqlite3_step(st);
    if (rc == SQLITE_ROW) {
        if (value) *value = sqlite3_column_int64(st, 0);
        if (buf) {
            const unsigned char *text = sqlite3_column_text(st, 0);
            snprintf(buf, size, "%s", text ? (const char *)text : "");
        }
        rc = SQLITE_DONE;
    } else if (rc == SQLITE_DONE) {
        if (value) *value = 0;
        if (buf) buf[0] = '\0';
    }
    rv_status s = rc == SQLITE_DONE ? RV_OK : fail(c, rc);
    sqlite3_finalize(st);
    return s;
}

static rv_status read_schema_state(rv_cache *c, schema_state *state)
{
    sqlite3_int64 tables = 0, meta = 0;
    char format[32], version[32];
    rv_status s = query_one(c,
                            "SELECT count(*) FROM sqlite_master WHERE type = 'table' "
                            "AND name NOT LIKE 'sqlite!_%' ESCAPE '!'",
                            &tables, NULL, 0);
    if (s != RV_OK) return s;
    if (tables == 0) {
        *state = SCHEMA_EMPTY;
        return RV_OK;
    }
    s = query_one(c,
                  "SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name = 'cache_meta'",
                  &meta, NULL, 0);
    if (s != RV_OK) return s;
    *state = SCHEMA_FOREIGN;
    if (meta == 0) return RV_OK;
    s = query_one(c, "SELECT value FROM cache_meta WHERE name = 'format'", NULL, format,
                  sizeof format);
    if (s != RV_OK || strcmp(format, "railvib-cache") != 0) return s;
    s = query_one(c, "SELECT value FROM cache_meta WHERE name = 'schema_version'", NULL, version,
                  sizeof version);
    if (s != RV_OK) return s;
    *state = strcmp(version, SCHEMA_VERSION) == 0 ? SCHEMA_CURRENT : SCHEMA_OTHER_VERSION;
    return RV_OK;
}

/* Drops every table of the file (inside the caller's transaction): only for
 * a file whose cache_meta says it is a railvib cache. */
static rv_status drop_all_tables(rv_cache *c)
{
    for (;;) {
        char name[256], sql[300];
        rv_status s = query_one(c,
                                "SELECT name FROM sqlite_master WHERE type = 'table' "
                                "AND name NOT LIKE 'sqlite!_%' ESCAPE '!' LIMIT 1",
                                NULL, name, sizeof name);
        if (s != RV_OK) return s;
        if (!name[0]) return RV_OK;
        char *quoted = sqlite3_mprintf("DROP TABLE \"%w\"", name);
        if (!quoted) return RV_ENOMEM;
        snprintf(sql, sizeof sql, "%s", quoted);
        sqlite3_free(quoted);
        int rc = sqlite3_exec(c->db, sql, NULL, NULL, NULL);
        if (rc != SQLITE_OK) return fail(c, rc);
    }
}

static rv_status refuse_file(rv_cache *c, const char *why)
{
    c->sqlite_rc = 0;
    set_error_text(c, why);
    return RV_EIO;
}

/* Brings the file to the current schema: nothing to do (the common case, no
 * write needed), create it, or rebuild it. */
static rv_status setup_schema(rv_cache *c)
{
    schema_state state;
    rv_status s = read_schema_state(c, &state);
    if (s != RV_OK) return s;
    if (state == SCHEMA_CURRENT) return RV_OK;
    if (state == SCHEMA_FOREIGN) return refuse_file(c, NOT_A_CACHE);
    if (c->read_only) return refuse_file(c, "the cache needs (re)building but is read-only");

    s = run(c, ST_BEGIN);
    if (s != RV_OK) return s;
    s = read_schema_state(c, &state); /* another connection may have been first */
    if (s == RV_OK && state == SCHEMA_FOREIGN) s = refuse_file(c, NOT_A_CACHE);
    if (s == RV_OK && state == SCHEMA_OTHER_VERSION) s = drop_all_tables(c);
    if (s == RV_OK && state != SCHEMA_CURRENT) {
        int rc = sqlite3_exec(c->db, schema_sql, NULL, NULL, NULL);
        if (rc != SQLITE_OK) s = fail(c, rc);
    }
    if (s == RV_OK) s = run(c, ST_COMMIT);
    if (s != RV_OK) rollback(c);
    return s;
}

static void close_db(rv_cache *c)
{
    for (int i = 0; i < ST_COUNT; i++) {
        sqlite3_finalize(c->stmt[i]);
        c->stmt[i] = NULL;
    }
    sqlite3_close(c->db);
    c->db = NULL;
}

/* Switching a new file to WAL needs an exclusive lock, and SQLite answers
 * SQLITE_BUSY at once, without the busy handler, when another connection is
 * making the same switch (two handles opening a fresh file together): so the
 * switch is retried here for up to the busy timeout. A file already in WAL
 * mode (the mode persists in the file) needs no lock. */
static rv_status set_wal_mode(rv_cache *c)
{
    const struct timespec pause = {0, 2 * 1000 * 1000};
    for (int waited_ms = 0;; waited_ms += 2) {
        int rc = sqlite3_exec(c->db, "PRAGMA journal_mode = WAL", NULL, NULL, NULL);
        if (rc == SQLITE_OK) return RV_OK;
        if ((rc & 0xff) != SQLITE_BUSY || waited_ms >= BUSY_TIMEOUT_MS) return fail(c, rc);
        nanosleep(&pause, NULL);
    }
}

/* Opens the connection and the schema with the given SQLite open flags. The
 * file is first only read, so that garbage and other applications' databases
 * are refused before anything (even the journal mode) is written to them. */
static rv_status open_connection(rv_cache *c, const char *path, int flags)
{
    int rc = sqlite3_open_v2(path, &c->db, flags | SQLITE_OPEN_NOMUTEX, NULL);
    if (rc != SQLITE_OK) return fail(c, rc);
    sqlite3_busy_timeout(c->db, BUSY_TIMEOUT_MS);
    c->read_only = sqlite3_db_readonly(c->db, "main") == 1;
    schema_state state;
    rv_status s = read_schema_state(c, &state);
    if (s != RV_OK) return s;
    if (state == SCHEMA_FOREIGN) return refuse_file(c, NOT_A_CACHE);
    if (!c->read_only) {
        s = set_wal_mode(c);
        if (s != RV_OK) return s;
        /* Debian builds SQLite with SECURE_DELETE, which overwrites every
         * freed page with zeros: for a cache, an eviction then costs as much
         * as writing the table again, for nothing. */
        rc = sqlite3_exec(c->db, "PRAGMA synchronous = NORMAL; PRAGMA secure_delete = OFF", NULL,
                          NULL, NULL);
        if (rc != SQLITE_OK) return fail(c, rc);
    }
    return setup_schema(c);
}

static int not_writable(int rc)
{
    return rc == SQLITE_READONLY || rc == SQLITE_CANTOPEN || rc == SQLITE_PERM;
}

static int on_read_only_mount(const char *path)
{
    struct statvfs v;
    return statvfs(path, &v) == 0 && (v.f_flag & ST_RDONLY);
}

/* "file:PATH?mode=ro&immutable=1", PATH percent-encoded; NULL if out of memory. */
static char *immutable_uri(const char *path)
{
    static const char hex[] = "0123456789ABCDEF";
    size_t len = strlen(path);
    char *uri = malloc(5 + 3 * len + 24);
    if (!uri) return NULL;
    char *p = uri + sprintf(uri, "file:");
    for (const unsigned char *q = (const unsigned char *)path; *q; q++) {
        if ((*q >= 'a' && *q <= 'z') || (*q >= 'A' && *q <= 'Z') || (*q >= '0' && *q <= '9') ||
            strchr("/._-~", *q)) {
            *p++ = (char)*q;
        } else {
            *p++ = '%';
            *p++ = hex[*q >> 4];
            *p++ = hex[*q & 15];
        }
    }
    strcpy(p, "?mode=ro&immutable=1");
    return uri;
}

/* Read-only fallbacks, after a read-write open failed for want of permission.
 * A file the process may not write, in a directory it may write, opens
 * read-only as usual. In a directory it may not write, SQLite can read a
 * WAL-mode file only while its -wal and -shm files exist (a writer has it
 * open); otherwise the only way in is "immutable", which skips all locking —
 * safe only when nothing can write the file at all, i.e. on a read-only
 * mount (a shipped cache in a read-only image), so only that case uses it. */
static rv_status open_read_only(rv_cache *c, const char *path)
{
    rv_status s = open_connection(c, path, SQLITE_OPEN_READONLY);
    if (s == RV_OK || !not_writable(c->sqlite_rc)) return s;
    if (!on_read_only_mount(path)) {
        refuse_file(c, "in a directory this process may not write, a cache can only be read "
                       "while another process has it open");
        return RV_EIO;
    }
    close_db(c);
    char *uri = immutable_uri(path);
    if (!uri) return RV_ENOMEM;
    s = open_connection(c, uri, SQLITE_OPEN_READONLY | SQLITE_OPEN_URI);
    free(uri);
    return s;
}

rv_status rv_cache_open(const char *path, size_t max_bytes, rv_cache **out)
{
    if (!out) return RV_EINVAL;
    *out = NULL;
    if (!path || !path[0]) return RV_EINVAL;
    rv_cache *c = calloc(1, sizeof *c);
    if (!c) return RV_ENOMEM;
    c->max_bytes = max_bytes;

    rv_status s = open_connection(c, path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
    if (s != RV_OK && not_writable(c->sqlite_rc)) {
        close_db(c);
        s = open_read_only(c, path);
    }
    if (s != RV_OK) {
        close_db(c);
        free(c);
        return s;
    }
    c->read_only = sqlite3_db_readonly(c->db, "main") == 1;
    c->error[0] = '\0';
    c->sqlite_rc = 0;
    *out = c;
    return RV_OK;
}

void rv_cache_close(rv_cache *cache)
{
    if (!cache) return;
    close_db(cache);
    free(cache);
}

int rv_cache_read_only(const rv_cache *cache)
{
    return cache ? cache->read_only : 0;
}

const char *rv_cache_error(const rv_cache *cache)
{
    return cache ? cache->error : "";
}

/* ---- the store: get, put, stats -------------------------------------------------- */

/* Marks key used; failures are not reported (the LRU order is then a little
 * stale, nothing worse). */
static void touch(rv_cache *c, const char *key)
{
    if (c->read_only || run(c, ST_BEGIN) != RV_OK) return;
    rv_status s = RV_OK;
    sqlite3_stmt *st = statement(c, ST_TOUCH, &s);
    if (st) {
        sqlite3_bind_text(st, 1, key, RV_CACHE_KEY_LEN, SQLITE_STATIC);
        sqlite3_bind_double(st, 2, now_seconds());
        int rc = sqlite3_step(st);
        sqlite3_reset(st);
        if (rc == SQLITE_DONE && run(c, ST_COMMIT) == RV_OK) return;
    }
    rollback(c);
}

/* Copies a row's BLOB of n doubles (little-endian) into a new array. */
static rv_status decode_row(rv_cache *c, sqlite3_stmt *st, double **data, size_t *n)
{
    sqlite3_int64 count = sqlite3_column_int64(st, 0);
    const unsigned char *blob = sqlite3_column_blob(st, 1);
    sqlite3_int64 len = sqlite3_column_bytes(st, 1);
    if (!blob && sqlite3_errcode(c->db) == SQLITE_NOMEM) return fail(c, SQLITE_NOMEM);
    if (count <= 0 || (uint64_t)count > SIZE_MAX / sizeof(double) ||
        len != count * (sqlite3_int64)sizeof(double) || !blob)
        return refuse_file(c, "corrupt row: its data does not hold n doubles");
    double *copy = malloc((size_t)len);
    if (!copy) return RV_ENOMEM;
    if (host_is_little_endian()) {
        memcpy(copy, blob, (size_t)len);
    } else {
        for (sqlite3_int64 i = 0; i < count; i++) {
            uint64_t bits = get_le64(blob + 8 * i);
            memcpy(&copy[i], &bits, sizeof bits);
        }
    }
    *data = copy;
    *n = (size_t)count;
    return RV_OK;
}

static rv_status local_put(rv_cache *cache, const char *key, const char *kind, const double *data,
                           size_t n);

/* The file alone. */
static rv_status local_get(rv_cache *cache, const char *key, double **data, size_t *n)
{
    if (data) *data = NULL;
    if (n) *n = 0;
    if (!cache || !data || !n || !valid_key(key)) return RV_EINVAL;
    rv_status s = RV_OK;
    sqlite3_stmt *st = statement(cache, ST_SELECT, &s);
    if (!st) return s;
    sqlite3_bind_text(st, 1, key, RV_CACHE_KEY_LEN, SQLITE_STATIC);
    int rc = sqlite3_step(st);
    if (rc == SQLITE_DONE) {
        sqlite3_reset(st);
        cache->counters.misses++;
        return RV_OK;
    }
    s = rc == SQLITE_ROW ? decode_row(cache, st, data, n) : fail(cache, rc);
    sqlite3_reset(st); /* ends the read transaction before touch() writes */
    if (s != RV_OK) return s;
    cache->counters.hits++;
    touch(cache, key);
    return RV_OK;
}

rv_status rv_cache_get(rv_cache *cache, const char *key, double **data, size_t *n)
{
    rv_status s = local_get(cache, key, data, n);
    if (s != RV_OK || *data || !cache->level.get) return s;
    /* the second level: a table found there is kept in the file for next time */
    char kind[MAX_KIND_LEN + 1] = "";
    if (cache->level.get(cache->level.user, key, kind, data, n) != RV_OK || !*data || *n == 0) {
        free(*data);
        *data = NULL;
        *n = 0;
        return RV_OK; /* the level is an accelerator: its failure is a miss */
    }
    cache->counters.level_hits++;
    if (!cache->read_only) local_put(cache, key, kind[0] ? kind : "?", *data, *n);
    return RV_OK;
}

void rv_cache_set_level(rv_cache *cache, const rv_cache_level *level)
{
    if (!cache) return;
    if (level)
        cache->level = *level;
    else
        memset(&cache->level, 0, sizeof cache->level);
}

int rv_cache_has_level(const rv_cache *cache)
{
    return cache && cache->level.get;
}

uint64_t rv_cache_level_hits(const rv_cache *cache)
{
    return cache ? cache->counters.level_hits : 0;
}

rv_status rv_cache_lock(rv_cache *cache, const char *key)
{
    if (!cache || !valid_key(key)) return RV_EINVAL;
    return cache->level.lock ? cache->level.lock(cache->level.user, key) : RV_OK;
}

void rv_cache_unlock(rv_cache *cache, const char *key)
{
    if (cache && cache->level.unlock && valid_key(key)) cache->level.unlock(cache->level.user, key);
}

/* Total rows and bytes of the file. */
static rv_status totals(rv_cache *c, uint64_t *rows, uint64_t *bytes)
{
    rv_status s = RV_OK;
    sqlite3_stmt *st = statement(c, ST_TOTAL, &s);
    if (!st) return s;
    int rc = sqlite3_step(st);
    if (rc == SQLITE_ROW) {
        *rows = (uint64_t)sqlite3_column_int64(st, 0);
        *bytes = (uint64_t)sqlite3_column_int64(st, 1);
    }
    sqlite3_reset(st);
    return rc == SQLITE_ROW ? RV_OK : fail(c, rc);
}

/* Inside the put's transaction: deletes least-recently-used rows other than
 * key while the total exceeds max_bytes; *evicted counts them. */
static rv_status evict(rv_cache *c, const char *key, uint64_t *evicted)
{
    uint64_t rows = 0, total = 0;
    rv_status s = totals(c, &rows, &total);
    while (s == RV_OK && total > c->max_bytes) {
        sqlite3_stmt *st = statement(c, ST_LRU, &s);
        if (!st) break;
        sqlite3_bind_text(st, 1, key, RV_CACHE_KEY_LEN, SQLITE_STATIC);
        int rc = sqlite3_step(st);
        if (rc != SQLITE_ROW) {
            sqlite3_reset(st);
            if (rc != SQLITE_DONE) s = fail(c, rc);
            break; /* only key is left */
        }
        sqlite3_int64 rowid = sqlite3_column_int64(st, 0);
        uint64_t bytes = (uint64_t)sqlite3_column_int64(st, 1);
        sqlite3_reset(st);
        st = statement(c, ST_DELETE, &s);
        if (!st) break;
        sqlite3_bind_int64(st, 1, rowid);
        rc = sqlite3_step(st);
        sqlite3_reset(st);
        if (rc != SQLITE_DONE) {
            s = fail(c, rc);
            break;
        }
        total = bytes < total ? total - bytes : 0;
        (*evicted)++;
    }
    return s;
}

rv_status rv_cache_put(rv_cache *cache, const char *key, const char *kind, const double *data,
                       size_t n)
{
    rv_status s = local_put(cache, key, kind, data, n);
    if (s == RV_EINVAL || !cache->level.put) return s;
    /* the second level too, whatever the file said (full, read-only): other
     * machines gain from it; its failure only costs them the build */
    cache->level.put(cache->level.user, key, kind, data, n);
    return s;
}

static rv_status local_put(rv_cache *cache, const char *key, const char *kind, const double *data,
                           size_t n)
{
    if (!cache || !valid_key(key) || !kind || !data || n == 0) return RV_EINVAL;
    size_t kind_len = strlen(kind);
    if (kind_len == 0 || kind_len > MAX_KIND_LEN) return RV_EINVAL;
    if (n > (size_t)INT64_MAX / sizeof(double)) return RV_ERANGE;
    uint64_t bytes = (uint64_t)n * sizeof(double);
    if (cache->max_bytes && bytes > cache->max_bytes) return RV_ERANGE;
    if (cache->read_only) return refuse_file(cache, "the cache file is read-only");

    /* The BLOB is little-endian: the array itself on such a host, else a copy. */
    unsigned char *encoded = NULL;
    const void *blob = data;
    if (!host_is_little_endian()) {
        encoded = malloc((size_t)bytes);
        if (!encoded) return RV_ENOMEM;
        for (size_t i = 0; i < n; i++) {
            uint64_t bits;
            memcpy(&bits, &data[i], sizeof bits);
            put_le64(encoded + 8 * i, bits);
        }
        blob = encoded;
    }

    uint64_t evicted = 0;
    rv_status s = run(cache, ST_BEGIN);
    if (s == RV_OK) {
        sqlite3_stmt *st = statement(cache, ST_INSERT, &s);
        if (st) {
            double now = now_seconds();
            sqlite3_bind_text(st, 1, key, RV_CACHE_KEY_LEN, SQLITE_STATIC);
            sqlite3_bind_text(st, 2, kind, (int)kind_len, SQLITE_STATIC);
            sqlite3_bind_double(st, 3, now);
            sqlite3_bind_int64(st, 4, (sqlite3_int64)bytes);
            sqlite3_bind_int64(st, 5, (sqlite3_int64)n);
            int rc = sqlite3_bind_blob64(st, 6, blob, bytes, SQLITE_STATIC);
            if (rc == SQLITE_OK) rc = sqlite3_step(st);
            sqlite3_reset(st);
            sqlite3_clear_bindings(st); /* drop the pointer to the caller's array */
            if (rc != SQLITE_DONE) s = fail(cache, rc);
        }
        if (s == RV_OK && cache->max_bytes) s = evict(cache, key, &evicted);
        if (s == RV_OK) s = run(cache, ST_COMMIT);
        if (s != RV_OK) rollback(cache);
    }
    free(encoded);
    if (s != RV_OK) return s;
    cache->counters.puts++;
    cache->counters.evictions += evicted;
    return RV_OK;
}

rv_status rv_cache_stats(rv_cache *cache, rv_cache_statistics *stats)
{
    if (!cache || !stats) return RV_EINVAL;
    *stats = cache->counters;
    stats->rows = 0;
    stats->bytes = 0;
    uint64_t rows = 0, bytes = 0;
    rv_status s = totals(cache, &rows, &bytes);
    if (s != RV_OK) return s;
    stats->rows = rows;
    stats->bytes = bytes;
    return RV_OK;
}
