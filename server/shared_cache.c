/*
 * shared_cache.c — the table cache's shared level in PostgreSQL
 * (shared_cache.h). The arrays travel as bytea in binary format: n doubles,
 * little-endian, the bytes of the local cache's BLOB.
 */
#include "shared_cache.h"

#include <libpq-fe.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define LOCK_TABLE 0x52560003 /* advisory lock class (store_pg.c numbers the others) */
#define NOW_MS     "(extract(epoch from clock_timestamp()) * 1000)::bigint"

struct rvs_shared_cache {
    PGconn *conn;
};

static int little_endian(void)
{
    const uint16_t one = 1;
    unsigned char b;
    memcpy(&b, &one, 1);
    return b == 1;
}

/* the bytes of x, little-endian, into out (8 bytes) */
static void put_le(unsigned char *out, double x)
{
    uint64_t bits;
    memcpy(&bits, &x, sizeof bits);
    for (int i = 0; i < 8; i++)
        out[i] = (unsigned char)(bits >> (8 * i));
}

static double get_le(const unsigned char *in)
{
    uint64_t bits = 0;
    for (int i = 0; i < 8; i++)
        bits |= (uint64_t)in[i] << (8 * i);
    double x;
    memcpy(&x, &bits, sizeof x);
    return x;
}

static int usable(rvs_shared_cache *c)
{
    if (PQstatus(c->conn) == CONNECTION_OK) return 1;
    PQreset(c->conn);
    return PQstatus(c->conn) == CONNECTION_OK;
}

static rv_status level_get(void *user, const char *key, char kind[65], double **data, size_t *n)
{
    rvs_shared_cache *c = user;
    *data = NULL;
    *n = 0;
    if (!usable(c)) return RV_EIO;
    const char *p[] = {key};
    /* the data in binary (no hex text of a table of megabytes), and the
     * table marked used in the same statement */
    PGresult *res = PQexecParams(c->conn,
                                 "UPDATE railvibd_tables SET used = " NOW_MS
                                 " WHERE key = $1 RETURNING kind, n, data",
                                 1, NULL, p, NULL, NULL, 1);
    rv_status st = RV_OK;
    if (PQresultStatus(res) != PGRES_TUPLES_OK) {
        st = RV_EIO;
    } else if (PQntuples(res) == 1) {
        /* binary: kind is text bytes, n an 8-byte big-endian integer */
        int kind_len = PQgetlength(res, 0, 0), n_len = PQgetlength(res, 0, 1);
        int bytes = PQgetlength(res, 0, 2);
        const unsigned char *nb = (const unsigned char *)PQgetvalue(res, 0, 1);
        uint64_t count = 0;
        if (n_len == 8)
            for (int i = 0; i < 8; i++)
                count = count << 8 | nb[i];
        if (n_len != 8 || count == 0 || (uint64_t)bytes != count * 8 || kind_len > 64) {
            st = RV_EIO; /* not what a put writes: ignore it */
        } else {
            double *copy = malloc((size_t)bytes);
            if (!copy) {
                st = RV_ENOMEM;
            } else {
                const unsigned char *raw = (const unsigned char *)PQgetvalue(res, 0, 2);
                if (little_endian())
                    memcpy(copy, raw, (size_t)bytes);
                else
                    for (uint64_t i = 0; i < count; i++)
                        copy[i] = get_le(raw + 8 * i);
                memcpy(kind, PQgetvalue(res, 0, 0), (size_t)kind_len);
                kind[kind_len] = '\0';
                *data = copy;
                *n = (size_t)count;
            }
        }
    }
    PQclear(res);
    return st;
}

static rv_status level_put(void *user, const char *key, const char *kind, const double *data,
                           size_t n)
{
    rvs_shared_cache *c = user;
    if (!usable(c) || n == 0 || n > (size_t)INT32_MAX / 8) return RV_EIO;
    unsigned char *raw = NULL;
    const char *bytes = (const char *)data;
    if (!little_endian()) {
        raw = malloc(n * 8);
        if (!raw) return RV_ENOMEM;
        for (size_t i = 0; i < n; i++)
            put_le(raw + 8 * i, data[i]);
        bytes = (const char *)raw;
    }
    char count[32];
    snprintf(count, sizeof count, "%zu", n);
    const char *p[] = {key, kind, count, bytes};
    int lengths[] = {0, 0, 0, (int)(n * 8)};
    int formats[] = {0, 0, 0, 1};
    PGresult *res = PQexecParams(c->conn,
                                 "INSERT INTO railvibd_tables (key, kind, n, data, created, used)"
                                 " VALUES ($1, $2, $3::bigint, $4, " NOW_MS ", " NOW_MS ")"
                                 " ON CONFLICT (key) DO UPDATE SET kind = excluded.kind,"
                                 " n = excluded.n, data = excluded.data, used = excluded.used",
                                 4, NULL, p, lengths, formats, 0);
    rv_status st = PQresultStatus(res) == PGRES_COMMAND_OK ? RV_OK : RV_EIO;
    PQclear(res);
    free(raw);
    return st;
}

static rv_status level_lock(void *user, const char *key)
{
    rvs_shared_cache *c = user;
    if (!usable(c)) return RV_EIO;
    char cls[24];
    snprintf(cls, sizeof cls, "%d", LOCK_TABLE);
    const char *p[] = {cls, key};
    PGresult *res = PQexecParams(c->conn, "SELECT pg_advisory_lock($1::int, hashtext($2))", 2, NULL,
                                 p, NULL, NULL, 0);
    rv_status st = PQresultStatus(res) == PGRES_TUPLES_OK ? RV_OK : RV_EIO;
    PQclear(res);
    return st;
}

static void level_unlock(void *user, const char *key)
{
    rvs_shared_cache *c = user;
    char cls[24];
    snprintf(cls, sizeof cls, "%d", LOCK_TABLE);
    const char *p[] = {cls, key};
    PGresult *res = PQexecParams(c->conn, "SELECT pg_advisory_unlock($1::int, hashtext($2))", 2,
                                 NULL, p, NULL, NULL, 0);
    PQclear(res); /* a lost connection released it already */
}

rv_status rvs_shared_cache_open(const char *url, rvs_shared_cache **out, rv_cache_level *level,
                                char *why, size_t why_size)
{
    *out = NULL;
    memset(level, 0, sizeof *level);
    rvs_shared_cache *c = calloc(1, sizeof *c);
    if (!c) return RV_ENOMEM;
    c->conn = PQconnectdb(url);
    if (!c->conn || PQstatus(c->conn) != CONNECTION_OK) {
        snprintf(why, why_size, "%s", c->conn ? PQerrorMessage(c->conn) : "out of memory");
        for (char *p = why; *p; p++)
            if (*p == '\n' || *p == '\t') *p = ' ';
        PQfinish(c->conn);
        free(c);
        return RV_EIO;
    }
    *out = c;
    level->user = c;
    level->get = level_get;
    level->put = level_put;
    level->lock = level_lock;
    level->unlock = level_unlock;
    return RV_OK;
}

void rvs_shared_cache_close(rvs_shared_cache *c)
{
    if (!c) return;
    PQfinish(c->conn);
    free(c);
}
