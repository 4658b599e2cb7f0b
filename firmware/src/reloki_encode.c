#include "reloki_encode.h"

#include "reloki_bits.h"

/* Appends little-endian fields to the caller's buffer; a write past the
 * capacity sets `overflow` and writes nothing, so an encoder checks once
 * at the end. */
typedef struct frame_writer {
    uint8_t *buffer;
    size_t capacity;
    size_t pos;
    int overflow;
} frame_writer;

static void put_u8(frame_writer *w, uint8_t v)
{
    if (w->pos >= w->capacity) {
        w->overflow = 1;
        return;
    }
    w->buffer[w->pos++] = v;
}

static void put_le(frame_writer *w, uint64_t v, unsigned bytes)
{
    unsigned n;
    for (n = 0; n < bytes; ++n)
        put_u8(w, (uint8_t)(v >> (8u * n)));
}

static void put_u16(frame_writer *w, uint16_t v) { put_le(w, v, 2); }
static void put_u32(frame_writer *w, uint32_t v) { put_le(w, v, 4); }
static void put_i16(frame_writer *w, int16_t v) { put_le(w, (uint16_t)v, 2); }

static void put_f32(frame_writer *w, float v)
{
    reloki_f32_bits u;
    u.value = v;
    put_u32(w, u.bits);
}

static void put_f64(frame_writer *w, double v)
{
    reloki_f64_bits u;
    u.value = v;
    put_le(w, u.bits, 8);
}

static void put_bytes(frame_writer *w, const uint8_t *bytes, size_t count)
{
    size_t n;
    for (n = 0; n < count; ++n)
        put_u8(w, bytes[n]);
}

/* The page's string rule: each well-formed character copied, each other
 * byte sent as U+FFFD, cut before the first character that would pass 255
 * bytes. The count byte is patched once the bytes are written. */
static void put_string(frame_writer *w, reloki_text text)
{
    static const uint8_t replacement[3] = {0xEFu, 0xBFu, 0xBDu};
    const uint8_t *bytes = (const uint8_t *)text.bytes;
    size_t remaining = text.bytes ? text.length : 0;
    const size_t count_pos = w->pos;
    size_t written = 0;
    put_u8(w, 0);
    while (remaining > 0) {
        const size_t length = reloki_utf8_sequence_length(bytes, remaining);
        const size_t out_length = length ? length : sizeof replacement;
        if (written + out_length > RELOKI_MAX_STRING_BYTES)
            break;
        put_bytes(w, length ? bytes : replacement, out_length);
        written += out_length;
        bytes += length ? length : 1;
        remaining -= length ? length : 1;
    }
    if (!w->overflow)
        w->buffer[count_pos] = (uint8_t)written;
}

static void put_value(frame_writer *w, const reloki_value *value)
{
    put_u8(w, value->tag);
    switch (value->tag) {
    case RELOKI_VALUE_I32:
        put_u32(w, (uint32_t)value->as.i32);
        break;
    case RELOKI_VALUE_F64:
        put_f64(w, value->as.f64);
        break;
    default:
        put_u8(w, value->as.boolean ? 1u : 0u);
        break;
    }
}

static frame_writer begin_frame(const reloki_frame_out *out, uint8_t type)
{
    frame_writer w;
    w.buffer = out->buffer;
    w.capacity = out->buffer ? out->capacity : 0;
    w.pos = 0;
    w.overflow = 0;
    put_u8(&w, RELOKI_SYNC0);
    put_u8(&w, RELOKI_SYNC1);
    put_u16(&w, 0); /* length, patched by end_frame */
    put_u8(&w, type);
    put_u8(&w, 0); /* flags, reserved */
    put_u16(&w, out->seq);
    put_le(&w, out->time_us, 8);
    return w;
}

static size_t end_frame(frame_writer *w)
{
    size_t length;
    if (w->overflow)
        return 0;
    length = w->pos - RELOKI_HEADER_BYTES;
    if (length > RELOKI_MAX_PAYLOAD_BYTES)
        return 0;
    w->buffer[2] = (uint8_t)length;
    w->buffer[3] = (uint8_t)(length >> 8);
    put_u32(w, reloki_crc32(w->buffer + 2, w->pos - 2, 0));
    return w->overflow ? 0 : w->pos;
}

size_t reloki_encode_board_info(const reloki_frame_out *out, const reloki_board_info *m)
{
    frame_writer w;
    unsigned antenna, axis;
    if (m->array_kind > RELOKI_ARRAY_CUSTOM)
        return 0;
    w = begin_frame(out, RELOKI_MSG_BOARD_INFO);
    put_u16(&w, m->board_id);
    put_string(&w, m->usb_serial);
    put_bytes(&w, m->firmware, 3);
    put_u16(&w, m->protocol_version);
    put_u8(&w, m->array_kind);
    for (antenna = 0; antenna < 4; ++antenna)
        for (axis = 0; axis < 3; ++axis)
            put_f32(&w, m->antenna_mm[antenna][axis]);
    put_u8(&w, m->channel);
    return end_frame(&w);
}

size_t reloki_encode_rpp_report(const reloki_frame_out *out, const reloki_rpp_report *m)
{
    frame_writer w;
    unsigned n;
    if (m->board_status > RELOKI_BEARING_NO_MEASUREMENT)
        return 0;
    w = begin_frame(out, RELOKI_MSG_RPP_REPORT);
    put_u16(&w, m->source_id);
    put_u16(&w, m->rpp_seq);
    put_u8(&w, m->twr_ok ? 1u : 0u);
    put_f32(&w, m->range_m);
    for (n = 0; n < 4; ++n) {
        const reloki_antenna_sample *a = &m->antennas[n];
        put_i16(&w, a->i);
        put_i16(&w, a->q);
        put_f32(&w, a->sfd_angle_rad);
        put_u16(&w, a->fp_index);
        put_f32(&w, a->fp_power_dbm);
        put_f32(&w, a->rx_power_dbm);
    }
    put_u8(&w, m->board_status);
    put_u8(&w, m->board_mask);
    put_f32(&w, m->board_az_rad);
    put_f32(&w, m->board_el_rad);
    return end_frame(&w);
}

size_t reloki_encode_app_message(const reloki_frame_out *out, const reloki_app_message *m)
{
    frame_writer w;
    if (m->length > RELOKI_MAX_APP_DATA_BYTES || (m->length > 0 && !m->data))
        return 0;
    w = begin_frame(out, RELOKI_MSG_APP_MESSAGE);
    put_u16(&w, m->source_id);
    put_u16(&w, m->message_id);
    put_u8(&w, m->packets);
    put_u16(&w, (uint16_t)m->length);
    put_bytes(&w, m->data, m->length);
    return end_frame(&w);
}

size_t reloki_encode_health(const reloki_frame_out *out, const reloki_health *m)
{
    frame_writer w = begin_frame(out, RELOKI_MSG_HEALTH);
    put_u32(&w, m->uptime_s);
    put_u32(&w, m->rpp_attempts);
    put_u32(&w, m->fail_init);
    put_u32(&w, m->fail_data);
    put_u32(&w, m->fail_ranging);
    put_u32(&w, m->fail_bearing);
    put_u32(&w, m->csma_backoffs);
    put_u16(&w, m->queue_depth);
    return end_frame(&w);
}

size_t reloki_encode_log_line(const reloki_frame_out *out, const reloki_log_line *m)
{
    frame_writer w;
    if (m->severity > RELOKI_LOG_ERROR)
        return 0;
    w = begin_frame(out, RELOKI_MSG_LOG_LINE);
    put_u8(&w, m->severity);
    put_string(&w, m->text);
    return end_frame(&w);
}

size_t reloki_encode_param_value(const reloki_frame_out *out, const reloki_param_value *m)
{
    frame_writer w;
    if (m->value.tag > RELOKI_VALUE_BOOL)
        return 0;
    w = begin_frame(out, RELOKI_MSG_PARAM_VALUE);
    put_u16(&w, m->index);
    put_u16(&w, m->count);
    put_string(&w, m->name);
    put_value(&w, &m->value);
    return end_frame(&w);
}

size_t reloki_encode_ack(const reloki_frame_out *out, const reloki_ack *m)
{
    frame_writer w;
    if (m->code > RELOKI_ACK_BAD_REQUEST)
        return 0;
    w = begin_frame(out, RELOKI_MSG_ACK);
    put_u8(&w, m->request_type);
    put_u16(&w, m->request_seq);
    put_u8(&w, m->code);
    put_string(&w, m->detail);
    return end_frame(&w);
}

size_t reloki_encode_cir_reply(const reloki_frame_out *out, const reloki_cir_reply *m)
{
    frame_writer w;
    unsigned antenna, tap;
    if (m->count == 0 || m->count > RELOKI_MAX_CIR_TAPS)
        return 0;
    for (antenna = 0; antenna < 4; ++antenna)
        if (!m->taps[antenna])
            return 0;
    w = begin_frame(out, RELOKI_MSG_CIR_REPLY);
    put_u16(&w, m->source_id);
    put_u16(&w, m->rpp_seq);
    put_u16(&w, m->first_tap);
    put_u8(&w, m->count);
    for (antenna = 0; antenna < 4; ++antenna) {
        for (tap = 0; tap < m->count; ++tap) {
            put_i16(&w, m->taps[antenna][tap].i);
            put_i16(&w, m->taps[antenna][tap].q);
        }
    }
    return end_frame(&w);
}

size_t reloki_encode_cell_marker(const reloki_frame_out *out, const reloki_cell_marker *m)
{
    frame_writer w = begin_frame(out, RELOKI_MSG_CELL_MARKER);
    put_u32(&w, m->cell_index);
    put_f32(&w, m->true_range_m);
    put_f32(&w, m->pan_rad);
    put_f32(&w, m->tilt_rad);
    put_u16(&w, m->readings);
    return end_frame(&w);
}
