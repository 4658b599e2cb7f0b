#ifndef RELOKI_PARSER_H
#define RELOKI_PARSER_H

/* The incremental parser of host-to-board requests (docs/protocol.md):
 * bytes in any chunking, each valid request out, with the page's resync
 * and CRC rules. All its state, the partial frame included, lives in the
 * caller's reloki_parser (about 1.1 KiB): no heap. */

#include "reloki_encode.h"
#include "reloki_wire.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Why a frame with a good CRC is no request the board can act on. The
 * page wants every such frame answered ack code 7 (bad request):
 * reloki_encode_bad_request writes that answer. A frame with a bad CRC is
 * no request at all and is never delivered. */
enum reloki_request_problem {
    RELOKI_REQUEST_OK = 0,
    RELOKI_REQUEST_UNKNOWN_TYPE = 1, /* a type the protocol does not define */
    RELOKI_REQUEST_BOARD_TYPE = 2,   /* a type only a board sends, e.g. health */
    RELOKI_REQUEST_MALFORMED = 3     /* a request whose payload does not decode */
};

/* One request from the host, its fields decoded. */
typedef struct reloki_request {
    uint8_t problem;  /* enum reloki_request_problem: check it first */
    uint8_t type;     /* the frame's type: a host-to-board type when problem is 0 */
    uint16_t seq;     /* what an ack's request_seq echoes */
    uint64_t time_us; /* the host's clock */
    /* param_get, param_set: the name as the host sent it (any bytes, not
     * checked as UTF-8), NUL-terminated for convenience. */
    uint8_t name_length;
    char name[RELOKI_MAX_STRING_BYTES + 1];
    reloki_value value;  /* param_set */
    uint8_t taps_before; /* cir_request */
    uint8_t taps_after;  /* cir_request */
} reloki_request;

/* What the host's stream looked like (docs/protocol.md, "Counters"). */
typedef struct reloki_parser_counters {
    uint32_t bytes;
    uint32_t requests; /* valid requests delivered */
    uint32_t crc_errors;
    uint32_t resyncs;          /* times bytes were skipped to find the next frame */
    uint32_t dropped_bytes;    /* bytes skipped while resynchronising */
    uint32_t oversize_headers; /* headers announcing more than 1024 payload bytes */
    uint32_t unknown_types;    /* valid frames of a type the protocol does not define */
    uint32_t board_types;      /* valid frames of a type only a board sends */
    uint32_t malformed;        /* valid request frames whose payload did not decode */
} reloki_parser_counters;

typedef struct reloki_parser {
    uint8_t buffer[RELOKI_MAX_FRAME_BYTES];
    size_t start; /* first unparsed byte */
    size_t end;   /* one past the last buffered byte */
    int skipping; /* inside a run of dropped bytes (one resync per run) */
    reloki_parser_counters counters;
} reloki_parser;

void reloki_parser_init(reloki_parser *parser);

/* The callback API: feeds `count` bytes and calls `on_request` for each
 * frame with a good CRC, in order: valid requests and those with a
 * problem. `request` lives only during the call. */
typedef void (*reloki_request_handler)(const reloki_request *request, void *context);
void reloki_parser_feed(reloki_parser *parser, const uint8_t *bytes, size_t count, reloki_request_handler on_request,
                        void *context);

/* The poll API, for a main loop that drains a receive ring: push copies as
 * many bytes as fit (at least one whenever poll has returned 0) and returns
 * how many it took; poll parses what is buffered and returns 1 with the
 * next request in `request`, or 0 when it needs more bytes. */
size_t reloki_parser_push(reloki_parser *parser, const uint8_t *bytes, size_t count);
int reloki_parser_poll(reloki_parser *parser, reloki_request *request);

/* The page's answer to a request with a problem: ack code 7 with its type
 * and seq and a detail naming what could not be read ("unknown message
 * type 0x7e", "malformed param_get payload (0x11)", "the board does not
 * accept health from the host"). Returns the frame's bytes as the
 * encoders do (reloki_encode.h), 0 when it does not fit or the request
 * has no problem. */
size_t reloki_encode_bad_request(const reloki_frame_out *out, const reloki_request *request);

#ifdef __cplusplus
}
#endif

#endif
