#ifndef RELOKI_PARAMS_H
#define RELOKI_PARAMS_H

/* The board's parameter catalogue as data, generated from the station's
 * schema (model/ParameterSchema.cpp) into reloki_param_table.c, and the
 * checks a board makes before it stores a value. */

#include "reloki_wire.h"

#ifdef __cplusplus
extern "C" {
#endif

enum reloki_param_type { RELOKI_PARAM_INT = 0, RELOKI_PARAM_REAL = 1, RELOKI_PARAM_BOOL = 2, RELOKI_PARAM_ENUM = 3 };

typedef struct reloki_param_spec {
    const char *name; /* dotted, e.g. "pdoa.threshold_deg" */
    uint8_t type;     /* enum reloki_param_type */
    const char *unit; /* of the stored value; "" when unitless */
    /* Inclusive limits and the editor's step, tagged as the value travels:
     * int32 for int and enum (0 .. count - 1), f64 for real, bool 0..1. */
    reloki_value minimum;
    reloki_value maximum;
    reloki_value step;
    const char *const *enum_values; /* enum only: index = wire value */
    uint8_t enum_count;
    reloki_value default_value;
    uint8_t read_only;
    uint8_t reboot_required; /* a new value takes effect after a reboot */
} reloki_param_spec;

/* The catalogue, in the order the board lists it (param_value index). */
extern const reloki_param_spec reloki_param_table[];
extern const uint16_t reloki_param_count;
/* ParameterSchema::kVersion the table was generated from. */
extern const int32_t reloki_param_schema_version;

/* The index of the parameter named by `length` bytes at `name`, or -1. */
int reloki_param_find(const char *name, size_t length);

/* The ack code a param_set of `value` to the parameter at `index` (-1:
 * unknown) earns, in the station's order: 1 unknown parameter, 4
 * read-only, 3 wrong type, 2 out of range (a real that is not finite
 * too), 0 ok. Compares reals by bit pattern: no float arithmetic. */
uint8_t reloki_param_validate_set(int index, const reloki_value *value);

/* The same check without the read-only refusal, for a board loading its
 * defaults or its flash. */
uint8_t reloki_param_validate_value(const reloki_param_spec *spec, const reloki_value *value);

#ifdef __cplusplus
}
#endif

#endif
