/* Reader for the shared test vectors (tests/vectors, one .tsv per family):
 * '#' comments and blank lines skipped, first line the header, tab-separated. */
#ifndef PITATTO_TEST_TSV_H
#define PITATTO_TEST_TSV_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#define TSV_MAX_COLS 16
#define TSV_MAX_LINE 8192

typedef struct {
    FILE *f;
    char path[512];
    int line;                     /* line number of the current row */
    int ncols;
    char header[TSV_MAX_LINE];
    char *names[TSV_MAX_COLS];
    char row[TSV_MAX_LINE];
    char *fields[TSV_MAX_COLS];
    int nfields;
} tsv_t;

/* Open dir/file and read its header; 0 ok, -1 with a message on stderr. */
int tsv_open(tsv_t *t, const char *dir, const char *file);
/* The same on an open stream (closed by tsv_close); label names it in messages. */
int tsv_open_stream(tsv_t *t, FILE *f, const char *label);
/* Next row: 1 read, 0 end of file, -1 malformed (field count). */
int tsv_next(tsv_t *t);
/* Field of the current row by column name, NULL if no such column. */
const char *tsv_get(const tsv_t *t, const char *name);
void tsv_close(tsv_t *t);

/* Hex byte pairs ("-" = empty) into out; 0 ok, -1 bad or too long. */
int parse_hex(const char *s, uint8_t *out, size_t cap, size_t *len);
/* Exactly n comma-separated decimals; 0 ok, -1 otherwise. */
int parse_longs(const char *s, long *out, int n);
/* One decimal; 0 ok, -1 otherwise. */
int parse_long(const char *s, long *out);

#endif
