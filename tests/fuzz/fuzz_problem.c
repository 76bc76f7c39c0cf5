/* libFuzzer target: the problem-file reader (src/problem/ptext.c:
 * so_ptext_parse, inih underneath) and ${NAME} substitution of its values.
 * Properties checked on every input:
 *   - no crash, leak or undefined behaviour (ASan/UBSan);
 *   - a rejected file gets SO_EINPUT (SO_ENUMERIC: out of memory) and a
 *     message that names the file;
 *   - every accepted entry has a section, a line number within the
 *     file, and can be found again with so_ptext_find. */
#include "problem/problem_internal.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define NAME "fuzz.ini"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text = malloc(size + 1);
    if (!text) return 0;
    memcpy(text, data, size);
    text[size] = '\0';
    int lines = 1;
    /* a line ends at LF, CR LF or a lone CR */
    for (size_t i = 0; i < size; i++)
        lines += data[i] == '\n' || (data[i] == '\r' && (i + 1 == size || data[i + 1] != '\n'));
    so_ptext t;
    memset(&t, 0, sizeof t);
    so_error err = {0};
    int rc = so_ptext_parse(&t, text, NAME, &err);
    if (rc) {
        if ((err.code != SO_EINPUT && err.code != SO_ENUMERIC) || !strstr(err.msg, NAME)) {
            fprintf(stderr, "rejected without a proper message: code %d, '%s'\n", err.code, err.msg);
            abort();
        }
    } else {
        static const char *const names[] = {"mass", "foot", "x"};
        static const char *const values[] = {"75", "0.5", "${x}"};
        so_vars v = {3, names, values};
        for (int i = 0; i < t.n; i++) {
            const so_entry *e = &t.e[i];
            /* an empty key (":value", inih takes ":" like "=") is left to the
             * problem layer, which reports it as an unknown key */
            if (!e->section[0] || e->line < 1 || e->line > lines) abort();
            if (so_ptext_find(&t, e->section, e->key) != e) abort();
            char out[SO_VALUE_MAX];
            so_error e2 = {0};
            int used[3] = {0};
            if (so_subst(e->value, &v, out, sizeof out, NAME, e->line, used, &e2) &&
                (e2.code != SO_EINPUT || !strstr(e2.msg, NAME)))
                abort();
        }
    }
    so_ptext_free(&t);
    free(text);
    return 0;
}
