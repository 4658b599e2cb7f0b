/* A board's main loop on the library: bytes from the host's UART or USB
 * CDC go through the parser, each request is answered with the encoders,
 * and RPPs from the DW1000 driver are reported. The board functions
 * declared below stand for the board's own drivers. scripts/firmware-build
 * compiles this file for the Cortex-M33, so the loop in firmware/README.md
 * stays one that builds. */
#include "reloki_encode.h"
#include "reloki_params.h"
#include "reloki_parser.h"

/* The board's drivers (not part of the library). */
size_t uart_read(uint8_t *bytes, size_t capacity);          /* what the receive ring holds, never blocks */
void uart_write(const uint8_t *bytes, size_t count);        /* queues a whole frame */
uint64_t clock_us(void);                                    /* monotonic, 0 at reset */
int dw1000_next_rpp(reloki_rpp_report *report);             /* 1 when an RPP completed */
int flash_save(const reloki_value *values, uint16_t count); /* 0 on success */
void board_reset(void);

static reloki_parser parser;
static uint8_t tx_frame[RELOKI_MAX_FRAME_BYTES];
static uint16_t tx_seq;       /* 0 at every boot */
static reloki_value live[64]; /* the live values: at least reloki_param_count (40) */

static reloki_frame_out next_frame(void)
{
    reloki_frame_out out;
    out.buffer = tx_frame;
    out.capacity = sizeof tx_frame;
    out.seq = tx_seq;
    out.time_us = clock_us();
    return out;
}

/* Sends what an encoder wrote; seq advances only for frames sent. */
static void send(size_t bytes)
{
    if (bytes == 0)
        return;
    uart_write(tx_frame, bytes);
    ++tx_seq;
}

static void send_ack(const reloki_request *request, uint8_t code, const char *detail)
{
    const reloki_frame_out out = next_frame();
    reloki_ack ack;
    ack.request_type = request->type;
    ack.request_seq = request->seq;
    ack.code = code;
    ack.detail = reloki_text_of(detail);
    send(reloki_encode_ack(&out, &ack));
}

static void send_param(uint16_t index)
{
    const reloki_frame_out out = next_frame();
    reloki_param_value message;
    message.index = index;
    message.count = reloki_param_count;
    message.name = reloki_text_of(reloki_param_table[index].name);
    message.value = live[index];
    send(reloki_encode_param_value(&out, &message));
}

static void answer(const reloki_request *request)
{
    int index;
    uint16_t n;
    uint8_t code;
    if (request->problem != RELOKI_REQUEST_OK) {
        const reloki_frame_out out = next_frame();
        send(reloki_encode_bad_request(&out, request));
        return;
    }
    switch (request->type) {
    case RELOKI_MSG_PARAM_LIST_REQUEST:
        for (n = 0; n < reloki_param_count; ++n)
            send_param(n);
        break;
    case RELOKI_MSG_PARAM_GET:
        index = reloki_param_find(request->name, request->name_length);
        if (index < 0)
            send_ack(request, RELOKI_ACK_UNKNOWN_PARAMETER, "unknown parameter");
        else
            send_param((uint16_t)index);
        break;
    case RELOKI_MSG_PARAM_SET:
        index = reloki_param_find(request->name, request->name_length);
        code = reloki_param_validate_set(index, &request->value);
        send_ack(request, code, code == RELOKI_ACK_OK ? "" : "refused");
        if (code == RELOKI_ACK_OK) {
            live[index] = request->value;
            send_param((uint16_t)index);
        }
        break;
    case RELOKI_MSG_PARAM_SAVE:
        send_ack(request, flash_save(live, reloki_param_count) == 0 ? RELOKI_ACK_OK : RELOKI_ACK_FLASH_ERROR, "");
        break;
    case RELOKI_MSG_PARAM_RESET:
        for (n = 0; n < reloki_param_count; ++n)
            live[n] = reloki_param_table[n].default_value;
        send_ack(request, RELOKI_ACK_OK, "defaults restored (not saved)");
        break;
    case RELOKI_MSG_REBOOT:
        send_ack(request, RELOKI_ACK_OK, "");
        board_reset();
        break;
    case RELOKI_MSG_CIR_REQUEST:
        if (request->taps_before + 1u + request->taps_after > RELOKI_MAX_CIR_TAPS)
            send_ack(request, RELOKI_ACK_BAD_REQUEST, "at most 63 taps");
        else
            send_ack(request, RELOKI_ACK_OK, ""); /* and arm a cir_reply after the next rpp_report */
        break;
    default: /* board_info_request: send board_info (reloki_encode_board_info) */
        break;
    }
}

void board_loop(void)
{
    uint8_t received[64];
    reloki_request request;
    reloki_rpp_report rpp;
    uint16_t n;
    reloki_parser_init(&parser);
    for (n = 0; n < reloki_param_count; ++n)
        live[n] = reloki_param_table[n].default_value;
    for (;;) {
        const size_t count = uart_read(received, sizeof received);
        size_t taken = 0;
        while (taken < count) {
            taken += reloki_parser_push(&parser, received + taken, count - taken);
            while (reloki_parser_poll(&parser, &request))
                answer(&request);
        }
        if (dw1000_next_rpp(&rpp)) {
            const reloki_frame_out out = next_frame();
            send(reloki_encode_rpp_report(&out, &rpp));
        }
    }
}
