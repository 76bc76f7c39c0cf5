/* Ipopt options files as Ipopt reads them (so_colloc_read_ipopt_options in
 * collocate_internal.h): what `--ipopt-options FILE` checks and what the
 * report lists. */
#include "collocate_internal.h"

#include <ctype.h>
#include <errno.h>
#include <stdio.h>
#include <string.h>

/* One token of an Ipopt options file into tok (at most 63 characters):
 * returns 1 with a token, 0 at the end of the file, -1 when too long. */
static int next_token(FILE *f, int *line, char tok[64])
{
    int ch, len = 0;
    for (;;) {
        ch = getc(f);
        if (ch == EOF) return 0;
        if (ch == '\n') (*line)++;
        else if (ch == '#') {
            while ((ch = getc(f)) != EOF && ch != '\n') {}
            if (ch == EOF) return 0;
            (*line)++;
        } else if (!isspace(ch)) break;
    }
    int quoted = ch == '"';
    if (!quoted) tok[len++] = (char)ch;
    while ((ch = getc(f)) != EOF) {
        if (quoted ? ch == '"' : isspace(ch)) break;
        if (len == 63) return -1;
        tok[len++] = (char)ch;
    }
    if (ch == '\n') ungetc(ch, f);
    tok[len] = '\0';
    return 1;
}

int so_colloc_read_ipopt_options(const char *path, char (*opt)[2][64], int max, int *n, so_error *err)
{
    *n = 0;
    FILE *f = fopen(path, "r");
    if (!f) return so_error_set(err, SO_EINPUT, "%s: cannot open the Ipopt options file: %s", path, strerror(errno));
    int line = 1, rc = SO_OK;
    char tok[2][64];
    for (;;) {
        int name_line = line;
        int k = next_token(f, &line, tok[0]);
        if (k == 0) break;
        if (k > 0) {
            name_line = line;
            k = next_token(f, &line, tok[1]);
        }
        if (k < 0) {
            rc = so_error_at(err, SO_EINPUT, path, line, "token longer than 63 characters");
            break;
        }
        if (k == 0) {
            rc = so_error_at(err, SO_EINPUT, path, name_line, "option '%s' has no value", tok[0]);
            break;
        }
        if (*n == max) {
            rc = so_error_at(err, SO_EINPUT, path, name_line, "more than %d options", max);
            break;
        }
        memcpy(opt[(*n)++], tok, sizeof tok);
    }
    if (!rc && ferror(f)) rc = so_error_set(err, SO_EINPUT, "%s: read error: %s", path, strerror(errno));
    fclose(f);
    return rc;
}
