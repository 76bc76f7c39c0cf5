/* Test helpers shared by the suites: scratch directories, whole files,
 * and running the program with its output captured. */
#ifndef SWINGOPT_TEST_FILES_H
#define SWINGOPT_TEST_FILES_H

#include <dirent.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

/* A fresh directory /tmp/swingopt_TAG_XXXXXX (NULL on failure). */
static inline char *scratch_dir(char *buf, size_t n, const char *tag)
{
    snprintf(buf, n, "/tmp/swingopt_%s_XXXXXX", tag);
    return mkdtemp(buf);
}

/* Remove a scratch directory and the files in it (one level). */
static inline void scratch_remove(const char *dir)
{
    DIR *d = opendir(dir);
    if (!d) return;
    struct dirent *e;
    char p[4200];
    while ((e = readdir(d))) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
        snprintf(p, sizeof p, "%s/%s", dir, e->d_name);
        remove(p);
    }
    closedir(d);
    rmdir(dir);
}

/* Number of entries in dir whose name contains ".tmp." (-1: no dir). */
static inline int count_temp_files(const char *dir)
{
    DIR *d = opendir(dir);
    if (!d) return -1;
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d)))
        if (strstr(e->d_name, ".tmp.")) n++;
    closedir(d);
    return n;
}

static inline int file_exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}

static inline long file_size(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 ? (long)st.st_size : -1;
}

/* Whole file as a NUL-terminated string (free it), or NULL; *len its
 * length (len may be NULL). */
static inline char *slurp(const char *path, long *len)
{
    FILE *fp = fopen(path, "rb");
    if (!fp) return NULL;
    fseek(fp, 0, SEEK_END);
    long n = ftell(fp);
    fseek(fp, 0, SEEK_SET);
    char *buf = n >= 0 ? malloc((size_t)n + 1) : NULL;
    if (buf && fread(buf, 1, (size_t)n, fp) != (size_t)n) { free(buf); buf = NULL; }
    fclose(fp);
    if (buf) buf[n] = '\0';
    if (len) *len = buf ? n : 0;
    return buf;
}

/* 1 if the file contains needle. */
static inline int file_has(const char *path, const char *needle)
{
    char *t = slurp(path, NULL);
    int found = t && strstr(t, needle) != NULL;
    free(t);
    return found;
}

/* Run the shell command line given by fmt with stdout and stderr going to
 * DIR/stdout and DIR/stderr; its exit status, or -1 if it did not exit. */
static inline int run_in(const char *dir, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static inline int run_in(const char *dir, const char *fmt, ...)
{
    char line[16384];
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(line, sizeof line, fmt, ap);
    va_end(ap);
    if (n < 0 || (size_t)n >= sizeof line - 600) return -1;
    snprintf(line + n, sizeof line - (size_t)n, " >'%s/stdout' 2>'%s/stderr'", dir, dir);
    int st = system(line);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

#endif
