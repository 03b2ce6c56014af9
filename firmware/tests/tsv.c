#include "tsv.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>

/* Split line in place at tabs; strips the line end. Returns field count. */
static int split(char *line, char **fields)
{
    int n = 0;
    char *p = line;
    line[strcspn(line, "\r\n")] = '\0';
    for (;;) {
        char *tab = strchr(p, '\t');
        if (n == TSV_MAX_COLS) {
            return -1;
        }
        fields[n++] = p;
        if (tab == NULL) {
            break;
        }
        *tab = '\0';
        p = tab + 1;
    }
    return n;
}

/* Next line that is neither a comment nor blank into buf; 1, or 0 at end. */
static int next_line(tsv_t *t, char *buf)
{
    while (fgets(buf, TSV_MAX_LINE, t->f) != NULL) {
        t->line++;
        if (buf[0] == '#' || buf[strspn(buf, " \t\r\n")] == '\0') {
            continue;
        }
        return 1;
    }
    return 0;
}

int tsv_open(tsv_t *t, const char *dir, const char *file)
{
    char path[sizeof t->path];
    FILE *f;
    snprintf(path, sizeof path, "%s/%s", dir, file);
    f = fopen(path, "r");
    if (f == NULL) {
        fprintf(stderr, "%s: %s\n", path, strerror(errno));
        return -1;
    }
    return tsv_open_stream(t, f, path);
}

int tsv_open_stream(tsv_t *t, FILE *f, const char *label)
{
    memset(t, 0, sizeof *t);
    snprintf(t->path, sizeof t->path, "%s", label);
    t->f = f;
    if (!next_line(t, t->header)) {
        fprintf(stderr, "%s: no header line\n", t->path);
        tsv_close(t);
        return -1;
    }
    t->ncols = split(t->header, t->names);
    if (t->ncols < 1) {
        fprintf(stderr, "%s: too many columns\n", t->path);
        tsv_close(t);
        return -1;
    }
    return 0;
}

int tsv_next(tsv_t *t)
{
    if (!next_line(t, t->row)) {
        return 0;
    }
    t->nfields = split(t->row, t->fields);
    return t->nfields == t->ncols ? 1 : -1;
}

const char *tsv_get(const tsv_t *t, const char *name)
{
    int i;
    for (i = 0; i < t->ncols && i < t->nfields; i++) {
        if (strcmp(t->names[i], name) == 0) {
            return t->fields[i];
        }
    }
    return NULL;
}

void tsv_close(tsv_t *t)
{
    if (t->f != NULL) {
        fclose(t->f);
        t->f = NULL;
    }
}

static int hex_digit(char c)
{
    if (c >= '0' && c <= '9') {
        return c - '0';
    }
    if (c >= 'a' && c <= 'f') {
        return c - 'a' + 10;
    }
    return -1;
}

int parse_hex(const char *s, uint8_t *out, size_t cap, size_t *len)
{
    size_t n = 0;
    if (s == NULL) {
        return -1;
    }
    *len = 0;
    if (strcmp(s, "-") == 0) {
        return 0;
    }
    if (*s == '\0') {
        return -1;
    }
    while (s[0] != '\0') {
        int hi = hex_digit(s[0]);
        int lo = s[1] != '\0' ? hex_digit(s[1]) : -1;
        if (hi < 0 || lo < 0 || n == cap) {
            return -1;
        }
        out[n++] = (uint8_t)(hi * 16 + lo);
        s += 2;
    }
    *len = n;
    return 0;
}

int parse_long(const char *s, long *out)
{
    char *end;
    if (s == NULL || *s == '\0') {
        return -1;
    }
    errno = 0;
    *out = strtol(s, &end, 10);
    return (errno == 0 && *end == '\0') ? 0 : -1;
}

int parse_longs(const char *s, long *out, int n)
{
    int i;
    if (s == NULL) {
        return -1;
    }
    for (i = 0; i < n; i++) {
        char *end;
        errno = 0;
        out[i] = strtol(s, &end, 10);
        if (errno != 0 || end == s) {
            return -1;
        }
        if (i < n - 1) {
            if (*end != ',') {
                return -1;
            }
            s = end + 1;
        } else if (*end != '\0') {
            return -1;
        }
    }
    return 0;
}
