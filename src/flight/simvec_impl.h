/* simvec_impl.h: compiled vector operations for sim.c's CVODE vectors
 * (private to the flight layer; not installed).
 *
 * The Debian build of SUNDIALS 6.4 ships its serial N_Vector unoptimised
 * (-O0: every element through the stack), and CVODE spends a third of a
 * closed-loop run there on 20-element vectors. simvec_install() replaces
 * the standard operations of a serial vector with the same arithmetic
 * compiled with the project's flags: the same special cases (z = x + y,
 * z = a x - y, z = c (x - y), ...) and the same order of operations, so
 * that every result is the same to the bit (tests/test_sim.c checks each
 * against the library's own). The fused and vector-array operations stay
 * unset, as in N_VNew_Serial: CVODE then composes them from these.
 * Vectors cloned from v (CVODE's own) inherit the operations.
 */
#ifndef RS_SIMVEC_IMPL_H
#define RS_SIMVEC_IMPL_H

#include <nvector/nvector_serial.h>

void simvec_install(N_Vector v);

#endif
