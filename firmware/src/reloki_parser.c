#include "reloki_parser.h"

#include "reloki_bits.h"

#define PARSER_CAPACITY RELOKI_MAX_FRAME_BYTES

static uint64_t read_le(const uint8_t *bytes, unsigned count)
{
    uint64_t v = 0;
    unsigned n;
    for (n = 0; n < count; ++n)
        v |= (uint64_t)bytes[n] << (8u * n);
    return v;
}

/* Reads fields off a payload; any read past its end sets `failed`. */
typedef struct payload_reader {
    const uint8_t *bytes;
    size_t size;
    size_t pos;
    int failed;
} payload_reader;

static const uint8_t *take(payload_reader *r, size_t count)
{
    const uint8_t *at;
    if (r->failed || r->size - r->pos < count) {
        r->failed = 1;
        return 0;
    }
    at = r->bytes + r->pos;
    r->pos += count;
    return at;
}

static uint64_t take_le(payload_reader *r, unsigned count)
{
    const uint8_t *at = take(r, count);
    return at ? read_le(at, count) : 0;
}

static void take_name(payload_reader *r, reloki_request *request)
{
    const size_t length = (size_t)take_le(r, 1);
    const uint8_t *at = take(r, length);
    size_t n;
    if (!at)
        return;
    for (n = 0; n < length; ++n)
        request->name[n] = (char)at[n];
    request->name[length] = '\0';
    request->name_length = (uint8_t)length;
}

static void take_value(payload_reader *r, reloki_value *value)
{
    reloki_f64_bits u;
    value->tag = (uint8_t)take_le(r, 1);
    switch (value->tag) {
    case RELOKI_VALUE_I32:
        value->as.i32 = (int32_t)(uint32_t)take_le(r, 4);
        break;
    case RELOKI_VALUE_F64:
        u.bits = take_le(r, 8);
        value->as.f64 = u.value;
        break;
    case RELOKI_VALUE_BOOL:
        value->as.boolean = (uint8_t)take_le(r, 1);
        if (value->as.boolean > 1)
            r->failed = 1;
        break;
    default:
        r->failed = 1;
        break;
    }
}

/* What a frame of `type` is to a board: a request, a type only a board
 * sends, or none the protocol defines. */
static uint8_t type_problem(uint8_t type)
{
    switch (type) {
    case RELOKI_MSG_BOARD_INFO_REQUEST:
    case RELOKI_MSG_PARAM_LIST_REQUEST:
    case RELOKI_MSG_PARAM_GET:
    case RELOKI_MSG_PARAM_SET:
    case RELOKI_MSG_PARAM_SAVE:
    case RELOKI_MSG_PARAM_RESET:
    case RELOKI_MSG_REBOOT:
    case RELOKI_MSG_CIR_REQUEST:
        return RELOKI_REQUEST_OK;
    case RELOKI_MSG_BOARD_INFO:
    case RELOKI_MSG_RPP_REPORT:
    case RELOKI_MSG_APP_MESSAGE:
    case RELOKI_MSG_HEALTH:
    case RELOKI_MSG_LOG_LINE:
    case RELOKI_MSG_PARAM_VALUE:
    case RELOKI_MSG_ACK:
    case RELOKI_MSG_CIR_REPLY:
    case RELOKI_MSG_CELL_MARKER:
        return RELOKI_REQUEST_BOARD_TYPE;
    default:
        return RELOKI_REQUEST_UNKNOWN_TYPE;
    }
}

static void clear_fields(reloki_request *request)
{
    request->name_length = 0;
    request->name[0] = '\0';
    request->value.tag = RELOKI_VALUE_I32;
    request->value.as.i32 = 0;
    request->taps_before = 0;
    request->taps_after = 0;
}

/* Fills the request's fields from its payload; 0 when it is malformed,
 * with no field half filled. Bytes past the known fields are ignored: a
 * newer minor version may append fields. */
static int decode_request(uint8_t type, const uint8_t *payload, size_t size, reloki_request *request)
{
    payload_reader r;
    r.bytes = payload;
    r.size = size;
    r.pos = 0;
    r.failed = 0;
    clear_fields(request);
    switch (type) {
    case RELOKI_MSG_PARAM_GET:
        take_name(&r, request);
        break;
    case RELOKI_MSG_PARAM_SET:
        take_name(&r, request);
        take_value(&r, &request->value);
        break;
    case RELOKI_MSG_CIR_REQUEST:
        request->taps_before = (uint8_t)take_le(&r, 1);
        request->taps_after = (uint8_t)take_le(&r, 1);
        break;
    default:
        break; /* the other requests carry no fields */
    }
    if (r.failed)
        clear_fields(request);
    return !r.failed;
}

void reloki_parser_init(reloki_parser *parser)
{
    /* Field by field rather than a struct copy, which the compiler would
     * turn into a memset call: the library needs nothing from a C library. */
    reloki_parser_counters *c = &parser->counters;
    parser->start = 0;
    parser->end = 0;
    parser->skipping = 0;
    c->bytes = c->requests = c->crc_errors = c->resyncs = 0;
    c->dropped_bytes = c->oversize_headers = c->unknown_types = c->board_types = c->malformed = 0;
}

/* Drops the bytes before `next`; a run of drops counts as one resync. */
static void skip_to(reloki_parser *parser, size_t next)
{
    if (!parser->skipping) {
        parser->skipping = 1;
        ++parser->counters.resyncs;
    }
    parser->counters.dropped_bytes += (uint32_t)(next - parser->start);
    parser->start = next;
}

size_t reloki_parser_push(reloki_parser *parser, const uint8_t *bytes, size_t count)
{
    size_t room, n;
    if (PARSER_CAPACITY - parser->end < count && parser->start > 0) {
        /* Move the unfinished frame (less than one frame) to the front. */
        const size_t kept = parser->end - parser->start;
        for (n = 0; n < kept; ++n)
            parser->buffer[n] = parser->buffer[parser->start + n];
        parser->start = 0;
        parser->end = kept;
    }
    room = PARSER_CAPACITY - parser->end;
    if (count > room)
        count = room;
    for (n = 0; n < count; ++n)
        parser->buffer[parser->end + n] = bytes[n];
    parser->end += count;
    parser->counters.bytes += (uint32_t)count;
    return count;
}

int reloki_parser_poll(reloki_parser *parser, reloki_request *request)
{
    while (parser->start < parser->end) {
        const uint8_t *frame = parser->buffer + parser->start;
        const size_t available = parser->end - parser->start;
        size_t length, frame_bytes;
        uint32_t expected;
        if (frame[0] != RELOKI_SYNC0 || (available >= 2 && frame[1] != RELOKI_SYNC1)) {
            /* Garbage: jump to the next byte that could start a frame. */
            size_t next = parser->start + 1;
            while (next < parser->end && parser->buffer[next] != RELOKI_SYNC0)
                ++next;
            skip_to(parser, next);
            continue;
        }
        if (available < RELOKI_HEADER_BYTES)
            break; /* wait for the header */
        length = (size_t)read_le(frame + 2, 2);
        if (length > RELOKI_MAX_PAYLOAD_BYTES) {
            ++parser->counters.oversize_headers;
            skip_to(parser, parser->start + 1);
            continue;
        }
        frame_bytes = RELOKI_HEADER_BYTES + length + RELOKI_CRC_BYTES;
        if (available < frame_bytes)
            break; /* wait for the rest */
        expected = (uint32_t)read_le(frame + RELOKI_HEADER_BYTES + length, 4);
        if (reloki_crc32(frame + 2, RELOKI_HEADER_BYTES - 2 + length, 0) != expected) {
            ++parser->counters.crc_errors;
            skip_to(parser, parser->start + 1);
            continue;
        }

        parser->skipping = 0;
        parser->start += frame_bytes;
        request->type = frame[4];
        request->seq = (uint16_t)read_le(frame + 6, 2);
        request->time_us = read_le(frame + 8, 8);
        request->problem = type_problem(request->type);
        if (!decode_request(request->type, frame + RELOKI_HEADER_BYTES, length, request))
            request->problem = RELOKI_REQUEST_MALFORMED;
        switch (request->problem) {
        case RELOKI_REQUEST_OK:
            ++parser->counters.requests;
            break;
        case RELOKI_REQUEST_UNKNOWN_TYPE:
            ++parser->counters.unknown_types;
            break;
        case RELOKI_REQUEST_BOARD_TYPE:
            ++parser->counters.board_types;
            break;
        default:
            ++parser->counters.malformed;
            break;
        }
        return 1;
    }
    if (parser->start == parser->end) {
        parser->start = 0;
        parser->end = 0;
    }
    return 0;
}

void reloki_parser_feed(reloki_parser *parser, const uint8_t *bytes, size_t count, reloki_request_handler on_request,
                        void *context)
{
    reloki_request request;
    while (count > 0) {
        const size_t taken = reloki_parser_push(parser, bytes, count);
        bytes += taken;
        count -= taken;
        while (reloki_parser_poll(parser, &request))
            on_request(&request, context);
    }
}

/* Appends `text` to `out` at `*pos`, cut at `capacity`. */
static void append_text(char *out, size_t capacity, size_t *pos, const char *text)
{
    while (*text != '\0' && *pos < capacity)
        out[(*pos)++] = *text++;
}

size_t reloki_encode_bad_request(const reloki_frame_out *out, const reloki_request *request)
{
    static const char hex_digits[] = "0123456789abcdef";
    char detail[64];
    char type_hex[5];
    size_t length = 0;
    reloki_ack ack;
    type_hex[0] = '0';
    type_hex[1] = 'x';
    type_hex[2] = hex_digits[request->type >> 4];
    type_hex[3] = hex_digits[request->type & 0x0Fu];
    type_hex[4] = '\0';
    switch (request->problem) {
    case RELOKI_REQUEST_UNKNOWN_TYPE:
        append_text(detail, sizeof detail, &length, "unknown message type ");
        append_text(detail, sizeof detail, &length, type_hex);
        break;
    case RELOKI_REQUEST_BOARD_TYPE:
        append_text(detail, sizeof detail, &length, "the board does not accept ");
        append_text(detail, sizeof detail, &length, reloki_message_type_name(request->type));
        append_text(detail, sizeof detail, &length, " from the host");
        break;
    case RELOKI_REQUEST_MALFORMED:
        append_text(detail, sizeof detail, &length, "malformed ");
        append_text(detail, sizeof detail, &length, reloki_message_type_name(request->type));
        append_text(detail, sizeof detail, &length, " payload (");
        append_text(detail, sizeof detail, &length, type_hex);
        append_text(detail, sizeof detail, &length, ")");
        break;
    default:
        return 0;
    }
    ack.request_type = request->type;
    ack.request_seq = request->seq;
    ack.code = RELOKI_ACK_BAD_REQUEST;
    ack.detail.bytes = detail;
    ack.detail.length = length;
    return reloki_encode_ack(out, &ack);
}
