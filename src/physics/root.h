/* root.h: bracketed scalar root finding (Brent's method, as in Brent 1973,
 * "Algorithms for Minimization without Derivatives", ch. 4). */
#ifndef RS_ROOT_H
#define RS_ROOT_H

#include "error.h"

typedef double (*root_fn)(double x, void *ctx);

/* A root of f in [a, b], where f(a) and f(b) differ in sign (fa, fb given).
 * Stops when the bracket is below xtol + rtol |x|. RS_EINVAL when not
 * bracketed, RS_ESOLVE after maxit iterations (x holds the best point). */
enum rs_status root_brent(root_fn f, void *ctx, double a, double b, double fa, double fb,
			  double xtol, double rtol, int maxit, double *x);

#endif
