/* accuracy.h: the measured error band of the drive model, shown next to
 * every figure a builder acts on (hover power and current, flight time,
 * full-throttle thrust).
 *
 * The band comes from `rotorsizer validate stand` (validate_stand.h), the
 * whole drive against the maker test stands, and is shipped as
 * data/validation/kde/accuracy.csv (written by `validate stand --write`;
 * a test checks that the file equals what the program computes). The
 * figures shown are the leave-one-out ones, the honest error on parts the
 * fit has not seen:
 *   power:  electric power at a given thrust, (b) of validate stand; it is
 *           the error of hover power and current, and flight time errs by
 *           about -power / (1 + power);
 *   thrust: thrust at full throttle, (a) on the 100 % rows.
 */
#ifndef RS_ACCURACY_H
#define RS_ACCURACY_H

#include <stdbool.h>
#include <stddef.h>

#include "error.h"

#define ACCURACY_FILE "validation/kde/accuracy.csv" /* under the data folder */

struct rs_accuracy {
	bool known;                    /* false: no file, nothing to claim */
	double power_rms, power_mean;  /* fractions, leave-one-out */
	double thrust_rms, thrust_mean;
	size_t rows, tables;           /* the stand rows and tables behind them */
	char source[160];
};

/* Read the file (a missing file is not an error: known = false). */
enum rs_status accuracy_load(const char *path, struct rs_accuracy *out, struct rs_error *err);

/* "power -2 % mean, 5 % RMS" style text of a pair of fractions. */
void accuracy_band(double mean, double rms, char *buf, size_t n);

#endif
