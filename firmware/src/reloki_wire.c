#include "reloki_wire.h"

reloki_text reloki_text_of(const char *nul_terminated)
{
    reloki_text text;
    text.bytes = nul_terminated;
    text.length = 0;
    while (nul_terminated[text.length] != '\0')
        ++text.length;
    return text;
}

const char *reloki_message_type_name(uint8_t type)
{
    switch (type) {
    case RELOKI_MSG_BOARD_INFO:
        return "board_info";
    case RELOKI_MSG_RPP_REPORT:
        return "rpp_report";
    case RELOKI_MSG_APP_MESSAGE:
        return "app_message";
    case RELOKI_MSG_HEALTH:
        return "health";
    case RELOKI_MSG_LOG_LINE:
        return "log_line";
    case RELOKI_MSG_BOARD_INFO_REQUEST:
        return "board_info_request";
    case RELOKI_MSG_PARAM_LIST_REQUEST:
        return "param_list_request";
    case RELOKI_MSG_PARAM_GET:
        return "param_get";
    case RELOKI_MSG_PARAM_SET:
        return "param_set";
    case RELOKI_MSG_PARAM_VALUE:
        return "param_value";
    case RELOKI_MSG_PARAM_SAVE:
        return "param_save";
    case RELOKI_MSG_PARAM_RESET:
        return "param_reset";
    case RELOKI_MSG_REBOOT:
        return "reboot";
    case RELOKI_MSG_ACK:
        return "ack";
    case RELOKI_MSG_CIR_REQUEST:
        return "cir_request";
    case RELOKI_MSG_CIR_REPLY:
        return "cir_reply";
    case RELOKI_MSG_CELL_MARKER:
        return "cell_marker";
    default:
        return "unknown";
    }
}

#ifndef RELOKI_EXTERNAL_CRC32
/* A nibble table: 64 bytes of flash instead of the 1 KiB of a byte table,
 * at half a byte table's speed (about 20 us for the largest frame on a
 * 150 MHz Cortex-M33). */
static const uint32_t crc32_nibble_table[16] = {
    0x00000000u, 0x1DB71064u, 0x3B6E20C8u, 0x26D930ACu, 0x76DC4190u, 0x6B6B51F4u, 0x4DB26158u, 0x5005713Cu,
    0xEDB88320u, 0xF00F9344u, 0xD6D6A3E8u, 0xCB61B38Cu, 0x9B64C2B0u, 0x86D3D2D4u, 0xA00AE278u, 0xBDBDF21Cu,
};

uint32_t reloki_crc32(const uint8_t *bytes, size_t count, uint32_t crc)
{
    size_t n;
    crc = ~crc;
    for (n = 0; n < count; ++n) {
        crc ^= bytes[n];
        crc = (crc >> 4) ^ crc32_nibble_table[crc & 0x0Fu];
        crc = (crc >> 4) ^ crc32_nibble_table[crc & 0x0Fu];
    }
    return ~crc;
}
#endif

size_t reloki_utf8_sequence_length(const uint8_t *bytes, size_t count)
{
    uint8_t lead;
    size_t length;
    size_t n;
    uint8_t low = 0x80u; /* the second byte's range, narrowed against overlong forms and surrogates */
    uint8_t high = 0xBFu;
    if (count == 0)
        return 0;
    lead = bytes[0];
    if (lead < 0x80u)
        return 1;
    if (lead >= 0xC2u && lead <= 0xDFu) {
        length = 2;
    } else if (lead >= 0xE0u && lead <= 0xEFu) {
        length = 3;
        low = lead == 0xE0u ? 0xA0u : 0x80u;
        high = lead == 0xEDu ? 0x9Fu : 0xBFu;
    } else if (lead >= 0xF0u && lead <= 0xF4u) {
        length = 4;
        low = lead == 0xF0u ? 0x90u : 0x80u;
        high = lead == 0xF4u ? 0x8Fu : 0xBFu;
    } else {
        return 0;
    }
    if (count < length || bytes[1] < low || bytes[1] > high)
        return 0;
    for (n = 2; n < length; ++n)
        if (bytes[n] < 0x80u || bytes[n] > 0xBFu)
            return 0;
    return length;
}
