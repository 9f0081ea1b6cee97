/* fuzz_util.h: what the harnesses share: the input as a stream in memory
 * (fmemopen) for the readers that take one, as a file for the loaders that
 * take a path, and the shipped databases, opened once per process (not per
 * input) and kept until exit. */
#ifndef RS_FUZZ_UTIL_H
#define RS_FUZZ_UTIL_H

#include <fcntl.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "db.h"

static char fuzz_dir_path[64];

/* Remove the scratch folder at exit (the file fuzz_csv writes). */
static inline void fuzz_cleanup(void)
{
	char p[200];
	snprintf(p, sizeof p, "%s/in.csv", fuzz_dir_path);
	unlink(p);
	rmdir(fuzz_dir_path);
}

/* A private scratch folder per process, made once. */
static inline const char *fuzz_dir(void)
{
	char *dir = fuzz_dir_path;
	if (!dir[0]) {
		snprintf(dir, sizeof fuzz_dir_path, "/tmp/rs-fuzz-%ld", (long)getpid());
		atexit(fuzz_cleanup);
		if (mkdir(dir, 0700) != 0 && access(dir, W_OK) != 0) {
			perror(dir);
			abort();
		}
	}
	return dir;
}

/* Overwrite the file in place and cut it to size: truncating a written file
 * to zero (fopen "w") makes ext4 flush it to disk on close, which cost most
 * of each run; an unchanged file is left alone. */
static inline void fuzz_write(const char *path, const uint8_t *data, size_t size)
{
	int fd = open(path, O_WRONLY | O_CREAT, 0600);
	if (fd < 0) {
		perror(path);
		abort();
	}
	if ((size && pwrite(fd, data, size, 0) != (ssize_t)size) || ftruncate(fd, (off_t)size) != 0)
		abort();
	close(fd);
}

/* The input as a read-only stream; the caller fcloses it. */
static inline FILE *fuzz_stream(const uint8_t *data, size_t size)
{
	FILE *f = fmemopen((void *)data, size, "r");
	if (!f) {
		perror("fmemopen");
		abort();
	}
	return f;
}

/* The shipped databases (./data, as make fuzz and make test run), opened
 * on the first call. */
static inline struct rs_db *fuzz_db(void)
{
	struct rs_db_paths p = {"data", NULL, NULL, NULL, NULL};
	struct rs_error err;
	struct rs_db *db = rs_db_open(&p, &err);
	if (!db) {
		fprintf(stderr, "fuzz: the shipped databases: %s\n", err.msg);
		abort();
	}
	return db;
}

#endif
