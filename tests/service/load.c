/*
 * load.c — a small HTTP load generator for railvibd's benchmark
 * (tests/service/bench.sh): C connections, each a thread with one keep-alive
 * connection sending the same request back to back for a number of seconds.
 *
 *   load HOST PORT CONNECTIONS SECONDS METHOD PATH [BODY_FILE|-] [BEARER_KEY]
 *
 * Prints one line: requests, requests/s, p50 and p99 latency (ms), and the
 * answers by status class. Latency is measured from the first byte sent to
 * the last byte of the body read; a connection the server closes is opened
 * again (and counted).
 */
#define _GNU_SOURCE
#include <arpa/inet.h>
#include <errno.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

typedef struct {
    struct sockaddr_in addr;
    const char *request;
    size_t request_len;
    double until;
    /* results */
    double *lat;
    size_t n, cap;
    unsigned long by_class[6], reconnects, errors;
} worker;

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int connect_to(const struct sockaddr_in *a)
{
    int fd = socket(AF_INET, SOCK_STREAM, 0);
    if (fd < 0) return -1;
    int one = 1;
    setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    if (connect(fd, (const struct sockaddr *)a, sizeof *a) != 0) {
        close(fd);
        return -1;
    }
    return fd;
}

/* Reads one response; returns its status, 0 when the connection closed
 * first, -1 on an error. *keep is 0 when the server will close. */
static int read_response(int fd, int *keep)
{
    static _Thread_local char buf[1 << 16];
    size_t have = 0;
    char *end = NULL;
    while (!(end = memmem(buf, have, "\r\n\r\n", 4))) {
        if (have == sizeof buf) return -1;
        ssize_t got = recv(fd, buf + have, sizeof buf - have, 0);
        if (got <= 0) return got == 0 && have == 0 ? 0 : -1;
        have += (size_t)got;
    }
    int status = 0;
    if (sscanf(buf, "HTTP/1.%*d %d", &status) != 1) return -1;
    size_t header_len = (size_t)(end - buf) + 4;
    long content_length = 0;
    *keep = 1;
    for (char *line = strstr(buf, "\r\n") + 2; line < end; line = strstr(line, "\r\n") + 2) {
        if (strncasecmp(line, "Content-Length:", 15) == 0) content_length = strtol(line + 15, NULL, 10);
        if (strncasecmp(line, "Connection: close", 17) == 0) *keep = 0;
    }
    size_t body = have - header_len;
    while ((long)body < content_length) {
        ssize_t got = recv(fd, buf, sizeof buf, 0);
        if (got <= 0) return -1;
        body += (size_t)got;
    }
    return status;
}

static void *run(void *arg)
{
    worker *w = arg;
    int fd = -1;
    while (now() < w->until) {
        if (fd < 0) {
            fd = connect_to(&w->addr);
            if (fd < 0) {
                w->errors++;
                usleep(10000);
                continue;
            }
        }
        double t0 = now();
        size_t sent = 0;
        while (sent < w->request_len) {
            ssize_t k = send(fd, w->request + sent, w->request_len - sent, MSG_NOSIGNAL);
            if (k <= 0) break;
            sent += (size_t)k;
        }
        int keep = 0;
        int status = sent == w->request_len ? read_response(fd, &keep) : -1;
        if (status <= 0) {
            close(fd);
            fd = -1;
            w->reconnects++;
            if (status < 0) w->errors++;
            continue;
        }
        if (w->n == w->cap) {
            w->cap = w->cap ? 2 * w->cap : 4096;
            double *nl = realloc(w->lat, w->cap * sizeof *nl);
            if (!nl) break;
            w->lat = nl;
        }
        w->lat[w->n++] = now() - t0;
        if (status / 100 >= 1 && status / 100 <= 5) w->by_class[status / 100]++;
        if (!keep) {
            close(fd);
            fd = -1;
        }
    }
    if (fd >= 0) close(fd);
    return NULL;
}

static int by_value(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int main(int argc, char **argv)
{
    if (argc < 7) {
        fprintf(stderr, "usage: load HOST PORT CONNECTIONS SECONDS METHOD PATH [BODY_FILE|-] [KEY]\n");
        return 2;
    }
    int nconn = atoi(argv[3]);
    double seconds = atof(argv[4]);
    const char *method = argv[5], *path = argv[6];
    const char *body_file = argc > 7 && strcmp(argv[7], "-") != 0 ? argv[7] : NULL;
    const char *key = argc > 8 ? argv[8] : NULL;
    char *body = NULL;
    size_t body_len = 0;
    if (body_file) {
        FILE *f = fopen(body_file, "rb");
        if (!f) {
            perror(body_file);
            return 2;
        }
        fseek(f, 0, SEEK_END);
        body_len = (size_t)ftell(f);
        fseek(f, 0, SEEK_SET);
        body = malloc(body_len + 1);
        if (!body || fread(body, 1, body_len, f) != body_len) return 2;
        fclose(f);
    }
    char auth[256] = "";
    if (key) snprintf(auth, sizeof auth, "Authorization: Bearer %s\r\n", key);
    char *request = NULL;
    size_t request_len = 0;
    FILE *r = open_memstream(&request, &request_len);
    fprintf(r, "%s %s HTTP/1.1\r\nHost: %s:%s\r\n%sContent-Length: %zu\r\n%s\r\n", method, path,
            argv[1], argv[2], auth, body_len, body ? "Content-Type: application/json\r\n" : "");
    if (body) fwrite(body, 1, body_len, r);
    fclose(r);

    worker *ws = calloc((size_t)nconn, sizeof *ws);
    pthread_t *th = calloc((size_t)nconn, sizeof *th);
    double t0 = now();
    for (int i = 0; i < nconn; i++) {
        ws[i].addr.sin_family = AF_INET;
        ws[i].addr.sin_port = htons((uint16_t)atoi(argv[2]));
        inet_pton(AF_INET, argv[1], &ws[i].addr.sin_addr);
        ws[i].request = request;
        ws[i].request_len = request_len;
        ws[i].until = t0 + seconds;
        pthread_create(&th[i], NULL, run, &ws[i]);
    }
    size_t total = 0;
    unsigned long by_class[6] = {0}, reconnects = 0, errors = 0;
    for (int i = 0; i < nconn; i++) {
        pthread_join(th[i], NULL);
        total += ws[i].n;
        for (int k = 0; k < 6; k++) by_class[k] += ws[i].by_class[k];
        reconnects += ws[i].reconnects;
        errors += ws[i].errors;
    }
    double elapsed = now() - t0;
    double *all = malloc((total ? total : 1) * sizeof *all);
    size_t k = 0;
    for (int i = 0; i < nconn; i++)
        for (size_t j = 0; j < ws[i].n; j++) all[k++] = ws[i].lat[j];
    qsort(all, total, sizeof *all, by_value);
    double p50 = total ? all[total / 2] : 0, p99 = total ? all[(size_t)(0.99 * (double)(total - 1))] : 0;
    printf("%zu requests in %.1f s: %.0f req/s, p50 %.2f ms, p99 %.2f ms; 2xx %lu, 4xx %lu, 5xx %lu, "
           "reconnects %lu, errors %lu\n",
           total, elapsed, (double)total / elapsed, 1e3 * p50, 1e3 * p99, by_class[2], by_class[4],
           by_class[5], reconnects, errors);
    return 0;
}
