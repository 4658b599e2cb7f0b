#ifndef RELOKI_ENCODE_H
#define RELOKI_ENCODE_H

/* Encoders for every board-to-host message of docs/protocol.md. Each
 * writes one whole frame (sync, length, type, flags 0, seq, time_us,
 * payload, CRC-32) into the caller's buffer and returns its byte count, or
 * 0 when the buffer is too small or a field is out of its bound (a count
 * over its limit, an enumeration code the protocol does not define): then
 * nothing usable was written and the caller keeps its seq for the next
 * frame. A buffer of RELOKI_MAX_FRAME_BYTES holds any frame. Strings are
 * sent as the page says: bytes that are not well-formed UTF-8 become
 * U+FFFD and the text is cut after its last whole character within 255
 * bytes. */

#include "reloki_wire.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Where a frame goes and what its header says. */
typedef struct reloki_frame_out {
    uint8_t *buffer;
    size_t capacity;
    uint16_t seq;     /* +1 per frame this board sends, wrapping at 65535 */
    uint64_t time_us; /* the board's monotonic clock since boot */
} reloki_frame_out;

enum reloki_array_kind { RELOKI_ARRAY_RTA = 0, RELOKI_ARRAY_ORTHOGONAL = 1, RELOKI_ARRAY_CUSTOM = 2 };

typedef struct reloki_board_info {
    uint16_t board_id;
    reloki_text usb_serial;
    uint8_t firmware[3];       /* major, minor, patch */
    uint16_t protocol_version; /* RELOKI_PROTOCOL_VERSION */
    uint8_t array_kind;        /* enum reloki_array_kind */
    float antenna_mm[4][3];    /* A1..A4 (x, y, z) in the board frame */
    uint8_t channel;           /* 5 or 9 */
} reloki_board_info;

typedef struct reloki_antenna_sample {
    int16_t i, q; /* CIR accumulator at the first path */
    float sfd_angle_rad;
    uint16_t fp_index; /* DW1000 FP_INDEX, 10.6 fixed point */
    float fp_power_dbm;
    float rx_power_dbm;
} reloki_antenna_sample;

enum reloki_bearing_status {
    RELOKI_BEARING_OK = 0,
    RELOKI_BEARING_TOO_FEW_ROWS = 1,
    RELOKI_BEARING_RANK_DEFICIENT = 2,
    RELOKI_BEARING_NO_MEASUREMENT = 3
};

typedef struct reloki_rpp_report {
    uint16_t source_id;
    uint16_t rpp_seq;
    uint8_t twr_ok; /* sent as 1 when nonzero */
    float range_m;
    reloki_antenna_sample antennas[4];
    uint8_t board_status; /* enum reloki_bearing_status */
    uint8_t board_mask;   /* bit i: pair i used, pairs (2,1),(3,2),(1,3),(4,1),(4,2),(4,3) */
    float board_az_rad;
    float board_el_rad;
} reloki_rpp_report;

typedef struct reloki_app_message {
    uint16_t source_id;
    uint16_t message_id;
    uint8_t packets;
    const uint8_t *data;
    size_t length; /* at most RELOKI_MAX_APP_DATA_BYTES */
} reloki_app_message;

typedef struct reloki_health {
    uint32_t uptime_s;
    uint32_t rpp_attempts;
    uint32_t fail_init;
    uint32_t fail_data;
    uint32_t fail_ranging;
    uint32_t fail_bearing;
    uint32_t csma_backoffs;
    uint16_t queue_depth;
} reloki_health;

enum reloki_severity { RELOKI_LOG_DEBUG = 0, RELOKI_LOG_INFO = 1, RELOKI_LOG_WARNING = 2, RELOKI_LOG_ERROR = 3 };

typedef struct reloki_log_line {
    uint8_t severity; /* enum reloki_severity */
    reloki_text text;
} reloki_log_line;

typedef struct reloki_param_value {
    uint16_t index;
    uint16_t count; /* parameters in all */
    reloki_text name;
    reloki_value value;
} reloki_param_value;

typedef struct reloki_ack {
    uint8_t request_type;
    uint16_t request_seq; /* the seq of the request frame */
    uint8_t code;         /* enum reloki_ack_code */
    reloki_text detail;
} reloki_ack;

typedef struct reloki_cir_tap {
    int16_t i, q;
} reloki_cir_tap;

typedef struct reloki_cir_reply {
    uint16_t source_id;
    uint16_t rpp_seq;
    uint16_t first_tap;            /* accumulator index of the first tap sent */
    uint8_t count;                 /* taps per antenna, 1..RELOKI_MAX_CIR_TAPS */
    const reloki_cir_tap *taps[4]; /* `count` taps of antenna 1..4 each */
} reloki_cir_reply;

typedef struct reloki_cell_marker {
    uint32_t cell_index;
    float true_range_m;
    float pan_rad;
    float tilt_rad;
    uint16_t readings;
} reloki_cell_marker;

size_t reloki_encode_board_info(const reloki_frame_out *out, const reloki_board_info *message);
size_t reloki_encode_rpp_report(const reloki_frame_out *out, const reloki_rpp_report *message);
size_t reloki_encode_app_message(const reloki_frame_out *out, const reloki_app_message *message);
size_t reloki_encode_health(const reloki_frame_out *out, const reloki_health *message);
size_t reloki_encode_log_line(const reloki_frame_out *out, const reloki_log_line *message);
size_t reloki_encode_param_value(const reloki_frame_out *out, const reloki_param_value *message);
size_t reloki_encode_ack(const reloki_frame_out *out, const reloki_ack *message);
size_t reloki_encode_cir_reply(const reloki_frame_out *out, const reloki_cir_reply *message);
size_t reloki_encode_cell_marker(const reloki_frame_out *out, const reloki_cell_marker *message);

#ifdef __cplusplus
}
#endif

#endif
