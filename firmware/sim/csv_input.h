/* A recording in the CLI's CSV columns (t in s; gx gy gz in rad/s; ax ay az
 * in m/s^2, optional, else 0 0 9.80665; other columns ignored), read as a
 * stream and resampled by linear interpolation at t0 + i / rate. FILE.gz is
 * read through gzip -dc. */
#ifndef PITATTO_SIM_CSV_INPUT_H
#define PITATTO_SIM_CSV_INPUT_H

#include <stdio.h>

typedef struct {
    double t, v[6]; /* gx gy gz ax ay az */
    double q[4];    /* qw qx qy qz when the file has them (a reference attitude), else NaN */
} csv_row_t;

typedef struct {
    /* private */
    FILE *f;
    int is_pipe;
    char path[512];
    long line;
    char *buf;
    size_t cap;
    int col[11]; /* field of t gx gy gz ax ay az qw qx qy qz, -1 absent */
    int has_accel, has_quat;
    csv_row_t a, b; /* the rows around the current time */
    int rows;       /* 0, 1 or 2 (a and b valid) */
    int eof;
    double rate_hz, t0;
    char err[768];  /* why the last call failed */
} csv_input_t;

/* 0 ok; -1 with c->err set (no such file, no header, no data). */
int csv_input_open(csv_input_t *c, const char *path, double rate_hz);
/* Sample i (times only grow between calls): 1 and the values from the file
 * (quat from the nearer row, NaN when absent; quat may be NULL); 0 past its
 * end; -1 on a malformed line (c->err). */
int csv_input_sample(csv_input_t *c, long i, double gyro_rad_s[3], double accel_m_s2[3], double quat[4]);
void csv_input_close(csv_input_t *c);

#endif
