/*
 * http.c — railvibd's HTTP server (libmicrohttpd, a thread per connection:
 * POST /v1/run computes in the request's thread, so a slow request must not
 * hold up the others).
 *
 * What happens here, before a route sees the request: the body is collected
 * up to --max-body (a declared Content-Length beyond it is refused at once
 * with 413, a chunked body as soon as it grows past it); the caller is
 * identified from "Authorization: Bearer KEY" (the store keeps only the
 * key's SHA-256) or is "local" with --open; the per-key rate limit (a token
 * bucket of --rate requests per second, a burst of one second's worth and
 * at least 5) answers 429 with Retry-After; CORS headers go on every answer
 * to an allowed Origin, and preflights (OPTIONS) are answered here. What no
 * route claims is a file of the web page (--web), never outside that folder.
 */
#define _XOPEN_SOURCE 700 /* realpath */
#include "daemon.h"

#include "util.h"

#include <microhttpd.h>

#include <arpa/inet.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <netinet/in.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

struct rvd_http {
    struct MHD_Daemon *mhd;
    rvd_server *srv;
};

/* Per request: the body so far and when it started. */
typedef struct {
    double t0;
    char *body;
    size_t len, cap;
    int too_large;
    int status;
} req_state;

struct rvd_bucket {
    char owner[RVD_NAME_MAX];
    double tokens, last;
};

/* ---- responses ----------------------------------------------------------------- */

void rvd_respond_text(rvd_response *r, int status, const char *type, char *text, size_t len)
{
    free(r->body);
    r->status = status;
    r->type = type;
    r->body = text;
    r->len = len;
}

void rvd_respond_json(rvd_response *r, int status, cJSON *doc)
{
    char *text = doc ? cJSON_PrintUnformatted(doc) : NULL;
    cJSON_Delete(doc);
    if (!text) {
        rvd_respond_problem(r, 503, "out-of-memory", "out of memory", NULL);
        return;
    }
    rvd_respond_text(r, status, "application/json", text, strlen(text));
}

char *rvd_problem_text(int status, const char *type_suffix, const char *title, const char *detail)
{
    cJSON *p = cJSON_CreateObject();
    char type[160];
    snprintf(type, sizeof type, RVD_PROBLEM_BASE "%s", type_suffix);
    cJSON_AddStringToObject(p, "type", type);
    cJSON_AddStringToObject(p, "title", title);
    cJSON_AddNumberToObject(p, "status", status);
    if (detail) cJSON_AddStringToObject(p, "detail", detail);
    char *text = cJSON_PrintUnformatted(p);
    cJSON_Delete(p);
    return text;
}

void rvd_respond_problem(rvd_response *r, int status, const char *type_suffix, const char *title,
                         const char *detail)
{
    char *text = rvd_problem_text(status, type_suffix, title, detail);
    if (!text) {
        static const char fixed[] = "{\"type\":\"" RVD_PROBLEM_BASE "out-of-memory\","
                                    "\"title\":\"out of memory\",\"status\":503}";
        text = strdup(fixed);
        status = 503;
    }
    rvd_respond_text(r, status, "application/problem+json", text, text ? strlen(text) : 0);
}

/* ---- the store pool ------------------------------------------------------------ */

rvd_store *rvd_pool_get(rvd_server *srv)
{
    rvd_store *s = NULL;
    pthread_mutex_lock(&srv->pool_lock);
    if (srv->pool_n) s = srv->pool[--srv->pool_n];
    pthread_mutex_unlock(&srv->pool_lock);
    if (!s && rvd_store_open(srv->cfg.data, &s) != RVD_STORE_OK) return NULL;
    return s;
}

void rvd_pool_put(rvd_server *srv, rvd_store *s)
{
    if (!s) return;
    pthread_mutex_lock(&srv->pool_lock);
    if (srv->pool_n == srv->pool_cap) {
        size_t cap = srv->pool_cap ? 2 * srv->pool_cap : 16;
        rvd_store **np = cap <= 256 ? realloc(srv->pool, cap * sizeof *np) : NULL;
        if (np) {
            srv->pool = np;
            srv->pool_cap = cap;
        }
    }
    if (srv->pool_n < srv->pool_cap) {
        srv->pool[srv->pool_n++] = s;
        s = NULL;
    }
    pthread_mutex_unlock(&srv->pool_lock);
    rvd_store_close(s); /* the pool is full: more handles than threads ever need */
}

/* ---- auth and rate limits ------------------------------------------------------ */

/* 0 with q->owner set; else the 401 in r. */
static int authenticate(rvd_request *q, rvd_response *r, struct MHD_Connection *conn)
{
    if (q->srv->cfg.open) {
        snprintf(q->owner, sizeof q->owner, "local");
        return 0;
    }
    const char *auth = MHD_lookup_connection_value(conn, MHD_HEADER_KIND, "Authorization");
    if (!auth || strncasecmp(auth, "Bearer ", 7) != 0 || !auth[7]) {
        rvd_respond_problem(r, 401, "unauthorized", "missing API key",
                            "send \"Authorization: Bearer KEY\" (keys: railvibd keys create NAME)");
        return -1;
    }
    const char *key = auth + 7;
    while (*key == ' ') key++;
    char hash[RVD_HASH_LEN + 1];
    rvd_sha256_hex(key, strlen(key), hash);
    rvd_store *s = rvd_pool_get(q->srv);
    int rc = s ? rvd_store_key_find(s, hash, q->owner) : RVD_STORE_ERROR;
    rvd_pool_put(q->srv, s);
    if (rc == RVD_STORE_OK) return 0;
    if (rc == RVD_STORE_NOTFOUND)
        rvd_respond_problem(r, 401, "unauthorized", "invalid API key",
                            "the key is unknown or has been revoked");
    else
        rvd_respond_problem(r, 503, "store-unavailable", "the job store is unavailable", NULL);
    return -1;
}

/* 0 when the owner may make another request now. */
static int rate_ok(rvd_server *srv, const char *owner, int *retry_after)
{
    double rate = srv->cfg.rate;
    if (rate <= 0) return 0;
    double burst = rate < 5 ? 5 : rate;
    double now = rvd_monotonic();
    int ok = -1;
    pthread_mutex_lock(&srv->rate_lock);
    struct rvd_bucket *b = NULL;
    for (size_t i = 0; i < srv->n_buckets; i++)
        if (strcmp(srv->buckets[i].owner, owner) == 0) b = &srv->buckets[i];
    if (!b) {
        struct rvd_bucket *nb = realloc(srv->buckets, (srv->n_buckets + 1) * sizeof *nb);
        if (nb) {
            srv->buckets = nb;
            b = &nb[srv->n_buckets++];
            snprintf(b->owner, sizeof b->owner, "%s", owner);
            b->tokens = burst;
            b->last = now;
        }
    }
    if (!b) {
        ok = 0; /* out of memory: do not refuse for that */
    } else {
        b->tokens = fmin(burst, b->tokens + (now - b->last) * rate);
        b->last = now;
        if (b->tokens >= 1) {
            b->tokens -= 1;
            ok = 0;
        } else {
            *retry_after = (int)ceil((1 - b->tokens) / rate);
            if (*retry_after < 1) *retry_after = 1;
        }
    }
    pthread_mutex_unlock(&srv->rate_lock);
    return ok;
}

/* ---- static files -------------------------------------------------------------- */

static const char *content_type(const char *path)
{
    static const struct {
        const char *ext, *type;
    } types[] = {{".html", "text/html; charset=utf-8"},
                 {".js", "text/javascript; charset=utf-8"},
                 {".mjs", "text/javascript; charset=utf-8"},
                 {".css", "text/css; charset=utf-8"},
                 {".json", "application/json"},
                 {".svg", "image/svg+xml"},
                 {".png", "image/png"},
                 {".ico", "image/x-icon"},
                 {".txt", "text/plain; charset=utf-8"},
                 {".yaml", "application/yaml"},
                 {".woff2", "font/woff2"}};
    const char *dot = strrchr(path, '.');
    for (size_t i = 0; dot && i < sizeof types / sizeof types[0]; i++)
        if (strcasecmp(dot, types[i].ext) == 0) return types[i].type;
    return "application/octet-stream";
}

/* A file under dir for url, or 404; never outside dir (no "..", and the
 * resolved path must lie inside the resolved folder: no symlink escapes). */
static void serve_static(rvd_server *srv, const char *url, rvd_response *r)
{
    const char *rel = strcmp(url, "/") == 0 ? "/index.html" : url;
    if (strstr(rel, "..") || strchr(rel, '\\') || strstr(rel, "//") || strlen(rel) > 1024) {
        rvd_respond_problem(r, 404, "not-found", "not found", "no such path");
        return;
    }
    char base[PATH_MAX], path[PATH_MAX + 1100], real[PATH_MAX];
    if (!realpath(srv->cfg.web, base)) {
        rvd_respond_problem(r, 404, "not-found", "not found", "the web page is not installed");
        return;
    }
    snprintf(path, sizeof path, "%s%s", base, rel);
    struct stat st;
    if ((stat(path, &st) != 0 || !S_ISREG(st.st_mode)) && strncmp(rel, "/static/", 8) == 0) {
        snprintf(path, sizeof path, "%s%s", base, rel + 7); /* /static/x is web/x too */
    }
    size_t nb = strlen(base);
    if (!realpath(path, real) || strncmp(real, base, nb) != 0 || real[nb] != '/' ||
        stat(real, &st) != 0 || !S_ISREG(st.st_mode)) {
        rvd_respond_problem(r, 404, "not-found", "not found", "no such path");
        return;
    }
    size_t len = 0;
    char *text = rvd_read_file(real, &len);
    if (!text) {
        rvd_respond_problem(r, 500, "unreadable", "cannot read the file", NULL);
        return;
    }
    rvd_respond_text(r, 200, content_type(real), text, len);
}

/* ---- the handler --------------------------------------------------------------- */

static const char *allowed_origin(rvd_server *srv, struct MHD_Connection *conn)
{
    const char *origin = MHD_lookup_connection_value(conn, MHD_HEADER_KIND, "Origin");
    if (!origin) return NULL;
    for (int i = 0; i < srv->cfg.n_cors; i++)
        if (strcmp(srv->cfg.cors[i], "*") == 0 || strcmp(srv->cfg.cors[i], origin) == 0)
            return origin;
    return NULL;
}

static enum MHD_Result send_response(rvd_server *srv, struct MHD_Connection *conn, req_state *st,
                                     rvd_response *r, int api)
{
    struct MHD_Response *resp =
        MHD_create_response_from_buffer(r->len, r->body ? r->body : (void *)"", r->body ? MHD_RESPMEM_MUST_FREE
                                                                                        : MHD_RESPMEM_PERSISTENT);
    if (!resp) {
        free(r->body);
        return MHD_NO;
    }
    r->body = NULL;
    if (r->type) MHD_add_response_header(resp, "Content-Type", r->type);
    if (r->location[0]) MHD_add_response_header(resp, "Location", r->location);
    if (r->retry_after > 0) {
        char ra[24];
        snprintf(ra, sizeof ra, "%d", r->retry_after);
        MHD_add_response_header(resp, "Retry-After", ra);
    }
    if (api) MHD_add_response_header(resp, "Cache-Control", "no-store");
    const char *origin = allowed_origin(srv, conn);
    if (origin) {
        MHD_add_response_header(resp, "Access-Control-Allow-Origin", origin);
        MHD_add_response_header(resp, "Vary", "Origin");
        MHD_add_response_header(resp, "Access-Control-Expose-Headers", "Location, Retry-After");
    }
    st->status = r->status;
    enum MHD_Result ret = MHD_queue_response(conn, (unsigned)r->status, resp);
    MHD_destroy_response(resp);
    return ret;
}

static int needs_auth(const char *url)
{
    return strncmp(url, "/v1/jobs", 8) == 0 || strcmp(url, "/v1/run") == 0;
}

static enum MHD_Result handle(void *cls, struct MHD_Connection *conn, const char *url,
                              const char *method, const char *version, const char *upload,
                              size_t *upload_size, void **con_cls)
{
    rvd_server *srv = cls;
    (void)version;
    req_state *st = *con_cls;
    rvd_response r;
    memset(&r, 0, sizeof r);

    if (!st) {
        st = calloc(1, sizeof *st);
        if (!st) return MHD_NO;
        st->t0 = rvd_monotonic();
        *con_cls = st;
        const char *cl = MHD_lookup_connection_value(conn, MHD_HEADER_KIND, "Content-Length");
        if (cl && strtod(cl, NULL) > (double)srv->cfg.max_body) {
            char detail[128];
            snprintf(detail, sizeof detail, "the request body is limited to %zu bytes",
                     srv->cfg.max_body);
            rvd_respond_problem(&r, 413, "too-large", "request body too large", detail);
            return send_response(srv, conn, st, &r, 1);
        }
        return MHD_YES;
    }
    if (*upload_size) {
        size_t n = *upload_size;
        *upload_size = 0;
        if (st->too_large || st->len + n > srv->cfg.max_body) {
            st->too_large = 1;
            return MHD_YES; /* read and drop the rest, then answer 413 */
        }
        if (st->len + n + 1 > st->cap) {
            size_t cap = st->cap ? st->cap : 4096;
            while (cap < st->len + n + 1) cap *= 2;
            char *nb = realloc(st->body, cap);
            if (!nb) return MHD_NO;
            st->body = nb;
            st->cap = cap;
        }
        memcpy(st->body + st->len, upload, n);
        st->len += n;
        st->body[st->len] = '\0';
        return MHD_YES;
    }

    int api = strncmp(url, "/v1/", 4) == 0 || strcmp(url, "/healthz") == 0 ||
              strcmp(url, "/metrics") == 0;
    if (strcmp(method, "OPTIONS") == 0) {
        struct MHD_Response *resp = MHD_create_response_from_buffer(0, (void *)"", MHD_RESPMEM_PERSISTENT);
        if (!resp) return MHD_NO;
        const char *origin = allowed_origin(srv, conn);
        if (origin) {
            MHD_add_response_header(resp, "Access-Control-Allow-Origin", origin);
            MHD_add_response_header(resp, "Vary", "Origin");
            MHD_add_response_header(resp, "Access-Control-Allow-Methods", "GET, POST, DELETE, OPTIONS");
            MHD_add_response_header(resp, "Access-Control-Allow-Headers",
                                    "Authorization, Content-Type, Idempotency-Key, Accept");
            MHD_add_response_header(resp, "Access-Control-Max-Age", "600");
        }
        MHD_add_response_header(resp, "Allow", "GET, POST, DELETE, OPTIONS");
        st->status = 204;
        enum MHD_Result ret = MHD_queue_response(conn, 204, resp);
        MHD_destroy_response(resp);
        return ret;
    }
    if (st->too_large) {
        char detail[128];
        snprintf(detail, sizeof detail, "the request body is limited to %zu bytes", srv->cfg.max_body);
        rvd_respond_problem(&r, 413, "too-large", "request body too large", detail);
        return send_response(srv, conn, st, &r, 1);
    }

    rvd_request q;
    memset(&q, 0, sizeof q);
    q.srv = srv;
    q.method = method;
    q.url = url;
    q.body = st->body ? st->body : "";
    q.body_len = st->len;
    q.accept = MHD_lookup_connection_value(conn, MHD_HEADER_KIND, "Accept");
    q.idem_key = MHD_lookup_connection_value(conn, MHD_HEADER_KIND, "Idempotency-Key");
    q.conn = conn;
    if (needs_auth(url)) {
        if (authenticate(&q, &r, conn) != 0) return send_response(srv, conn, st, &r, 1);
        int retry = 1;
        if (rate_ok(srv, q.owner, &retry) != 0) {
            char detail[128];
            snprintf(detail, sizeof detail, "at most %g requests per second per key", srv->cfg.rate);
            rvd_respond_problem(&r, 429, "rate-limited", "too many requests", detail);
            r.retry_after = retry;
            return send_response(srv, conn, st, &r, 1);
        }
    }
    if (!rvd_route(&q, &r)) {
        if (strcmp(method, "GET") != 0 && strcmp(method, "HEAD") != 0)
            rvd_respond_problem(&r, api ? 404 : 405, api ? "not-found" : "method-not-allowed",
                                api ? "not found" : "method not allowed", NULL);
        else if (api)
            rvd_respond_problem(&r, 404, "not-found", "not found", "no such endpoint");
        else
            serve_static(srv, url, &r);
    }
    return send_response(srv, conn, st, &r, api);
}

static void completed(void *cls, struct MHD_Connection *conn, void **con_cls,
                      enum MHD_RequestTerminationCode toe)
{
    rvd_server *srv = cls;
    req_state *st = *con_cls;
    (void)conn;
    (void)toe;
    if (!st) return;
    if (st->status) rvd_metrics_request(&srv->metrics, st->status, rvd_monotonic() - st->t0);
    free(st->body);
    free(st);
    *con_cls = NULL;
}

rvd_http *rvd_http_start(rvd_server *srv)
{
    char host[256];
    const char *colon = strrchr(srv->cfg.listen, ':');
    if (!colon || colon == srv->cfg.listen || (size_t)(colon - srv->cfg.listen) >= sizeof host) {
        fprintf(stderr, "railvibd: --listen wants HOST:PORT, not %s\n", srv->cfg.listen);
        return NULL;
    }
    memcpy(host, srv->cfg.listen, (size_t)(colon - srv->cfg.listen));
    host[colon - srv->cfg.listen] = '\0';
    char *end;
    long port = strtol(colon + 1, &end, 10);
    if (*end || port < 0 || port > 65535) {
        fprintf(stderr, "railvibd: bad port in --listen %s\n", srv->cfg.listen);
        return NULL;
    }
    struct sockaddr_in addr;
    memset(&addr, 0, sizeof addr);
    addr.sin_family = AF_INET;
    addr.sin_port = htons((uint16_t)port);
    if (strcmp(host, "localhost") == 0) snprintf(host, sizeof host, "127.0.0.1");
    if (inet_pton(AF_INET, host, &addr.sin_addr) != 1) {
        fprintf(stderr, "railvibd: --listen wants an IPv4 address (e.g. 127.0.0.1 or 0.0.0.0), not %s\n",
                host);
        return NULL;
    }
    rvd_http *h = calloc(1, sizeof *h);
    if (!h) return NULL;
    h->srv = srv;
    h->mhd = MHD_start_daemon(MHD_USE_THREAD_PER_CONNECTION | MHD_USE_INTERNAL_POLLING_THREAD |
                                  MHD_USE_POLL | MHD_USE_ITC | MHD_USE_ERROR_LOG,
                              (uint16_t)port, NULL, NULL, handle, srv, MHD_OPTION_SOCK_ADDR,
                              (struct sockaddr *)&addr, MHD_OPTION_NOTIFY_COMPLETED, completed, srv,
                              MHD_OPTION_CONNECTION_LIMIT, (unsigned)1000,
                              MHD_OPTION_CONNECTION_TIMEOUT, (unsigned)120,
                              MHD_OPTION_LISTENING_ADDRESS_REUSE, (unsigned)1, MHD_OPTION_END);
    if (!h->mhd) {
        fprintf(stderr, "railvibd: cannot listen on %s: %s\n", srv->cfg.listen, strerror(errno));
        free(h);
        return NULL;
    }
    return h;
}

int rvd_http_port(const rvd_http *h)
{
    const union MHD_DaemonInfo *info = MHD_get_daemon_info(h->mhd, MHD_DAEMON_INFO_BIND_PORT);
    return info ? (int)info->port : -1;
}

void rvd_http_quiesce(rvd_http *h)
{
    if (!h || !h->mhd) return;
    MHD_socket fd = MHD_quiesce_daemon(h->mhd);
    if (fd != MHD_INVALID_SOCKET) close(fd);
}

void rvd_http_stop(rvd_http *h)
{
    if (!h) return;
    MHD_stop_daemon(h->mhd);
    free(h);
}
