/* Problem-file entries read with inih, with the line of every entry (inih's
 * handler does not get it, so the reader counts the lines it hands over),
 * and ${NAME} substitution. */
#include "problem_internal.h"

#include <ini.h>

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct reader_state {
    const char *text;
    size_t len;            /* bytes of text (a NUL inside is a bad byte) */
    size_t pos;
    int line;              /* lines handed to inih so far */
    int too_long;          /* line number of an over-long line, or 0 */
    int maxlen;            /* longest line inih takes */
    int bad_byte;          /* line number of a NUL or control byte, or 0 */
    so_section *sec;       /* the [section] headers seen, as inih will read them */
    int nsec, capsec, nomem;
} reader_state;

typedef struct parse_state {
    reader_state rd;
    so_ptext *t;
    so_entry *fresh;       /* this file's entries */
    int n, cap;
    const char *file;
    so_error *err;
    int failed;
} parse_state;

/* fgets-like over the text; a line ends at LF, CR LF or a lone CR (old Mac
 * files), handed over with a '\n'.  A line that does not fit (no line end,
 * not at the end) is an error, since inih would read its rest as a new
 * line. */
/* A line that inih reads as a section header: '[' after blanks, the name
 * up to the first ']' (no inline comment before it).  An indented header
 * after a key would be inih's continuation of that key's value, which the
 * handler refuses ("given twice"), so it needs no case here. */
static void note_section(reader_state *r, const char *line)
{
    const char *s = line;
    if (r->line == 1 && !strncmp(s, "\xef\xbb\xbf", 3)) s += 3; /* inih skips a byte-order mark */
    while (*s == ' ' || *s == '\t') s++;
    if (*s != '[') return;
    const char *end = s + 1;
    for (; *end && *end != ']'; end++)
        if (*end == ';' && (end[-1] == ' ' || end[-1] == '\t')) return; /* inih: not a header */
    if (*end != ']') return;
    if (r->nsec == r->capsec) {
        int nc = r->capsec ? 2 * r->capsec : 8;
        so_section *ns = realloc(r->sec, (size_t)nc * sizeof *ns);
        if (!ns) {
            r->nomem = 1;
            return;
        }
        r->sec = ns;
        r->capsec = nc;
    }
    so_section *h = &r->sec[r->nsec++];
    memset(h, 0, sizeof *h);
    size_t n = (size_t)(end - s - 1);
    if (n >= sizeof h->name) n = sizeof h->name - 1;
    memcpy(h->name, s + 1, n);
    h->line = r->line;
}

static char *reader(char *str, int num, void *stream)
{
    reader_state *r = stream;
    if (r->too_long || r->bad_byte || r->pos >= r->len) return NULL;
    int i = 0, ended = 0;
    while (i < num - 1 && r->pos < r->len) {
        unsigned char ch = (unsigned char)r->text[r->pos++];
        if (ch == '\r') {
            if (r->pos < r->len && r->text[r->pos] == '\n') r->pos++;
            ch = '\n';
        }
        if (ch == 0 || (ch < 32 && ch != '\n' && ch != '\t')) {
            r->bad_byte = r->line + 1;
            return NULL;
        }
        str[i++] = (char)ch;
        if (ch == '\n') {
            ended = 1;
            break;
        }
    }
    str[i] = '\0';
    r->line++;
    r->maxlen = num - 2;
    if (!ended && r->pos < r->len) {
        r->too_long = r->line;
        return NULL;
    }
    note_section(r, str);
    return str;
}

static int handler(void *user, const char *section, const char *name, const char *value)
{
    parse_state *ps = user;
    if (ps->failed) return 0;
    int line = ps->rd.line;
    if (strlen(section) >= sizeof ps->fresh->section || strlen(name) >= sizeof ps->fresh->key ||
        strlen(value) >= sizeof ps->fresh->value) {
        so_error_at(ps->err, SO_EINPUT, ps->file, line, "section, key or value too long");
        ps->failed = 1;
        return 0;
    }
    if (!section[0]) {
        so_error_at(ps->err, SO_EINPUT, ps->file, line,
                    "'%s' comes before any [section] (start with [problem])", name);
        ps->failed = 1;
        return 0;
    }
    for (int i = 0; i < ps->n; i++)
        if (!strcmp(ps->fresh[i].section, section) && !strcmp(ps->fresh[i].key, name)) {
            so_error_at(ps->err, SO_EINPUT, ps->file, line,
                        "[%s] %s given twice (first on line %d; an indented line continues "
                        "the previous value in INI files)", section, name, ps->fresh[i].line);
            ps->failed = 1;
            return 0;
        }
    if (ps->n == ps->cap) {
        int nc = ps->cap ? 2 * ps->cap : 32;
        so_entry *ne = realloc(ps->fresh, (size_t)nc * sizeof *ne);
        if (!ne) {
            so_error_set(ps->err, SO_EENV, "out of memory");
            ps->failed = 1;
            return 0;
        }
        ps->fresh = ne;
        ps->cap = nc;
    }
    so_entry *e = &ps->fresh[ps->n++];
    memset(e, 0, sizeof *e);
    snprintf(e->section, sizeof e->section, "%s", section);
    snprintf(e->key, sizeof e->key, "%s", name);
    snprintf(e->value, sizeof e->value, "%s", value);
    e->file = ps->file;
    e->line = line;
    return 1;
}

static int add_entry(so_ptext *t, const so_entry *src, so_error *err)
{
    for (int i = 0; i < t->n; i++)
        if (!strcmp(t->e[i].section, src->section) && !strcmp(t->e[i].key, src->key)) {
            t->e[i] = *src;
            return SO_OK;
        }
    if (t->n == t->cap) {
        int nc = t->cap ? 2 * t->cap : 32;
        so_entry *ne = realloc(t->e, (size_t)nc * sizeof *ne);
        if (!ne) return so_error_set(err, SO_EENV, "out of memory");
        t->e = ne;
        t->cap = nc;
    }
    t->e[t->n++] = *src;
    return SO_OK;
}

static const char *keep_name(so_ptext *t, const char *name)
{
    for (int i = 0; i < t->nfiles; i++)
        if (!strcmp(t->files[i], name)) return t->files[i];
    if (t->nfiles == (int)(sizeof t->files / sizeof t->files[0])) return "(problem file)";
    char *c = strdup(name);
    if (!c) return "(problem file)";
    t->files[t->nfiles++] = c;
    return c;
}

static int parse_common(so_ptext *t, reader_state rd, const char *name, so_error *err)
{
    parse_state ps;
    memset(&ps, 0, sizeof ps);
    ps.rd = rd;
    ps.t = t;
    ps.file = keep_name(t, name);
    ps.err = err;
    int r = ini_parse_stream(reader, &ps.rd, handler, &ps);
    int rc = SO_OK;
    if (ps.failed) {
        rc = err ? err->code : SO_EINPUT;
        if (!rc) rc = SO_EINPUT;
    } else if (ps.rd.bad_byte) {
        rc = so_error_at(err, SO_EINPUT, ps.file, ps.rd.bad_byte,
                         "NUL or control byte: not a text problem file");
    } else if (ps.rd.too_long) {
        rc = so_error_at(err, SO_EINPUT, ps.file, ps.rd.too_long,
                         "line longer than %d characters (inih's limit)", ps.rd.maxlen);
    } else if (r > 0) {
        rc = so_error_at(err, SO_EINPUT, ps.file, r,
                         "not an INI line (expected [section], key = value or a comment)");
    } else if (r < 0) {
        rc = so_error_set(err, SO_EINPUT, "%s: cannot read", ps.file);
    } else if (ps.rd.nomem) {
        rc = so_error_set(err, SO_EENV, "out of memory");
    }
    for (int i = 0; !rc && i < ps.n; i++) rc = add_entry(t, &ps.fresh[i], err);
    if (!rc && ps.rd.nsec) { /* the headers, for so_ptext's check of sections */
        so_section *ns = realloc(t->sec, (size_t)(t->nsec + ps.rd.nsec) * sizeof *ns);
        if (!ns) {
            rc = so_error_set(err, SO_EENV, "out of memory");
        } else {
            t->sec = ns;
            for (int i = 0; i < ps.rd.nsec; i++) {
                ps.rd.sec[i].file = ps.file;
                t->sec[t->nsec++] = ps.rd.sec[i];
            }
            t->capsec = t->nsec;
        }
    }
    free(ps.rd.sec);
    free(ps.fresh);
    return rc;
}

int so_ptext_read(so_ptext *t, const char *path, so_error *err)
{
    char *text = NULL;
    size_t len = 0;
    int rc = so_read_file(path, so_input_limit(SO_INPUT_PROBLEM), &text, &len, err);
    if (rc) return rc;
    reader_state rd = {0};
    rd.text = text;
    rd.len = len;
    rc = parse_common(t, rd, path, err);
    free(text);
    return rc;
}

int so_ptext_parse(so_ptext *t, const char *text, const char *name, so_error *err)
{
    reader_state rd = {0};
    rd.text = text;
    rd.len = strlen(text);
    return parse_common(t, rd, name, err);
}

int so_ptext_override(so_ptext *t, const char *a, so_error *err)
{
    const char *dot = strchr(a, '.'), *eq = strchr(a, '=');
    if (!dot || !eq || dot > eq || dot == a || eq == dot + 1)
        return so_error_set(err, SO_EINPUT, "--set '%s': expected SECTION.KEY=VALUE", a);
    so_entry e;
    memset(&e, 0, sizeof e);
    size_t ls = (size_t)(dot - a), lk = (size_t)(eq - dot - 1);
    if (ls >= sizeof e.section || lk >= sizeof e.key || strlen(eq + 1) >= sizeof e.value)
        return so_error_set(err, SO_EINPUT, "--set '%s': too long", a);
    memcpy(e.section, a, ls);
    memcpy(e.key, dot + 1, lk);
    /* trim spaces around key and value */
    char *k = e.key;
    while (*k == ' ') memmove(k, k + 1, strlen(k));
    for (size_t n = strlen(k); n && k[n - 1] == ' '; n--) k[n - 1] = '\0';
    const char *v = eq + 1;
    while (*v == ' ') v++;
    snprintf(e.value, sizeof e.value, "%s", v);
    for (size_t n = strlen(e.value); n && e.value[n - 1] == ' '; n--) e.value[n - 1] = '\0';
    e.file = keep_name(t, "--set");
    e.line = 0;
    /* an override replaces the file's entry; a second override of the same
     * entry would replace the first silently */
    const so_entry *old = so_ptext_find(t, e.section, e.key);
    if (old && old->line == 0 && old->file == e.file)
        return so_error_set(err, SO_EINPUT, "--set %s.%s given twice ('%s' and '%s'): give it once",
                            e.section, e.key, old->value, e.value);
    return add_entry(t, &e, err);
}

const so_entry *so_ptext_find(const so_ptext *t, const char *section, const char *key)
{
    for (int i = 0; i < t->n; i++)
        if (!strcmp(t->e[i].section, section) && !strcmp(t->e[i].key, key)) return &t->e[i];
    return NULL;
}

void so_ptext_remove_section(so_ptext *t, const char *section)
{
    int j = 0;
    for (int i = 0; i < t->n; i++)
        if (strcmp(t->e[i].section, section)) t->e[j++] = t->e[i];
    t->n = j;
}

void so_ptext_free(so_ptext *t)
{
    free(t->e);
    free(t->sec);
    for (int i = 0; i < t->nfiles; i++) free(t->files[i]);
    memset(t, 0, sizeof *t);
}

/* ---- substitution ----------------------------------------------------------- */

int so_has_ref(const char *s)
{
    return strstr(s, "${") != NULL;
}

int so_subst(const char *in, const so_vars *v, char *out, size_t n, const char *file, int line,
             int *used, so_error *err)
{
    size_t j = 0;
    for (const char *p = in; *p;) {
        if (p[0] == '$' && p[1] == '{') {
            const char *end = strchr(p + 2, '}');
            if (!end) return so_error_at(err, SO_EINPUT, file, line, "'${' without a closing '}'");
            size_t len = (size_t)(end - p - 2);
            int k = -1;
            for (int i = 0; v && i < v->n; i++)
                if (strlen(v->name[i]) == len && !strncmp(v->name[i], p + 2, len)) k = i;
            if (k < 0)
                return so_error_at(err, SO_EINPUT, file, line,
                                   "${%.*s}: no such sweep parameter%s", (int)len, p + 2,
                                   v && v->n ? "" : " (this is not a sweep)");
            if (used) used[k] = 1;
            size_t lv = strlen(v->value[k]);
            if (j + lv >= n) return so_error_at(err, SO_EINPUT, file, line, "value too long");
            memcpy(out + j, v->value[k], lv);
            j += lv;
            p = end + 1;
            continue;
        }
        if (j + 1 >= n) return so_error_at(err, SO_EINPUT, file, line, "value too long");
        out[j++] = *p++;
    }
    out[j] = '\0';
    return SO_OK;
}
