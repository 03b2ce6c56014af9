/* Streaming CSV reader with linear resampling (see csv_input.h). */
#define _POSIX_C_SOURCE 200809L
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "csv_input.h"

static const char *const names[11] = { "t", "gx", "gy", "gz", "ax", "ay", "az", "qw", "qx", "qy", "qz" };

static int fail(csv_input_t *c, const char *what)
{
    snprintf(c->err, sizeof c->err, "%s:%ld: %s", c->path, c->line, what);
    return -1;
}

/* next non-blank, non-comment line into c->buf; 0 at the end */
static int next_line(csv_input_t *c)
{
    for (;;) {
        const char *s;
        if (getline(&c->buf, &c->cap, c->f) < 0) {
            return 0;
        }
        c->line++;
        for (s = c->buf; *s == ' ' || *s == '\t' || *s == '\r' || *s == '\n'; s++) {
        }
        if (*s != '\0' && *s != '#') {
            return 1;
        }
    }
}

/* field k of a comma-separated line, trimmed, into out; 0 if there is none */
static int field(const char *line, int k, char *out, size_t cap)
{
    const char *s = line, *e;
    size_t n;
    while (k-- > 0) {
        s = strchr(s, ',');
        if (s == NULL) {
            return 0;
        }
        s++;
    }
    e = strchr(s, ',');
    if (e == NULL) {
        e = s + strlen(s);
    }
    while (s < e && (isspace((unsigned char)*s) || *s == '"')) {
        s++;
    }
    while (e > s && (isspace((unsigned char)e[-1]) || e[-1] == '"')) {
        e--;
    }
    n = (size_t)(e - s) < cap - 1 ? (size_t)(e - s) : cap - 1;
    memcpy(out, s, n);
    out[n] = '\0';
    return 1;
}

int csv_input_open(csv_input_t *c, const char *path, double rate_hz)
{
    size_t n = strlen(path);
    char name[64];
    int k, j;

    memset(c, 0, sizeof *c);
    snprintf(c->path, sizeof c->path, "%s", path);
    c->rate_hz = rate_hz;
    c->f = fopen(path, "rb");
    if (c->f == NULL) {
        snprintf(c->err, sizeof c->err, "cannot read '%s': %s", path, strerror(errno));
        return -1;
    }
    if (n > 3 && strcmp(path + n - 3, ".gz") == 0) {
        char cmd[1200];
        fclose(c->f);
        if (strchr(path, '\'') != NULL) {
            snprintf(c->err, sizeof c->err, "'%s': a quote in a .gz path is not supported", path);
            return -1;
        }
        snprintf(cmd, sizeof cmd, "gzip -dc -- '%s' 2>/dev/null", path);
        c->f = popen(cmd, "r");
        c->is_pipe = 1;
        if (c->f == NULL) {
            snprintf(c->err, sizeof c->err, "cannot run gzip for '%s'", path);
            return -1;
        }
    }
    if (!next_line(c)) {
        return fail(c, "empty (needs a header with t,gx,gy,gz)");
    }
    for (k = 0; k < 11; k++) {
        c->col[k] = -1;
    }
    for (j = 0; field(c->buf, j, name, sizeof name); j++) {
        for (k = 0; name[k]; k++) {
            name[k] = (char)tolower((unsigned char)name[k]);
        }
        for (k = 0; k < 11; k++) {
            if (strcmp(name, names[k]) == 0 && c->col[k] < 0) {
                c->col[k] = j;
            }
        }
    }
    for (k = 0; k < 4; k++) {
        if (c->col[k] < 0) {
            snprintf(name, sizeof name, "header has no '%s' column", names[k]);
            return fail(c, name);
        }
    }
    c->has_accel = c->col[4] >= 0 && c->col[5] >= 0 && c->col[6] >= 0;
    c->has_quat = c->col[7] >= 0 && c->col[8] >= 0 && c->col[9] >= 0 && c->col[10] >= 0;
    return 0;
}

static int parse_row(csv_input_t *c, csv_row_t *r)
{
    char tmp[64], *end;
    int k;
    for (k = 0; k < 7; k++) {
        double x;
        if (k >= 4 && !c->has_accel) {
            r->v[k - 1] = k == 6 ? 9.80665 : 0.0;
            continue;
        }
        if (!field(c->buf, c->col[k], tmp, sizeof tmp)) {
            return fail(c, "too few fields");
        }
        x = strtod(tmp, &end);
        if (end == tmp || *end != '\0') {
            return fail(c, "a field is not a number");
        }
        if (k == 0) {
            r->t = x;
        } else {
            r->v[k - 1] = isfinite(x) ? x : 0.0;
        }
    }
    if (!isfinite(r->t)) {
        return fail(c, "t is not finite");
    }
    for (k = 0; k < 4; k++) {
        r->q[k] = NAN;
        if (c->has_quat && field(c->buf, c->col[7 + k], tmp, sizeof tmp)) {
            double x = strtod(tmp, &end);
            if (end != tmp && *end == '\0') {
                r->q[k] = x; /* nan stays nan: the reference lost the sensor */
            }
        }
    }
    return 0;
}

/* one more row into the window; 0 at the end */
static int fill(csv_input_t *c)
{
    csv_row_t r;
    if (c->eof || !next_line(c)) {
        c->eof = 1;
        return 0;
    }
    if (parse_row(c, &r) != 0) {
        return -1;
    }
    if (c->rows > 0 && !(r.t > (c->rows == 1 ? c->a.t : c->b.t))) {
        return fail(c, "t does not increase");
    }
    if (c->rows == 0) {
        c->a = r;
        c->t0 = r.t;
    } else if (c->rows == 1) {
        c->b = r;
    } else {
        c->a = c->b;
        c->b = r;
    }
    if (c->rows < 2) {
        c->rows++;
    }
    return 1;
}

int csv_input_sample(csv_input_t *c, long i, double gyro[3], double accel[3], double quat[4])
{
    double t, w;
    int k, r;
    if (c->rows == 0) {
        r = fill(c);
        if (r <= 0) {
            return r < 0 ? -1 : 0;
        }
    }
    t = c->t0 + (double)i / c->rate_hz;
    while (c->rows < 2 || c->b.t < t - 1e-9) {
        r = fill(c);
        if (r < 0) {
            return -1;
        }
        if (r == 0) {
            break;
        }
    }
    if (c->rows < 2 || c->b.t < t - 1e-9) {
        return 0;
    }
    w = (t - c->a.t) / (c->b.t - c->a.t);
    w = w < 0.0 ? 0.0 : (w > 1.0 ? 1.0 : w);
    for (k = 0; k < 3; k++) {
        gyro[k] = c->a.v[k] + w * (c->b.v[k] - c->a.v[k]);
        accel[k] = c->a.v[3 + k] + w * (c->b.v[3 + k] - c->a.v[3 + k]);
    }
    if (quat != NULL) {
        const csv_row_t *near = w < 0.5 ? &c->a : &c->b;
        memcpy(quat, near->q, sizeof near->q);
    }
    return 1;
}

void csv_input_close(csv_input_t *c)
{
    if (c->f != NULL) {
        if (c->is_pipe) {
            pclose(c->f);
        } else {
            fclose(c->f);
        }
        c->f = NULL;
    }
    free(c->buf);
    c->buf = NULL;
}
