#include "reloki_params.h"

#include "reloki_bits.h"

#define F64_SIGN 0x8000000000000000u
#define F64_EXPONENT 0x7FF0000000000000u

static uint64_t f64_bits_of(double v)
{
    reloki_f64_bits u;
    u.value = v;
    return u.bits;
}

/* Maps an IEEE 754 double's bits onto an unsigned key that orders as the
 * numbers do (negatives reversed below the positives, -0 as +0), so a
 * range check needs integer compares only. */
static uint64_t order_key(uint64_t bits)
{
    if (bits == F64_SIGN)
        bits = 0;
    return (bits & F64_SIGN) ? ~bits : (bits | F64_SIGN);
}

static int is_finite(uint64_t bits) { return (bits & F64_EXPONENT) != F64_EXPONENT; }

static uint8_t wire_tag(const reloki_param_spec *spec)
{
    switch (spec->type) {
    case RELOKI_PARAM_REAL:
        return RELOKI_VALUE_F64;
    case RELOKI_PARAM_BOOL:
        return RELOKI_VALUE_BOOL;
    default:
        return RELOKI_VALUE_I32;
    }
}

int reloki_param_find(const char *name, size_t length)
{
    uint16_t index;
    for (index = 0; index < reloki_param_count; ++index) {
        const char *candidate = reloki_param_table[index].name;
        size_t n = 0;
        while (n < length && candidate[n] != '\0' && candidate[n] == name[n])
            ++n;
        if (n == length && candidate[n] == '\0')
            return index;
    }
    return -1;
}

uint8_t reloki_param_validate_value(const reloki_param_spec *spec, const reloki_value *value)
{
    if (value->tag != wire_tag(spec))
        return RELOKI_ACK_WRONG_TYPE;
    switch (spec->type) {
    case RELOKI_PARAM_BOOL:
        return value->as.boolean <= 1 ? RELOKI_ACK_OK : RELOKI_ACK_OUT_OF_RANGE;
    case RELOKI_PARAM_REAL: {
        const uint64_t bits = f64_bits_of(value->as.f64);
        const uint64_t key = order_key(bits);
        if (!is_finite(bits) || key < order_key(f64_bits_of(spec->minimum.as.f64)) ||
            key > order_key(f64_bits_of(spec->maximum.as.f64)))
            return RELOKI_ACK_OUT_OF_RANGE;
        return RELOKI_ACK_OK;
    }
    default: /* int and enum: int32 limits */
        if (value->as.i32 < spec->minimum.as.i32 || value->as.i32 > spec->maximum.as.i32)
            return RELOKI_ACK_OUT_OF_RANGE;
        return RELOKI_ACK_OK;
    }
}

uint8_t reloki_param_validate_set(int index, const reloki_value *value)
{
    const reloki_param_spec *spec;
    if (index < 0 || index >= (int)reloki_param_count)
        return RELOKI_ACK_UNKNOWN_PARAMETER;
    spec = &reloki_param_table[index];
    if (spec->read_only)
        return RELOKI_ACK_READ_ONLY;
    return reloki_param_validate_value(spec, value);
}
