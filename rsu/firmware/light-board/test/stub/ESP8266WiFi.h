// A stand-in for the ESP8266 Arduino core, for building light_board.ino
// on the host: the few calls the sketch makes, with a scripted TCP client
// and the relay pins recorded. Not the real core; it checks the sketch's
// own logic (reconnects, bytes to the board, active-low relays).
#ifndef ESP8266WIFI_STUB_H
#define ESP8266WIFI_STUB_H

#include <stddef.h>
#include <stdint.h>
#include <string.h>

const uint8_t OUTPUT = 1;
const uint8_t HIGH = 1;
const uint8_t LOW = 0;
// Wemos D1 mini pin names, as the core defines them (GPIO numbers).
const uint8_t D1 = 5, D2 = 4, D3 = 0, D5 = 14, D6 = 12, D7 = 13;

namespace stub {
extern uint32_t now_ms;
extern int pin_level[32];
extern bool pin_output[32];
extern bool link_up;         // the RSU accepts connections
extern int connects;         // connection attempts that succeeded
extern uint8_t rx[8192];     // bytes the RSU sent, not yet read
extern size_t rx_len, rx_pos;
extern uint8_t tx[8192];     // bytes the board sent
extern size_t tx_len;
}  // namespace stub

inline uint32_t millis() { return stub::now_ms; }
inline void delay(uint32_t ms) { stub::now_ms += ms; }
inline void pinMode(uint8_t pin, uint8_t mode) { stub::pin_output[pin] = mode == OUTPUT; }
inline void digitalWrite(uint8_t pin, uint8_t level) { stub::pin_level[pin] = level; }

enum WiFiMode { WIFI_STA };
enum WiFiStatus { WL_IDLE_STATUS, WL_CONNECTED };

struct WiFiClass {
  void mode(WiFiMode) {}
  void begin(const char*, const char*) {}
  WiFiStatus status() { return WL_CONNECTED; }
};
extern WiFiClass WiFi;

struct WiFiClient {
  bool open = false;
  bool connected() { return open && stub::link_up; }
  bool connect(const char*, uint16_t) {
    open = stub::link_up;
    if (open) ++stub::connects;
    return open;
  }
  void setNoDelay(bool) {}
  int available() { return connected() ? (int)(stub::rx_len - stub::rx_pos) : 0; }
  int read() { return stub::rx_pos < stub::rx_len ? stub::rx[stub::rx_pos++] : -1; }
  size_t write(const uint8_t* b, size_t n) {
    if (stub::tx_len + n > sizeof(stub::tx)) n = sizeof(stub::tx) - stub::tx_len;
    memcpy(stub::tx + stub::tx_len, b, n);
    stub::tx_len += n;
    return n;
  }
};

#endif
