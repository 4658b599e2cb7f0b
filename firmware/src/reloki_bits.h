#ifndef RELOKI_BITS_H
#define RELOKI_BITS_H

/* Reals by bit pattern: f32 and f64 fields cross the wire and are compared
 * through these unions, so no float arithmetic and no soft-float helper is
 * ever needed. Internal to the library. */

#include <stdint.h>

typedef union reloki_f32_bits {
    float value;
    uint32_t bits;
} reloki_f32_bits;

typedef union reloki_f64_bits {
    double value;
    uint64_t bits;
} reloki_f64_bits;

#endif
