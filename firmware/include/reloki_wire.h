#ifndef RELOKI_WIRE_H
#define RELOKI_WIRE_H

/* The ReLoki board protocol's frame, message types, parameter values and
 * strings (docs/protocol.md), shared by the encoder, the request parser and
 * the parameter catalogue. C99, no heap, no stdio. */

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define RELOKI_PROTOCOL_VERSION 0x0100u

#define RELOKI_SYNC0 0xA5u
#define RELOKI_SYNC1 0x5Au
#define RELOKI_HEADER_BYTES 16u
#define RELOKI_CRC_BYTES 4u
#define RELOKI_MAX_PAYLOAD_BYTES 1024u
#define RELOKI_MAX_FRAME_BYTES (RELOKI_HEADER_BYTES + RELOKI_MAX_PAYLOAD_BYTES + RELOKI_CRC_BYTES)

/* The longest string a str field carries, in bytes of UTF-8. */
#define RELOKI_MAX_STRING_BYTES 255u
/* app_message data: 8 radio packets of 120 bytes. */
#define RELOKI_MAX_APP_DATA_BYTES 960u
/* cir_reply taps per antenna: 7 + 16 x 63 = 1015 bytes still fit a frame. */
#define RELOKI_MAX_CIR_TAPS 63u

enum reloki_message_type {
    RELOKI_MSG_BOARD_INFO = 0x01,
    RELOKI_MSG_RPP_REPORT = 0x02,
    RELOKI_MSG_APP_MESSAGE = 0x03,
    RELOKI_MSG_HEALTH = 0x04,
    RELOKI_MSG_LOG_LINE = 0x05,
    RELOKI_MSG_BOARD_INFO_REQUEST = 0x06,
    RELOKI_MSG_PARAM_LIST_REQUEST = 0x10,
    RELOKI_MSG_PARAM_GET = 0x11,
    RELOKI_MSG_PARAM_SET = 0x12,
    RELOKI_MSG_PARAM_VALUE = 0x13,
    RELOKI_MSG_PARAM_SAVE = 0x14,
    RELOKI_MSG_PARAM_RESET = 0x15,
    RELOKI_MSG_REBOOT = 0x16,
    RELOKI_MSG_ACK = 0x17,
    RELOKI_MSG_CIR_REQUEST = 0x20,
    RELOKI_MSG_CIR_REPLY = 0x21,
    RELOKI_MSG_CELL_MARKER = 0x30
};

enum reloki_ack_code {
    RELOKI_ACK_OK = 0,
    RELOKI_ACK_UNKNOWN_PARAMETER = 1,
    RELOKI_ACK_OUT_OF_RANGE = 2,
    RELOKI_ACK_WRONG_TYPE = 3,
    RELOKI_ACK_READ_ONLY = 4,
    RELOKI_ACK_FLASH_ERROR = 5,
    RELOKI_ACK_BUSY = 6,
    RELOKI_ACK_BAD_REQUEST = 7
};

/* The tag in front of a parameter value on the wire. */
enum reloki_value_tag { RELOKI_VALUE_I32 = 0, RELOKI_VALUE_F64 = 1, RELOKI_VALUE_BOOL = 2 };

/* A parameter value: integer (and enum index), real or boolean. */
typedef struct reloki_value {
    uint8_t tag; /* enum reloki_value_tag */
    union {
        int32_t i32;
        double f64;
        uint8_t boolean; /* 0 or 1 */
    } as;
} reloki_value;

/* A string by pointer and byte count: it may hold any bytes; the encoder
 * sends it as the page's rule says (valid UTF-8 within 255 bytes). */
typedef struct reloki_text {
    const char *bytes;
    size_t length;
} reloki_text;

/* A NUL-terminated string as reloki_text. */
reloki_text reloki_text_of(const char *nul_terminated);

/* "board_info", "param_get", ...: the page's name of a message type, or
 * "unknown". */
const char *reloki_message_type_name(uint8_t type);

/* CRC-32 (IEEE 802.3, reflected 0xEDB88320, initial and final xor
 * 0xFFFFFFFF) of `count` bytes continuing `crc` (0 to start). Define
 * RELOKI_EXTERNAL_CRC32 when building to supply your own, e.g. on the
 * LPC55S69's CRC engine. */
uint32_t reloki_crc32(const uint8_t *bytes, size_t count, uint32_t crc);

/* The length of the well-formed UTF-8 sequence (RFC 3629) at the start of
 * `bytes`, or 0 when it does not start with one. */
size_t reloki_utf8_sequence_length(const uint8_t *bytes, size_t count);

#ifdef __cplusplus
}
#endif

#endif
