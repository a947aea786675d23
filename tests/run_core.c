/*
 * run_core.c — bin/test_core: runs the core test suites.
 *
 *   test_core [--no-fork] [FILTER]
 *
 * The suites are listed by the generated header suites.h (the Makefile makes
 * it from tests/core/test_*.c: tests/core/test_X.c defines rv_suite_X[]). A
 * test whose name "suite/test" contains FILTER runs; each prints one line,
 *
 *   ok   ground/halfspace_closed_form (42 checks)
 *   FAIL ground/static_limit (3 of 12 checks failed)
 *
 * after the FAIL lines of its checks, and the run ends with the line
 * "N passed, N failed" (tests, not checks). Exit status 0 only when every
 * test passed and at least one ran.
 *
 * Each test runs in a child process, so a crash, an abort or a sanitizer
 * report fails that one test (its exit status is shown) and the others still
 * run. A test that makes no check at all fails: it proves nothing. A test
 * still running after RV_TEST_TIMEOUT seconds (default 600) is stopped.
 * --no-fork runs everything in this process, for a debugger.
 */
#include "rv_test.h"

#include "suites.h"

#include <errno.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

typedef struct {
    int checks;
    int failures;
} outcome;

static outcome run_here(const char *full_name, void (*fn)(rv_test *))
{
    rv_test t = {full_name, 0, 0};
    fn(&t);
    outcome o = {t.checks, t.failures};
    return o;
}

/* Runs fn in a child; the child reports its counts through a pipe. Returns
 * NULL when the child finished normally, else a text saying how it ended. */
static const char *run_forked(const char *full_name, void (*fn)(rv_test *), unsigned timeout,
                              outcome *o, char *why, size_t why_size)
{
    int fd[2];
    fflush(stdout);
    fflush(stderr);
    if (pipe(fd) != 0) {
        *o = run_here(full_name, fn);
        return NULL;
    }
    pid_t pid = fork();
    if (pid < 0) {
        close(fd[0]);
        close(fd[1]);
        *o = run_here(full_name, fn);
        return NULL;
    }
    if (pid == 0) {
        close(fd[0]);
        alarm(timeout);
        outcome r = run_here(full_name, fn);
        fflush(stdout);
        ssize_t w = write(fd[1], &r, sizeof r);
        close(fd[1]);
        /* exit, not _exit: LeakSanitizer checks at exit in sanitize builds */
        exit(w == (ssize_t)sizeof r ? 0 : 3);
    }
    close(fd[1]);
    outcome r = {0, 0};
    size_t got = 0;
    while (got < sizeof r) {
        ssize_t n = read(fd[0], (char *)&r + got, sizeof r - got);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) break;
        got += (size_t)n;
    }
    close(fd[0]);
    int status = 0;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    *o = r;
    if (WIFSIGNALED(status)) {
        int sig = WTERMSIG(status);
        snprintf(why, why_size, "%s (signal %d)", sig == SIGALRM ? "timed out" : "crashed", sig);
        return why;
    }
    if (WIFEXITED(status) && WEXITSTATUS(status) != 0) {
        snprintf(why, why_size, "exited with status %d (sanitizer report above?)",
                 WEXITSTATUS(status));
        return why;
    }
    if (got != sizeof r) {
        snprintf(why, why_size, "ended without reporting");
        return why;
    }
    return NULL;
}

/* as the front ends do (server/jobs.h, rvs_blas_single_threaded): the core's
 * own threads over small matrices, not OpenBLAS's pool under them */
extern void openblas_set_num_threads(int n) __attribute__((weak));

int main(int argc, char **argv)
{
    if (openblas_set_num_threads) openblas_set_num_threads(1);
    const char *filter = NULL;
    int fork_tests = 1;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--no-fork") == 0)
            fork_tests = 0;
        else if (!filter)
            filter = argv[i];
        else {
            fprintf(stderr, "usage: test_core [--no-fork] [FILTER]\n");
            return 2;
        }
    }
    const char *env = getenv("RV_TEST_TIMEOUT");
    unsigned timeout = env && atoi(env) > 0 ? (unsigned)atoi(env) : 600;

    int passed = 0, failed = 0;
    char full_name[256], why[128];
    for (size_t s = 0; rv_suites[s].name; s++) {
        for (const rv_test_case *tc = rv_suites[s].cases; tc->name; tc++) {
            snprintf(full_name, sizeof full_name, "%s/%s", rv_suites[s].name, tc->name);
            if (filter && !strstr(full_name, filter)) continue;
            outcome o;
            const char *ended = NULL;
            if (fork_tests)
                ended = run_forked(full_name, tc->fn, timeout, &o, why, sizeof why);
            else
                o = run_here(full_name, tc->fn);
            if (ended) {
                printf("FAIL %s (%s)\n", full_name, ended);
                failed++;
            } else if (o.failures) {
                printf("FAIL %s (%d of %d checks failed)\n", full_name, o.failures, o.checks);
                failed++;
            } else if (o.checks == 0) {
                printf("FAIL %s (made no checks)\n", full_name);
                failed++;
            } else {
                printf("ok   %s (%d checks)\n", full_name, o.checks);
                passed++;
            }
            fflush(stdout);
        }
    }
    if (passed + failed == 0)
        printf("no test %s\n", filter ? "matches the filter" : "is registered");
    printf("%d passed, %d failed\n", passed, failed);
    return failed == 0 && passed > 0 ? 0 : 1;
}
