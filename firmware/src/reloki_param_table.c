/* The board's parameter catalogue, generated from model/ParameterSchema.cpp by
 * firmware/gen/param_table_main.cpp. Do not edit: regenerate with
 *   build/dev/firmware/gen/reloki-param-table > firmware/src/reloki_param_table.c
 * (tests/firmware fails while this file differs from what it prints). */
#include "reloki_params.h"

#define I32(v) {RELOKI_VALUE_I32, {.i32 = (v)}}
#define F64(v) {RELOKI_VALUE_F64, {.f64 = (v)}}
#define BOOL(v) {RELOKI_VALUE_BOOL, {.boolean = (v)}}

static const char *const radio_channel_values[] = {"5", "9"};
static const char *const radio_prf_mhz_values[] = {"16", "64"};
static const char *const radio_data_rate_values[] = {"110k", "850k", "6.8M"};
static const char *const radio_preamble_length_values[] = {"64", "128", "256", "512", "1024", "1536", "2048", "4096"};
static const char *const array_kind_values[] = {"rta", "orthogonal", "custom"};
static const char *const array_tx_antenna_values[] = {"A1", "A2", "A3", "A4"};
static const char *const pdoa_incidence_model_values[] = {"exact", "paper"};

/* name, type, unit, minimum, maximum, step, enum values, enum count, default, read-only,
 * reboot required */
const reloki_param_spec reloki_param_table[] = {
    {"board.node_id", RELOKI_PARAM_INT, "", I32(1), I32(65534), I32(1), 0, 0, I32(1), 0, 1},
    {"board.schema_version", RELOKI_PARAM_INT, "", I32(1), I32(1), I32(1), 0, 0, I32(1), 1, 0},
    {"board.health_interval_ms", RELOKI_PARAM_INT, "ms", I32(100), I32(10000), I32(100), 0, 0, I32(1000), 0, 0},
    {"radio.channel", RELOKI_PARAM_ENUM, "", I32(0), I32(1), I32(1), radio_channel_values, 2, I32(0), 0, 1},
    {"radio.prf_mhz", RELOKI_PARAM_ENUM, "", I32(0), I32(1), I32(1), radio_prf_mhz_values, 2, I32(1), 0, 1},
    {"radio.data_rate", RELOKI_PARAM_ENUM, "", I32(0), I32(2), I32(1), radio_data_rate_values, 3, I32(2), 0, 1},
    {"radio.preamble_length", RELOKI_PARAM_ENUM, "", I32(0), I32(7), I32(1), radio_preamble_length_values, 8, I32(1), 0, 1},
    {"array.kind", RELOKI_PARAM_ENUM, "", I32(0), I32(2), I32(1), array_kind_values, 3, I32(0), 0, 0},
    {"array.spacing_factor", RELOKI_PARAM_REAL, "", F64(0.5), F64(1.5), F64(0.01), 0, 0, F64(0.95), 0, 0},
    {"array.a1_x_mm", RELOKI_PARAM_REAL, "mm", F64(-200.0), F64(200.0), F64(0.1), 0, 0, F64(12.668808055269478), 0, 0},
    {"array.a1_y_mm", RELOKI_PARAM_REAL, "mm", F64(-200.0), F64(200.0), F64(0.1), 0, 0, F64(0.0), 0, 0},
    {"array.a1_z_mm", RELOKI_PARAM_REAL, "mm", F64(-200.0), F64(200.0), F64(0.1), 0, 0, F64(-4.479100042715903), 0, 0},
    {"array.a2_x_mm", RELOKI_PARAM_REAL, "mm", F64(-200.0), F64(200.0), F64(0.1), 0, 0, F64(-6.334404027634739), 0, 0},
    {"array.a2_y_mm", RELOKI_PARAM_REAL, "mm", F64(-200.0), F64(200.0), F64(0.1), 0, 0, F64(10.971509611532298), 0, 0},
    {"array.a2_z_mm", RELOKI_PARAM_REAL, "mm", F64(-200.0), F64(200.0), F64(0.1), 0, 0, F64(-4.479100042715903), 0, 0},
    {"array.a3_x_mm", RELOKI_PARAM_REAL, "mm", F64(-200.0), F64(200.0), F64(0.1), 0, 0, F64(-6.334404027634739), 0, 0},
    {"array.a3_y_mm", RELOKI_PARAM_REAL, "mm", F64(-200.0), F64(200.0), F64(0.1), 0, 0, F64(-10.971509611532298), 0, 0},
    {"array.a3_z_mm", RELOKI_PARAM_REAL, "mm", F64(-200.0), F64(200.0), F64(0.1), 0, 0, F64(-4.479100042715903), 0, 0},
    {"array.a4_x_mm", RELOKI_PARAM_REAL, "mm", F64(-200.0), F64(200.0), F64(0.1), 0, 0, F64(0.0), 0, 0},
    {"array.a4_y_mm", RELOKI_PARAM_REAL, "mm", F64(-200.0), F64(200.0), F64(0.1), 0, 0, F64(0.0), 0, 0},
    {"array.a4_z_mm", RELOKI_PARAM_REAL, "mm", F64(-200.0), F64(200.0), F64(0.1), 0, 0, F64(13.437300128147706), 0, 0},
    {"array.tx_antenna", RELOKI_PARAM_ENUM, "", I32(0), I32(3), I32(1), array_tx_antenna_values, 4, I32(3), 0, 0},
    {"pdoa.threshold_deg", RELOKI_PARAM_REAL, "deg", F64(90.0), F64(180.0), F64(1.0), 0, 0, F64(165.0), 0, 0},
    {"pdoa.bias_21_deg", RELOKI_PARAM_REAL, "deg", F64(-180.0), F64(180.0), F64(0.1), 0, 0, F64(0.0), 0, 0},
    {"pdoa.bias_32_deg", RELOKI_PARAM_REAL, "deg", F64(-180.0), F64(180.0), F64(0.1), 0, 0, F64(0.0), 0, 0},
    {"pdoa.bias_13_deg", RELOKI_PARAM_REAL, "deg", F64(-180.0), F64(180.0), F64(0.1), 0, 0, F64(0.0), 0, 0},
    {"pdoa.bias_41_deg", RELOKI_PARAM_REAL, "deg", F64(-180.0), F64(180.0), F64(0.1), 0, 0, F64(0.0), 0, 0},
    {"pdoa.bias_42_deg", RELOKI_PARAM_REAL, "deg", F64(-180.0), F64(180.0), F64(0.1), 0, 0, F64(0.0), 0, 0},
    {"pdoa.bias_43_deg", RELOKI_PARAM_REAL, "deg", F64(-180.0), F64(180.0), F64(0.1), 0, 0, F64(0.0), 0, 0},
    {"pdoa.incidence_model", RELOKI_PARAM_ENUM, "", I32(0), I32(1), I32(1), pdoa_incidence_model_values, 2, I32(0), 0, 0},
    {"pdoa.sfd_correction", RELOKI_PARAM_BOOL, "", BOOL(0), BOOL(1), BOOL(1), 0, 0, BOOL(1), 0, 0},
    {"twr.antenna_delay", RELOKI_PARAM_INT, "dtu", I32(0), I32(65535), I32(1), 0, 0, I32(16436), 0, 0},
    {"twr.range_offset_m", RELOKI_PARAM_REAL, "m", F64(-2.0), F64(2.0), F64(0.01), 0, 0, F64(0.0), 0, 0},
    {"rpp.packet_size_bytes", RELOKI_PARAM_INT, "bytes", I32(16), I32(120), I32(1), 0, 0, I32(120), 0, 0},
    {"rpp.timeout_ms", RELOKI_PARAM_INT, "ms", I32(5), I32(1000), I32(1), 0, 0, I32(50), 0, 0},
    {"csma.backoff_min_ms", RELOKI_PARAM_INT, "ms", I32(0), I32(100), I32(1), 0, 0, I32(2), 0, 0},
    {"csma.backoff_max_ms", RELOKI_PARAM_INT, "ms", I32(1), I32(200), I32(1), 0, 0, I32(12), 0, 0},
    {"report.raw_iq", RELOKI_PARAM_BOOL, "", BOOL(0), BOOL(1), BOOL(1), 0, 0, BOOL(1), 0, 0},
    {"report.cir_snapshots", RELOKI_PARAM_BOOL, "", BOOL(0), BOOL(1), BOOL(1), 0, 0, BOOL(1), 0, 0},
    {"filter.lowpass_alpha", RELOKI_PARAM_REAL, "", F64(0.01), F64(1.0), F64(0.01), 0, 0, F64(1.0), 0, 0},
};

const uint16_t reloki_param_count = 40;
const int32_t reloki_param_schema_version = 1;
