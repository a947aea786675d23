/*
 * jobs_kinds.h — the seam between the job dispatcher (jobs.c) and the job
 * kinds (jobs_ground.c, and the track kinds to come).
 *
 * A kind is one function that validates its document with the rvs_ctx it is
 * given (the "kind" member is already checked), runs the core and writes the
 * result or a problem document to out, returning the exit status; jobs.c
 * lists the kinds in its dispatch table. The helpers below are the shared
 * machinery every kind uses, so that all kinds report errors, write numbers
 * and finish their output the same way.
 */
#ifndef RVS_JOBS_KINDS_H
#define RVS_JOBS_KINDS_H

#include "jobs.h"
#include "validate.h"

#include "rv_common.h"

#include <stddef.h>
#include <stdio.h>

/* Size limits shared by the kinds. */
#define RVS_MAX_AXIS_POINTS 100000  /* frequencies, wavenumbers, ... of one job */
#define RVS_MAX_GRID_POINTS 4000000 /* points of a two-dimensional result */
#define RVS_MAX_WARNINGS    20      /* warnings listed; the rest are counted */

/* Memory per point of a two-dimensional result (frequency × wavenumber or
 * receiver), for rvs_need_memory: a greens job measured 83 B of working
 * arrays and 243 B of result text per point, which the service holds twice;
 * the spectra of a receiver point carry more numbers (three quantities). */
#define RVS_GRID_BYTES_PER_POINT     640.0
#define RVS_RECEIVER_BYTES_PER_POINT 1024.0

/* The signature of a job kind. */
typedef int (*rvs_job_fn)(rvs_ctx *c, const cJSON *doc, const rvs_options *opts, FILE *out);

/* ---- the kinds (jobs_ground.c) ---- */
int rvs_job_greens(rvs_ctx *c, const cJSON *doc, const rvs_options *opts, FILE *out);
int rvs_job_dispersion(rvs_ctx *c, const cJSON *doc, const rvs_options *opts, FILE *out);
int rvs_job_ground_point_response(rvs_ctx *c, const cJSON *doc, const rvs_options *opts, FILE *out);
int rvs_job_ground_line_response(rvs_ctx *c, const cJSON *doc, const rvs_options *opts, FILE *out);
int rvs_job_ground_moving_spectrum(rvs_ctx *c, const cJSON *doc, const rvs_options *opts,
                                   FILE *out);
int rvs_job_ground_moving_speed_sweep(rvs_ctx *c, const cJSON *doc, const rvs_options *opts,
                                      FILE *out);
int rvs_job_ground_wavenumber_map(rvs_ctx *c, const cJSON *doc, const rvs_options *opts, FILE *out);

/* ---- the kinds (jobs_track.c) ---- */
int rvs_job_receptance(rvs_ctx *c, const cJSON *doc, const rvs_options *opts, FILE *out);
int rvs_job_speed_sweep(rvs_ctx *c, const cJSON *doc, const rvs_options *opts, FILE *out);
int rvs_job_moving_load_field(rvs_ctx *c, const cJSON *doc, const rvs_options *opts, FILE *out);

/* ---- the kinds (jobs_spectra.c) ---- */
int rvs_job_fixed_point_spectra(rvs_ctx *c, const cJSON *doc, const rvs_options *opts, FILE *out);
int rvs_job_track_dispersion(rvs_ctx *c, const cJSON *doc, const rvs_options *opts, FILE *out);

/* ---- the kinds (jobs_passby.c) ---- */
int rvs_job_passby(rvs_ctx *c, const cJSON *doc, const rvs_options *opts, FILE *out);

/* ---- shared machinery (jobs.c) ---- */

/* Writes the invalid-job problem document of the collected errors; returns
 * the exit status. */
int rvs_job_emit_errors(FILE *out, rvs_errors *errors);

/* A core status other than RV_OK as a problem document ("what: reason"):
 * RV_ENOMEM → 503, RV_EINVAL/RV_ERANGE → 422 (the core refused what
 * validation let through), anything else → 500. Returns the exit status. */
int rvs_job_core_failure(FILE *out, rv_status s, const char *what);
int rvs_job_out_of_memory(FILE *out);

/* Numbers with the fewest digits that read back to the same double; a
 * non-finite number is written as null. rvs_format_number: the same text
 * into buf, its length returned. */
#define RVS_NUMBER_MAX 40
int rvs_format_number(char buf[RVS_NUMBER_MAX], double x);
void rvs_put_number(FILE *out, double x);
void rvs_put_numbers(FILE *out, const double *x, size_t n);
/* ,"key":x and ,"key":[x, ...] (key needs no escaping). */
void rvs_put_member_number(FILE *out, const char *key, double x);
void rvs_put_member_numbers(FILE *out, const char *key, const double *x, size_t n);
/* ,"key":value with a small cJSON value, compact. */
void rvs_put_json(FILE *out, const char *key, const cJSON *value);

/* Warnings: at most RVS_MAX_WARNINGS are listed, then one line says how many
 * more there were. */
void rvs_warning_add(cJSON *warnings, size_t *count, const char *text);
void rvs_warnings_finish(cJSON *warnings, size_t count);

/* Ends the result with a newline and flushes; reports a write error. */
int rvs_job_finish_output(FILE *out);

/* How every kind ends once its document is read: the collected errors if
 * there are any, else compute(job) and write(out, job) — or the core's
 * failure, with *what naming the step. Returns the exit status. */
typedef rv_status (*rvs_compute_fn)(void *job, const char **what);
typedef void (*rvs_write_fn)(FILE *out, const void *job);
int rvs_job_conclude(rvs_ctx *c, FILE *out, rvs_compute_fn compute, rvs_write_fn write, void *job);

/* Reads the array member key (1..RVS_MAX_AXIS_POINTS finite numbers, each
 * >= 0 when has_min) into a new array; NULL with the errors in c otherwise. */
double *rvs_read_axis(rvs_ctx *c, const cJSON *doc, const char *key, int has_min, size_t *n);

/* A cJSON array of doubles ([] for n = 0, where cJSON would give NULL). */
cJSON *rvs_double_array(const double *x, size_t n);

#endif
