/*
 * test_cache.c — the Green's-function table cache (core/cache/rv_cache.h).
 *
 * SHA-256 against the FIPS 180-2 test vectors (appendix B: "abc", the
 * 448-bit message, and the million a's) and the empty string; the canonical
 * key encoding byte for byte (so a key cannot silently change between
 * machines or releases) and its rules (-0.0 = 0.0, order matters, NaN refused,
 * the core version included); then the SQLite store: bit-exact round trips,
 * misses, replacement, the exact LRU eviction order, statistics, persistence,
 * schema rebuilds, refusal of garbage and foreign files, a read-only file,
 * two threads and two processes hammering one file, and a second level
 * behind the file (an in-memory stand-in for the shared PostgreSQL level).
 *
 * Every test works in its own mkdtemp directory under /tmp and removes it.
 */
#include "cache/rv_cache.h"
#include "rv_test.h"

#include <sqlite3.h>

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <pthread.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

/* ---- helpers ------------------------------------------------------------------ */

typedef struct {
    char dir[64];
    char path[96]; /* dir/cache.db */
} scratch;

static int scratch_make(rv_test *t, scratch *s)
{
    snprintf(s->dir, sizeof s->dir, "/tmp/rv_cache_test_XXXXXX");
    if (!mkdtemp(s->dir)) {
        rv_test_fail(t, __FILE__, __LINE__, "mkdtemp: %s", strerror(errno));
        return 0;
    }
    snprintf(s->path, sizeof s->path, "%s/cache.db", s->dir);
    return 1;
}

/* Removes every file in the directory (the db, its -wal and -shm) and it. */
static void scratch_remove(scratch *s)
{
    chmod(s->dir, 0700);
    DIR *d = opendir(s->dir);
    if (d) {
        struct dirent *e;
        char p[512];
        while ((e = readdir(d))) {
            if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
            snprintf(p, sizeof p, "%s/%s", s->dir, e->d_name);
            unlink(p);
        }
        closedir(d);
    }
    rmdir(s->dir);
}

static void hex_of(const unsigned char *digest, char *out)
{
    for (int i = 0; i < RV_CACHE_SHA256_SIZE; i++)
        snprintf(out + 2 * i, 3, "%02x", digest[i]);
}

static void sha256_hex(const void *data, size_t n, char out[65])
{
    rv_cache_sha256 s;
    unsigned char digest[RV_CACHE_SHA256_SIZE];
    rv_cache_sha256_init(&s);
    rv_cache_sha256_add(&s, data, n);
    rv_cache_sha256_finish(&s, digest);
    hex_of(digest, out);
}

#define CHECK_STR(t, what, actual, expected)                                                       \
    ((t)->checks++, strcmp((actual), (expected)) == 0                                              \
                        ? 1                                                                        \
                        : (rv_test_fail((t), __FILE__, __LINE__, "%s: got %s, want %s", (what),    \
                                        (actual), (expected)),                                     \
                           0))

#define CHECK_U64(t, what, actual, expected)                                                       \
    ((t)->checks++,                                                                                \
     (uint64_t)(actual) == (uint64_t)(expected)                                                    \
         ? 1                                                                                       \
         : (rv_test_fail((t), __FILE__, __LINE__, "%s: got %llu, want %llu", (what),               \
                         (unsigned long long)(actual), (unsigned long long)(expected)),            \
            0))

/* A key for a small integer label, via the real hasher. */
static void key_of(int label, char key[RV_CACHE_KEY_LEN + 1])
{
    rv_cache_key k;
    rv_cache_key_init(&k);
    rv_cache_key_add_string(&k, "test");
    rv_cache_key_add_u64(&k, (uint64_t)label);
    rv_cache_key_finish(&k, key);
}

/* n doubles depending on seed, so a wrong table is recognised. */
static double *array_of(int seed, size_t n)
{
    double *a = malloc(n * sizeof *a);
    if (!a) return NULL;
    for (size_t i = 0; i < n; i++)
        a[i] = seed * 1000.0 + (double)i + 0.25;
    return a;
}

static int same_array(const double *a, const double *b, size_t n)
{
    return a && b && memcmp(a, b, n * sizeof *a) == 0;
}

/* 1 if key is in the cache with the contents array_of(seed, n) (a get: marks it used). */
static int holds(rv_cache *c, int label, int seed, size_t n)
{
    char key[RV_CACHE_KEY_LEN + 1];
    key_of(label, key);
    double *data = NULL, *want = array_of(seed, n);
    size_t got_n = 0;
    int ok =
        rv_cache_get(c, key, &data, &got_n) == RV_OK && got_n == n && same_array(data, want, n);
    free(data);
    free(want);
    return ok;
}

static rv_status put_label(rv_cache *c, int label, int seed, size_t n)
{
    char key[RV_CACHE_KEY_LEN + 1];
    key_of(label, key);
    double *a = array_of(seed, n);
    if (!a) return RV_ENOMEM;
    rv_status s = rv_cache_put(c, key, "test", a, n);
    free(a);
    return s;
}

static int exec_sql(const char *path, const char *sql)
{
    sqlite3 *db = NULL;
    int rc = sqlite3_open(path, &db);
    if (rc == SQLITE_OK) rc = sqlite3_exec(db, sql, NULL, NULL, NULL);
    sqlite3_close(db);
    return rc;
}

/* The journal mode recorded in the file ("wal", "delete", ...; "" if unreadable). */
static void journal_mode_of(const char *path, char *mode, size_t size)
{
    sqlite3 *db = NULL;
    mode[0] = '\0';
    if (sqlite3_open(path, &db) == SQLITE_OK) {
        sqlite3_stmt *q = NULL;
        if (sqlite3_prepare_v2(db, "PRAGMA journal_mode", -1, &q, NULL) == SQLITE_OK &&
            sqlite3_step(q) == SQLITE_ROW)
            snprintf(mode, size, "%s", (const char *)sqlite3_column_text(q, 0));
        sqlite3_finalize(q);
    }
    sqlite3_close(db);
}

static int write_file(const char *path, const void *data, size_t n, off_t at)
{
    int fd = open(path, O_WRONLY | O_CREAT, 0644);
    if (fd < 0) return -1;
    ssize_t w = pwrite(fd, data, n, at);
    close(fd);
    return w == (ssize_t)n ? 0 : -1;
}

/* ---- SHA-256 and keys ----------------------------------------------------------- */

static void t_sha256_vectors(rv_test *t)
{
    char hex[65];
    sha256_hex("", 0, hex);
    CHECK_STR(t, "SHA-256(\"\")", hex,
              "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
    sha256_hex("abc", 3, hex);
    CHECK_STR(t, "SHA-256(\"abc\") (FIPS 180-2 B.1)", hex,
              "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    const char *m448 = "abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq";
    sha256_hex(m448, strlen(m448), hex);
    CHECK_STR(t, "SHA-256(448-bit message) (FIPS 180-2 B.2)", hex,
              "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
    const char *m896 = "abcdefghbcdefghicdefghijdefghijkefghijklfghijklmghijklmnhijklmno"
                       "ijklmnopjklmnopqklmnopqrlmnopqrsmnopqrstnopqrstu";
    sha256_hex(m896, strlen(m896), hex);
    CHECK_STR(t, "SHA-256(896-bit message)", hex,
              "cf5b16a778af8380036ce59e7b0492370b249b11e8f07a51afac45037afee9d1");

    /* One million 'a' (FIPS 180-2 B.3), fed in uneven pieces to exercise the
     * block buffer across every offset. */
    static char million[1000000];
    memset(million, 'a', sizeof million);
    rv_cache_sha256 s;
    unsigned char digest[RV_CACHE_SHA256_SIZE];
    rv_cache_sha256_init(&s);
    for (size_t at = 0, step = 1; at < sizeof million; at += step, step = step % 131 + 1)
        rv_cache_sha256_add(&s, million + at,
                            at + step <= sizeof million ? step : sizeof million - at);
    rv_cache_sha256_finish(&s, digest);
    hex_of(digest, hex);
    CHECK_STR(t, "SHA-256(10^6 x 'a') (FIPS 180-2 B.3), uneven pieces", hex,
              "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");

    /* Messages of 55, 56, 63, 64 bytes: the padding boundaries, one-shot vs bytewise. */
    for (size_t len = 54; len <= 65; len++) {
        char oneshot[65], bytewise[65];
        sha256_hex(million, len, oneshot);
        rv_cache_sha256_init(&s);
        for (size_t i = 0; i < len; i++)
            rv_cache_sha256_add(&s, million + i, 1);
        rv_cache_sha256_finish(&s, digest);
        hex_of(digest, bytewise);
        CHECK_STR(t, "bytewise = one-shot", bytewise, oneshot);
    }
    sha256_hex(million, 56, hex);
    CHECK_STR(t, "SHA-256(56 x 'a')", hex,
              "b35439a4ac6f0948b6d6f9e3c6af0f5f590ce20f1bde7090ef7970686ec6738a");
}

/* The exact bytes of the encoding, so keys stay the same on every machine. */
static void t_key_encoding(rv_test *t)
{
    unsigned char want[256];
    size_t w = 0;
    size_t vlen = strlen(RV_CORE_VERSION);
    /* init: the string RV_CORE_VERSION */
    want[w++] = 's';
    for (int i = 0; i < 8; i++)
        want[w++] = (unsigned char)((uint64_t)vlen >> (8 * i));
    memcpy(want + w, RV_CORE_VERSION, vlen);
    w += vlen;
    char hex[65], key[RV_CACHE_KEY_LEN + 1];
    rv_cache_key k;

    sha256_hex(want, w, hex);
    rv_cache_key_init(&k);
    CHECK_OK(t, rv_cache_key_finish(&k, key));
    CHECK_STR(t, "key of nothing = SHA-256('s' len RV_CORE_VERSION)", key, hex);

    /* 1.5 = 0x3FF8000000000000, little-endian; u64 7; string "H"; array {-0.0, 2} */
    const unsigned char d15[] = {'d', 0, 0, 0, 0, 0, 0, 0xf8, 0x3f};
    const unsigned char u7[] = {'u', 7, 0, 0, 0, 0, 0, 0, 0};
    const unsigned char sH[] = {'s', 1, 0, 0, 0, 0, 0, 0, 0, 'H'};
    /* clang-format off */
    const unsigned char arr[] = {'D', 2, 0, 0, 0, 0, 0, 0, 0, /* count 2 */
                                 0, 0, 0, 0, 0, 0, 0, 0,      /* +0.0 (from -0.0) */
                                 0, 0, 0, 0, 0, 0, 0, 0x40};  /* 2.0 */
    /* clang-format on */
    memcpy(want + w, d15, sizeof d15);
    w += sizeof d15;
    memcpy(want + w, u7, sizeof u7);
    w += sizeof u7;
    memcpy(want + w, sH, sizeof sH);
    w += sizeof sH;
    memcpy(want + w, arr, sizeof arr);
    w += sizeof arr;
    sha256_hex(want, w, hex);

    const double a[2] = {-0.0, 2.0};
    rv_cache_key_init(&k);
    CHECK_OK(t, rv_cache_key_add_double(&k, 1.5));
    CHECK_OK(t, rv_cache_key_add_u64(&k, 7));
    CHECK_OK(t, rv_cache_key_add_string(&k, "H"));
    CHECK_OK(t, rv_cache_key_add_doubles(&k, a, 2));
    CHECK_OK(t, rv_cache_key_finish(&k, key));
    CHECK_STR(t, "key = SHA-256 of the documented byte layout", key, hex);
    CHECK(t, strlen(key) == RV_CACHE_KEY_LEN);
    CHECK(t, strspn(key, "0123456789abcdef") == RV_CACHE_KEY_LEN);
}

static void key_doubles(const double *x, size_t n, char key[RV_CACHE_KEY_LEN + 1])
{
    rv_cache_key k;
    rv_cache_key_init(&k);
    for (size_t i = 0; i < n; i++)
        rv_cache_key_add_double(&k, x[i]);
    rv_cache_key_finish(&k, key);
}

static void t_key_rules(rv_test *t)
{
    char k1[RV_CACHE_KEY_LEN + 1], k2[RV_CACHE_KEY_LEN + 1];
    rv_cache_key k;

    const double pz[2] = {0.0, 1.0}, nz[2] = {-0.0, 1.0};
    key_doubles(pz, 2, k1);
    key_doubles(nz, 2, k2);
    CHECK_STR(t, "-0.0 hashes as 0.0", k2, k1);

    const double ab[2] = {1.0, 2.0}, ba[2] = {2.0, 1.0};
    key_doubles(ab, 2, k1);
    key_doubles(ba, 2, k2);
    CHECK(t, strcmp(k1, k2) != 0); /* order matters */

    const double close[2] = {1.0, 2.0000000000000004}; /* one ulp off */
    key_doubles(close, 2, k2);
    CHECK(t, strcmp(k1, k2) != 0);

    /* an array is one item, not n doubles */
    rv_cache_key_init(&k);
    rv_cache_key_add_doubles(&k, ab, 2);
    rv_cache_key_finish(&k, k2);
    CHECK(t, strcmp(k1, k2) != 0);

    /* a double and a u64 with the same bits differ */
    uint64_t bits;
    double one = 1.0;
    memcpy(&bits, &one, sizeof bits);
    key_doubles(&one, 1, k1);
    rv_cache_key_init(&k);
    rv_cache_key_add_u64(&k, bits);
    rv_cache_key_finish(&k, k2);
    CHECK(t, strcmp(k1, k2) != 0);

    /* strings carry their length: "ab"+"c" is not "a"+"bc" */
    rv_cache_key_init(&k);
    rv_cache_key_add_string(&k, "ab");
    rv_cache_key_add_string(&k, "c");
    rv_cache_key_finish(&k, k1);
    rv_cache_key_init(&k);
    rv_cache_key_add_string(&k, "a");
    rv_cache_key_add_string(&k, "bc");
    rv_cache_key_finish(&k, k2);
    CHECK(t, strcmp(k1, k2) != 0);

    /* equal inputs, equal keys */
    key_doubles(ab, 2, k1);
    key_doubles(ab, 2, k2);
    CHECK_STR(t, "same inputs, same key", k2, k1);

    /* the core version is in: a hasher without it gives another key */
    rv_cache_key_init(&k);
    rv_cache_key_finish(&k, k1);
    sha256_hex("", 0, k2);
    CHECK(t, strcmp(k1, k2) != 0);
    rv_cache_key_init(&k);
    rv_cache_key_add_string(&k, "x");
    rv_cache_key_finish(&k, k1);
    rv_cache_key_init(&k);
    rv_cache_key_add_string(&k, "0.0.0-other-version"); /* as if init had hashed another one */
    rv_cache_key_finish(&k, k2);
    CHECK(t, strcmp(k1, k2) != 0);

    /* NaN is refused and the refusal is sticky */
    rv_cache_key_init(&k);
    CHECK(t, rv_cache_key_add_double(&k, NAN) == RV_EINVAL);
    CHECK_OK(t, rv_cache_key_add_double(&k, 1.0));
    CHECK(t, rv_cache_key_finish(&k, k1) == RV_EINVAL);
    CHECK(t, k1[0] == '\0');
    const double withnan[3] = {1.0, NAN, 2.0};
    rv_cache_key_init(&k);
    CHECK(t, rv_cache_key_add_doubles(&k, withnan, 3) == RV_EINVAL);
    CHECK(t, rv_cache_key_finish(&k, k1) == RV_EINVAL);
    rv_cache_key_init(&k);
    CHECK(t, rv_cache_key_add_string(&k, NULL) == RV_EINVAL);
    CHECK(t, rv_cache_key_finish(&k, k1) == RV_EINVAL);
    rv_cache_key_init(&k);
    CHECK(t, rv_cache_key_add_doubles(&k, NULL, 1) == RV_EINVAL);
    rv_cache_key_init(&k);
    CHECK_OK(t, rv_cache_key_add_doubles(&k, NULL, 0));
    /* infinities are ordinary values */
    rv_cache_key_init(&k);
    CHECK_OK(t, rv_cache_key_add_double(&k, INFINITY));
    CHECK_OK(t, rv_cache_key_finish(&k, k1));
}

/* ---- the store --------------------------------------------------------------------- */

static void t_round_trip(rv_test *t)
{
    scratch s;
    if (!scratch_make(t, &s)) return;
    rv_cache *c = NULL;
    CHECK_OK(t, rv_cache_open(s.path, 0, &c));
    CHECK(t, c != NULL);
    CHECK(t, !rv_cache_read_only(c));
    if (!c) {
        scratch_remove(&s);
        return;
    }
    /* awkward values: signed zero, subnormal, extremes, infinities, a NaN payload */
    enum { N = 1003 };
    double *a = malloc(N * sizeof *a);
    for (int i = 0; i < N; i++)
        a[i] = sin(0.37 * i) * pow(10.0, (i % 41) - 20);
    uint64_t payload = 0x7ff8dead0000beefULL;
    a[0] = -0.0;
    a[1] = 4.9406564584124654e-324;
    a[2] = 1.7976931348623157e308;
    a[3] = -INFINITY;
    a[4] = INFINITY;
    memcpy(&a[5], &payload, sizeof payload);
    char key[RV_CACHE_KEY_LEN + 1];
    key_of(1, key);
    CHECK_OK(t, rv_cache_put(c, key, "H", a, N));
    double *b = NULL;
    size_t n = 0;
    CHECK_OK(t, rv_cache_get(c, key, &b, &n));
    CHECK_U64(t, "n", n, N);
    CHECK(t, b && memcmp(a, b, N * sizeof *a) == 0); /* bit-exact, -0.0 and NaN payload too */
    free(b);

    /* a complex array is 2n doubles */
    rv_complex z[3] = {1 + 2 * I, -3.5 - 0.25 * I, 1e-300 + 1e300 * I};
    key_of(2, key);
    CHECK_OK(t, rv_cache_put(c, key, "G", (const double *)z, 6));
    CHECK_OK(t, rv_cache_get(c, key, &b, &n));
    CHECK_U64(t, "n (complex)", n, 6);
    CHECK(t, b && memcmp(z, b, sizeof z) == 0);
    free(b);
    free(a);
    rv_cache_close(c);
    scratch_remove(&s);
}

static void t_miss_and_replace(rv_test *t)
{
    scratch s;
    if (!scratch_make(t, &s)) return;
    rv_cache *c = NULL;
    CHECK_OK(t, rv_cache_open(s.path, 0, &c));
    if (!c) {
        scratch_remove(&s);
        return;
    }
    char key[RV_CACHE_KEY_LEN + 1];
    key_of(7, key);
    double *data = (double *)&s; /* must be overwritten with NULL */
    size_t n = 99;
    CHECK_OK(t, rv_cache_get(c, key, &data, &n));
    CHECK(t, data == NULL);
    CHECK_U64(t, "n of a miss", n, 0);

    CHECK_OK(t, put_label(c, 7, 1, 10));
    CHECK(t, holds(c, 7, 1, 10));
    CHECK_OK(t, put_label(c, 7, 2, 25)); /* replace, another size */
    CHECK(t, holds(c, 7, 2, 25));
    rv_cache_statistics st;
    CHECK_OK(t, rv_cache_stats(c, &st));
    CHECK_U64(t, "rows after replace", st.rows, 1);
    CHECK_U64(t, "bytes after replace", st.bytes, 25 * 8);
    CHECK_U64(t, "hits", st.hits, 2);
    CHECK_U64(t, "misses", st.misses, 1);
    CHECK_U64(t, "puts", st.puts, 2);
    CHECK_U64(t, "evictions", st.evictions, 0);
    rv_cache_close(c);
    scratch_remove(&s);
}

static void t_lru_eviction(rv_test *t)
{
    scratch s;
    if (!scratch_make(t, &s)) return;
    enum { N = 100 }; /* 800 bytes a table */
    rv_cache *c = NULL;
    CHECK_OK(t, rv_cache_open(s.path, 3 * N * 8, &c)); /* room for three */
    if (!c) {
        scratch_remove(&s);
        return;
    }
    rv_cache_statistics st;
    CHECK_OK(t, put_label(c, 1, 1, N));
    CHECK_OK(t, put_label(c, 2, 2, N));
    CHECK_OK(t, put_label(c, 3, 3, N));
    CHECK_OK(t, rv_cache_stats(c, &st));
    CHECK_U64(t, "evictions with three in", st.evictions, 0);
    CHECK(t, holds(c, 1, 1, N));        /* 1 is now the most recent: order 2, 3, 1 */
    CHECK_OK(t, put_label(c, 4, 4, N)); /* evicts 2 */
    CHECK_OK(t, rv_cache_stats(c, &st));
    CHECK_U64(t, "evictions after the fourth", st.evictions, 1);
    CHECK_U64(t, "rows", st.rows, 3);
    CHECK_U64(t, "bytes", st.bytes, 3 * N * 8);
    CHECK(t, !holds(c, 2, 2, N));       /* a miss marks nothing */
    CHECK(t, holds(c, 1, 1, N));        /* order 3, 4, 1 */
    CHECK_OK(t, put_label(c, 5, 5, N)); /* evicts 3 */
    CHECK(t, !holds(c, 3, 3, N));
    CHECK(t, holds(c, 4, 4, N));
    CHECK(t, holds(c, 1, 1, N));
    CHECK(t, holds(c, 5, 5, N)); /* order 4, 1, 5 */

    /* a table twice the size evicts the two least recent */
    CHECK_OK(t, put_label(c, 6, 6, 2 * N));
    CHECK(t, !holds(c, 4, 4, N));
    CHECK(t, !holds(c, 1, 1, N));
    CHECK(t, holds(c, 5, 5, N));
    CHECK(t, holds(c, 6, 6, 2 * N));

    /* too big for the bound: refused, nothing evicted */
    CHECK(t, put_label(c, 7, 7, 3 * N + 1) == RV_ERANGE);
    CHECK(t, holds(c, 5, 5, N));
    CHECK_OK(t, rv_cache_stats(c, &st));
    CHECK_U64(t, "evictions", st.evictions, 4);
    CHECK_U64(t, "puts", st.puts, 6);
    CHECK_U64(t, "rows", st.rows, 2);
    CHECK_U64(t, "bytes", st.bytes, 3 * N * 8);
    CHECK_U64(t, "misses", st.misses, 4);
    CHECK_U64(t, "hits", st.hits, 8);

    /* exactly full is not over the bound: the replace of 5 by the same size keeps 6 */
    CHECK_OK(t, put_label(c, 5, 8, N));
    CHECK(t, holds(c, 6, 6, 2 * N));
    CHECK(t, holds(c, 5, 8, N));
    rv_cache_close(c);
    scratch_remove(&s);
}

static void t_persistence(rv_test *t)
{
    scratch s;
    if (!scratch_make(t, &s)) return;
    rv_cache *c = NULL;
    CHECK_OK(t, rv_cache_open(s.path, 0, &c));
    if (!c) {
        scratch_remove(&s);
        return;
    }
    CHECK_OK(t, put_label(c, 1, 11, 500));
    CHECK_OK(t, put_label(c, 2, 12, 300));
    rv_cache_close(c);

    c = NULL;
    CHECK_OK(t, rv_cache_open(s.path, 0, &c));
    if (!c) {
        scratch_remove(&s);
        return;
    }
    CHECK(t, holds(c, 1, 11, 500));
    CHECK(t, holds(c, 2, 12, 300));
    rv_cache_statistics st;
    CHECK_OK(t, rv_cache_stats(c, &st));
    CHECK_U64(t, "rows after reopen", st.rows, 2);
    CHECK_U64(t, "bytes after reopen", st.bytes, 800 * 8);
    CHECK_U64(t, "puts of the new handle", st.puts, 0);
    CHECK_U64(t, "hits of the new handle", st.hits, 2);
    rv_cache_close(c);

    /* WAL mode is in the file */
    char mode[16];
    journal_mode_of(s.path, mode, sizeof mode);
    CHECK_STR(t, "journal mode", mode, "wal");
    scratch_remove(&s);
}

static void t_schema_rebuild(rv_test *t)
{
    scratch s;
    if (!scratch_make(t, &s)) return;
    rv_cache *c = NULL;
    CHECK_OK(t, rv_cache_open(s.path, 0, &c));
    if (!c) {
        scratch_remove(&s);
        return;
    }
    CHECK_OK(t, put_label(c, 1, 1, 10));
    rv_cache_close(c);
    /* as if written by another schema version, with a table of its own */
    CHECK(t, exec_sql(s.path, "UPDATE cache_meta SET value = '0' WHERE name = 'schema_version';"
                              "CREATE TABLE old_stuff (x);") == SQLITE_OK);
    c = NULL;
    CHECK_OK(t, rv_cache_open(s.path, 0, &c));
    if (!c) {
        scratch_remove(&s);
        return;
    }
    rv_cache_statistics st;
    CHECK_OK(t, rv_cache_stats(c, &st));
    CHECK_U64(t, "rows after a rebuild", st.rows, 0);
    CHECK(t, !holds(c, 1, 1, 10));
    CHECK_OK(t, put_label(c, 1, 1, 10));
    CHECK(t, holds(c, 1, 1, 10));
    rv_cache_close(c);
    CHECK(t, exec_sql(s.path, "SELECT * FROM old_stuff") != SQLITE_OK); /* dropped */
    scratch_remove(&s);
}

/* Another application's database at the path is refused and left alone. */
static void t_foreign_database(rv_test *t)
{
    scratch s;
    if (!scratch_make(t, &s)) return;
    CHECK(t, exec_sql(s.path, "CREATE TABLE jobs (id INTEGER PRIMARY KEY, body TEXT);"
                              "INSERT INTO jobs (body) VALUES ('precious');") == SQLITE_OK);
    rv_cache *c = (rv_cache *)&s;
    CHECK(t, rv_cache_open(s.path, 0, &c) == RV_EIO);
    CHECK(t, c == NULL);
    CHECK(t, exec_sql(s.path, "SELECT body FROM jobs") == SQLITE_OK);
    /* a cache_meta of another format is not ours either */
    CHECK(t, exec_sql(s.path, "CREATE TABLE cache_meta (name TEXT PRIMARY KEY, value TEXT);"
                              "INSERT INTO cache_meta VALUES ('format', 'other');") == SQLITE_OK);
    CHECK(t, rv_cache_open(s.path, 0, &c) == RV_EIO);
    CHECK(t, exec_sql(s.path, "SELECT body FROM jobs") == SQLITE_OK);
    /* not even its journal mode was changed */
    char mode[16];
    journal_mode_of(s.path, mode, sizeof mode);
    CHECK_STR(t, "journal mode of the refused file", mode, "delete");
    scratch_remove(&s);
}

static void t_bad_files(rv_test *t)
{
    scratch s;
    if (!scratch_make(t, &s)) return;
    rv_cache *c = (rv_cache *)&s;

    /* garbage */
    unsigned char junk[8192];
    uint32_t x = 12345;
    for (size_t i = 0; i < sizeof junk; i++) {
        x = x * 1664525u + 1013904223u;
        junk[i] = (unsigned char)(x >> 24);
    }
    CHECK(t, write_file(s.path, junk, sizeof junk, 0) == 0);
    CHECK(t, rv_cache_open(s.path, 0, &c) == RV_EIO);
    CHECK(t, c == NULL);
    unlink(s.path);

    /* text */
    const char *text = "this is not a database\n";
    CHECK(t, write_file(s.path, text, strlen(text), 0) == 0);
    CHECK(t, rv_cache_open(s.path, 0, &c) == RV_EIO);
    unlink(s.path);

    /* an empty file is an empty database: a new cache */
    CHECK(t, write_file(s.path, "", 0, 0) == 0);
    CHECK_OK(t, rv_cache_open(s.path, 0, &c));
    rv_cache_close(c);
    c = NULL;

    /* a good cache with a smashed header */
    CHECK_OK(t, rv_cache_open(s.path, 0, &c));
    if (c) CHECK_OK(t, put_label(c, 1, 1, 2000));
    rv_cache_close(c);
    CHECK(t, write_file(s.path, junk, 100, 0) == 0);
    CHECK(t, rv_cache_open(s.path, 0, &c) == RV_EIO);
    unlink(s.path);

    /* a good cache with every page but the first smashed: whatever SQLite
     * notices, the answer is an error or a miss — not a crash, not bad data */
    c = NULL;
    CHECK_OK(t, rv_cache_open(s.path, 0, &c));
    if (c) CHECK_OK(t, put_label(c, 1, 1, 2000));
    rv_cache_close(c);
    struct stat sb;
    CHECK(t, stat(s.path, &sb) == 0 && sb.st_size > 4096);
    for (off_t at = 4096; at < sb.st_size; at += (off_t)sizeof junk)
        write_file(s.path, junk, sizeof junk, at);
    c = NULL;
    rv_status st = rv_cache_open(s.path, 0, &c);
    CHECK(t, st == RV_OK || st == RV_EIO);
    if (c) {
        char key[RV_CACHE_KEY_LEN + 1];
        double *data = NULL;
        size_t n = 0;
        key_of(1, key);
        st = rv_cache_get(c, key, &data, &n);
        CHECK(t, st == RV_EIO || (st == RV_OK && data == NULL));
        CHECK(t, data == NULL);
        CHECK(t, st == RV_OK || rv_cache_error(c)[0] != '\0');
        free(data);
        st = put_label(c, 2, 2, 10);
        CHECK(t, st == RV_OK || st == RV_EIO);
        rv_cache_close(c);
    }
    unlink(s.path);

    /* a directory, and a missing directory */
    c = (rv_cache *)&s;
    CHECK(t, rv_cache_open(s.dir, 0, &c) == RV_EIO);
    CHECK(t, c == NULL);
    char missing[160];
    snprintf(missing, sizeof missing, "%s/no/such/dir/cache.db", s.dir);
    CHECK(t, rv_cache_open(missing, 0, &c) == RV_EIO);
    scratch_remove(&s);
}

/* In a child process that has dropped root (root ignores permissions) to
 * nobody: opens path and checks what a reader can do. want_open 0: the open
 * must fail with RV_EIO. Returns the child's step code, 0 when all went well. */
static int reader_child(const char *path, int want_open)
{
    fflush(stdout);
    fflush(stderr);
    pid_t pid = fork();
    if (pid < 0) return 99;
    if (pid == 0) {
        if (geteuid() == 0 && (setgid(65534) != 0 || setuid(65534) != 0)) _exit(10);
        rv_cache *r = NULL;
        rv_status s = rv_cache_open(path, 0, &r);
        if (!want_open) exit(s == RV_EIO && r == NULL ? 0 : 11);
        if (s != RV_OK) exit(12);
        int code = 0;
        if (!rv_cache_read_only(r))
            code = 13;
        else if (!holds(r, 1, 1, 100))
            code = 14;
        else if (put_label(r, 2, 2, 100) != RV_EIO)
            code = 15;
        else if (rv_cache_error(r)[0] == '\0')
            code = 16;
        else if (!holds(r, 1, 1, 100))
            code = 17;
        rv_cache_close(r);
        exit(code);
    }
    int status = -1;
    if (waitpid(pid, &status, 0) != pid) return 98;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 100 + WTERMSIG(status);
}

static void check_reader(rv_test *t, int line, const char *what, int code)
{
    t->checks++;
    if (code != 0)
        rv_test_fail(t, __FILE__, line,
                     "%s: reader step %d failed (10 setuid, 11 open should fail, 12 open, "
                     "13 read-only flag, 14 get, 15 put refused, 16 error text, 17 get after put)",
                     what, code);
}

/* Files and directories this process may not write: gets work where SQLite
 * can read at all, puts fail with RV_EIO, and nothing crashes. */
static void t_read_only(rv_test *t)
{
    scratch s;
    if (!scratch_make(t, &s)) return;
    rv_cache *c = NULL;
    CHECK_OK(t, rv_cache_open(s.path, 0, &c));
    if (c) CHECK_OK(t, put_label(c, 1, 1, 100));
    rv_cache_close(c);

    /* a read-only file in a directory the reader may write (it makes -wal, -shm) */
    CHECK(t, chmod(s.path, 0444) == 0);
    CHECK(t, chmod(s.dir, 0777) == 0);
    check_reader(t, __LINE__, "read-only file", reader_child(s.path, 1));

    /* a read-only directory while a writer has the file open (its -shm exists) */
    CHECK(t, chmod(s.dir, 0555) == 0);
    c = NULL;
    CHECK_OK(t, rv_cache_open(s.path, 0, &c));
    check_reader(t, __LINE__, "read-only directory, writer open", reader_child(s.path, 1));
    rv_cache_close(c);

    /* the same with no writer: SQLite cannot read a WAL file there (off a
     * read-only mount): a clean RV_EIO */
    check_reader(t, __LINE__, "read-only directory, no writer", reader_child(s.path, 0));
    scratch_remove(&s);
}

/* ---- threads and processes ---------------------------------------------------------- */

enum { WORKER_ROUNDS = 60, WORKER_N = 2000, WORKER_TABLES = 40 };

typedef struct {
    const char *path;
    int id;
    int failures;
    char error[160];
    pthread_barrier_t *barrier;
} worker;

static void worker_fail(worker *w, const char *what, rv_status s, rv_cache *c)
{
    if (!w->failures)
        snprintf(w->error, sizeof w->error, "worker %d: %s: %s (%s)", w->id, what, rv_strerror(s),
                 c ? rv_cache_error(c) : "");
    w->failures++;
}

/* Opens its own handle, then puts its own tables and reads its own and the
 * other's; with a bound of WORKER_TABLES tables the puts also evict. */
static void *worker_run(void *arg)
{
    worker *w = arg;
    rv_cache *c = NULL;
    if (w->barrier) pthread_barrier_wait(w->barrier); /* open at the same moment too */
    rv_status s = rv_cache_open(w->path, (size_t)WORKER_TABLES * WORKER_N * 8, &c);
    if (s != RV_OK) {
        worker_fail(w, "open", s, NULL);
        return NULL;
    }
    for (int i = 0; i < WORKER_ROUNDS; i++) {
        int mine = 1000 * w->id + i, theirs = 1000 * (1 - w->id) + i;
        s = put_label(c, mine, mine, WORKER_N);
        if (s != RV_OK) worker_fail(w, "put", s, c);
        char key[RV_CACHE_KEY_LEN + 1];
        int labels[2] = {mine, theirs};
        for (int j = 0; j < 2; j++) {
            double *data = NULL, *want = array_of(labels[j], WORKER_N);
            size_t n = 0;
            key_of(labels[j], key);
            s = rv_cache_get(c, key, &data, &n);
            if (s != RV_OK) worker_fail(w, "get", s, c);
            /* the other may have evicted ours: a miss is fine, a wrong table is not */
            if (data && (n != WORKER_N || !same_array(data, want, WORKER_N)))
                worker_fail(w, "get returned another table", RV_OK, c);
            free(data);
            free(want);
        }
    }
    rv_cache_statistics st;
    s = rv_cache_stats(c, &st);
    if (s != RV_OK) worker_fail(w, "stats", s, c);
    if (st.puts != WORKER_ROUNDS) worker_fail(w, "puts counted", RV_OK, c);
    if (st.bytes > (uint64_t)WORKER_TABLES * WORKER_N * 8)
        worker_fail(w, "over the bound", RV_OK, c);
    rv_cache_close(c);
    return NULL;
}

/* Every table left must be one a worker put, with its own contents; the
 * bound must hold exactly. */
static void check_after_workers(rv_test *t, const char *path)
{
    rv_cache *c = NULL;
    CHECK_OK(t, rv_cache_open(path, 0, &c));
    if (!c) return;
    rv_cache_statistics st = {0};
    CHECK_OK(t, rv_cache_stats(c, &st));
    CHECK_U64(t, "rows after both workers (the bound)", st.rows, WORKER_TABLES);
    CHECK_U64(t, "bytes after both workers", st.bytes, (uint64_t)WORKER_TABLES * WORKER_N * 8);
    int present = 0, wrong = 0;
    for (int id = 0; id < 2; id++)
        for (int i = 0; i < WORKER_ROUNDS; i++) {
            char key[RV_CACHE_KEY_LEN + 1];
            double *data = NULL, *want = array_of(1000 * id + i, WORKER_N);
            size_t n = 0;
            key_of(1000 * id + i, key);
            CHECK_OK(t, rv_cache_get(c, key, &data, &n));
            if (data) {
                present++;
                wrong += n != WORKER_N || !same_array(data, want, WORKER_N);
            }
            free(data);
            free(want);
        }
    CHECK_U64(t, "tables found", present, WORKER_TABLES);
    CHECK_U64(t, "tables with wrong contents", wrong, 0);
    rv_cache_close(c);
}

static void t_two_threads(rv_test *t)
{
    scratch s;
    if (!scratch_make(t, &s)) return;
    pthread_barrier_t barrier;
    pthread_barrier_init(&barrier, NULL, 2);
    worker w[2] = {{s.path, 0, 0, "", &barrier}, {s.path, 1, 0, "", &barrier}};
    pthread_t th[2];
    int started[2];
    for (int i = 0; i < 2; i++)
        started[i] = pthread_create(&th[i], NULL, worker_run, &w[i]) == 0;
    CHECK(t, started[0] && started[1]);
    for (int i = 0; i < 2; i++)
        if (started[i]) pthread_join(th[i], NULL);
    pthread_barrier_destroy(&barrier);
    for (int i = 0; i < 2; i++) {
        t->checks++;
        if (w[i].failures)
            rv_test_fail(t, __FILE__, __LINE__, "%d failures, first: %s", w[i].failures,
                         w[i].error);
    }
    check_after_workers(t, s.path);
    scratch_remove(&s);
}

/* The same across two processes (the CLI and the daemon on one var/cache.db). */
static void t_two_processes(rv_test *t)
{
    scratch s;
    if (!scratch_make(t, &s)) return;
    fflush(stdout);
    fflush(stderr);
    pid_t pid = fork();
    if (pid == 0) {
        worker w = {s.path, 1, 0, "", NULL};
        worker_run(&w);
        if (w.failures) fprintf(stderr, "child: %d failures, first: %s\n", w.failures, w.error);
        exit(w.failures ? 1 : 0);
    }
    CHECK(t, pid > 0);
    worker w = {s.path, 0, 0, "", NULL};
    worker_run(&w);
    int status = -1;
    if (pid > 0) waitpid(pid, &status, 0);
    CHECK(t, WIFEXITED(status) && WEXITSTATUS(status) == 0);
    t->checks++;
    if (w.failures)
        rv_test_fail(t, __FILE__, __LINE__, "%d failures, first: %s", w.failures, w.error);
    check_after_workers(t, s.path);
    scratch_remove(&s);
}

/* ---- arguments ------------------------------------------------------------------------- */

static void t_arguments(rv_test *t)
{
    scratch s;
    if (!scratch_make(t, &s)) return;
    rv_cache *c = NULL;
    CHECK(t, rv_cache_open(NULL, 0, &c) == RV_EINVAL);
    CHECK(t, rv_cache_open("", 0, &c) == RV_EINVAL);
    CHECK(t, rv_cache_open(s.path, 0, NULL) == RV_EINVAL);
    rv_cache_close(NULL);
    CHECK_OK(t, rv_cache_open(s.path, 0, &c));
    if (!c) {
        scratch_remove(&s);
        return;
    }
    char key[RV_CACHE_KEY_LEN + 1];
    key_of(1, key);
    double x[2] = {1, 2}, *data = NULL;
    size_t n = 0;
    char upper[RV_CACHE_KEY_LEN + 1], shortk[RV_CACHE_KEY_LEN + 1], longk[RV_CACHE_KEY_LEN + 2];
    memcpy(upper, key, sizeof upper);
    for (int i = 0; i < RV_CACHE_KEY_LEN; i++)
        if (upper[i] >= 'a') upper[i] = (char)(upper[i] - 'a' + 'A');
    memcpy(shortk, key, sizeof shortk);
    shortk[RV_CACHE_KEY_LEN - 1] = '\0';
    memcpy(longk, key, RV_CACHE_KEY_LEN);
    longk[RV_CACHE_KEY_LEN] = '0';
    longk[RV_CACHE_KEY_LEN + 1] = '\0';
    const char *bad_keys[] = {NULL, "", upper, shortk, longk, "zz"};
    for (size_t i = 0; i < sizeof bad_keys / sizeof *bad_keys; i++) {
        CHECK(t, rv_cache_put(c, bad_keys[i], "H", x, 2) == RV_EINVAL);
        CHECK(t, rv_cache_get(c, bad_keys[i], &data, &n) == RV_EINVAL);
    }
    char long_kind[80];
    memset(long_kind, 'k', sizeof long_kind - 1);
    long_kind[sizeof long_kind - 1] = '\0';
    CHECK(t, rv_cache_put(c, key, NULL, x, 2) == RV_EINVAL);
    CHECK(t, rv_cache_put(c, key, "", x, 2) == RV_EINVAL);
    CHECK(t, rv_cache_put(c, key, long_kind, x, 2) == RV_EINVAL);
    CHECK(t, rv_cache_put(c, key, "H", NULL, 2) == RV_EINVAL);
    CHECK(t, rv_cache_put(c, key, "H", x, 0) == RV_EINVAL);
    CHECK(t, rv_cache_put(NULL, key, "H", x, 2) == RV_EINVAL);
    CHECK(t, rv_cache_get(NULL, key, &data, &n) == RV_EINVAL);
    CHECK(t, rv_cache_get(c, key, NULL, &n) == RV_EINVAL);
    CHECK(t, rv_cache_get(c, key, &data, NULL) == RV_EINVAL);
    CHECK(t, rv_cache_stats(c, NULL) == RV_EINVAL);
    CHECK(t, rv_cache_stats(NULL, NULL) == RV_EINVAL);
    rv_cache_statistics st;
    CHECK_OK(t, rv_cache_stats(c, &st));
    CHECK_U64(t, "nothing stored by refused calls", st.rows, 0);
    CHECK_U64(t, "no puts counted", st.puts, 0);
    CHECK(t, strcmp(rv_strerror(RV_EIO), "unknown status") != 0);
    rv_cache_close(c);
    scratch_remove(&s);
}

/* ---- a second level (rv_cache_level) ---------------------------------------------- */

/* A level in memory: a few tables, and what was asked of it. */
typedef struct {
    char key[4][RV_CACHE_KEY_LEN + 1];
    char kind[4][65];
    double *data[4];
    size_t n[4], count;
    int gets, puts, locks, unlocks, fail_gets;
} memory_level;

static rv_status ml_get(void *user, const char *key, char kind[65], double **data, size_t *n)
{
    memory_level *m = user;
    m->gets++;
    *data = NULL;
    *n = 0;
    if (m->fail_gets) return RV_EIO;
    for (size_t i = 0; i < m->count; i++) {
        if (strcmp(m->key[i], key) != 0) continue;
        *data = malloc(m->n[i] * sizeof **data);
        if (!*data) return RV_ENOMEM;
        memcpy(*data, m->data[i], m->n[i] * sizeof **data);
        *n = m->n[i];
        snprintf(kind, 65, "%s", m->kind[i]);
    }
    return RV_OK;
}

static rv_status ml_put(void *user, const char *key, const char *kind, const double *data, size_t n)
{
    memory_level *m = user;
    m->puts++;
    if (m->count == 4) return RV_ERANGE;
    size_t i = m->count++;
    snprintf(m->key[i], sizeof m->key[i], "%s", key);
    snprintf(m->kind[i], sizeof m->kind[i], "%s", kind);
    m->data[i] = malloc(n * sizeof *data);
    if (!m->data[i]) return RV_ENOMEM;
    memcpy(m->data[i], data, n * sizeof *data);
    m->n[i] = n;
    return RV_OK;
}

static rv_status ml_lock(void *user, const char *key)
{
    (void)key;
    ((memory_level *)user)->locks++;
    return RV_OK;
}

static void ml_unlock(void *user, const char *key)
{
    (void)key;
    ((memory_level *)user)->unlocks++;
}

/* Two files behind one level (two machines behind one database): a table
 * put through the first is found by the second, kept in its file, and read
 * from there the next time; a miss everywhere is a miss; a failing level is
 * a miss, not an error; the build lock reaches the level. */
static void t_second_level(rv_test *t)
{
    scratch a, b;
    if (!scratch_make(t, &a)) return;
    if (!scratch_make(t, &b)) {
        scratch_remove(&a);
        return;
    }
    memory_level m;
    memset(&m, 0, sizeof m);
    rv_cache_level level = {&m, ml_get, ml_put, ml_lock, ml_unlock};
    rv_cache *ca = NULL, *cb = NULL, *plain = NULL;
    CHECK_OK(t, rv_cache_open(a.path, 0, &ca));
    CHECK_OK(t, rv_cache_open(b.path, 0, &cb));
    if (!ca || !cb) goto out;
    CHECK(t, !rv_cache_has_level(ca));
    CHECK_OK(t, rv_cache_lock(ca, "0000000000000000000000000000000000000000000000000000000000000000"));
    rv_cache_set_level(ca, &level);
    rv_cache_set_level(cb, &level);
    CHECK(t, rv_cache_has_level(ca));

    char k1[RV_CACHE_KEY_LEN + 1], k2[RV_CACHE_KEY_LEN + 1];
    key_of(1, k1);
    key_of(2, k2);
    double *x = array_of(7, 50), *got = NULL;
    size_t n = 0;
    if (!x) goto out;
    CHECK_OK(t, rv_cache_put(ca, k1, "H", x, 50));
    CHECK_U64(t, "puts reaching the level", m.puts, 1);

    CHECK_OK(t, rv_cache_get(cb, k1, &got, &n));
    CHECK(t, got && n == 50 && same_array(got, x, 50));
    free(got);
    got = NULL;
    CHECK_U64(t, "level hits of the second file", rv_cache_level_hits(cb), 1);
    /* kept in the second file: its own handle without a level finds it */
    CHECK_OK(t, rv_cache_open(b.path, 0, &plain));
    if (plain) {
        CHECK_OK(t, rv_cache_get(plain, k1, &got, &n));
        CHECK(t, got && n == 50 && same_array(got, x, 50));
        free(got);
        got = NULL;
        rv_cache_close(plain);
    }
    int gets = m.gets;
    CHECK_OK(t, rv_cache_get(cb, k1, &got, &n));
    free(got);
    got = NULL;
    CHECK_U64(t, "a hit of the file does not ask the level", m.gets, gets);

    CHECK_OK(t, rv_cache_get(cb, k2, &got, &n));
    CHECK(t, got == NULL && n == 0);
    m.fail_gets = 1;
    CHECK_OK(t, rv_cache_get(cb, k2, &got, &n));
    CHECK(t, got == NULL && n == 0);

    CHECK_OK(t, rv_cache_lock(cb, k2));
    rv_cache_unlock(cb, k2);
    CHECK_U64(t, "locks", m.locks, 1);
    CHECK_U64(t, "unlocks", m.unlocks, 1);
    CHECK(t, rv_cache_lock(cb, "not a key") == RV_EINVAL);
    rv_cache_set_level(cb, NULL);
    CHECK(t, !rv_cache_has_level(cb));
    free(x);
out:
    for (size_t i = 0; i < m.count; i++)
        free(m.data[i]);
    rv_cache_close(ca);
    rv_cache_close(cb);
    scratch_remove(&a);
    scratch_remove(&b);
}

const rv_test_case rv_suite_cache[] = {
    {"sha256_vectors", t_sha256_vectors},
    {"key_encoding", t_key_encoding},
    {"key_rules", t_key_rules},
    {"round_trip", t_round_trip},
    {"miss_and_replace", t_miss_and_replace},
    {"lru_eviction", t_lru_eviction},
    {"persistence", t_persistence},
    {"schema_rebuild", t_schema_rebuild},
    {"foreign_database", t_foreign_database},
    {"bad_files", t_bad_files},
    {"read_only", t_read_only},
    {"two_threads", t_two_threads},
    {"two_processes", t_two_processes},
    {"arguments", t_arguments},
    {"second_level", t_second_level},
    {NULL, NULL},
};
