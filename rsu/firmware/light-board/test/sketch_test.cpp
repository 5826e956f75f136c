// light_board.ino built on the host against test/stub/ESP8266WiFi.h: the
// relays follow the states the RSU sends, active-low (LOW lights a lamp),
// every yellow flashes without a link, and the sketch reconnects.
#include <stdio.h>

#include "ESP8266WiFi.h"

namespace stub {
uint32_t now_ms = 0;
int pin_level[32];
bool pin_output[32];
bool link_up = true;
int connects = 0;
uint8_t rx[8192];
size_t rx_len = 0, rx_pos = 0;
uint8_t tx[8192];
size_t tx_len = 0;
}  // namespace stub
WiFiClass WiFi;

#include "../light_board.ino"
#include "check.h"


static void host_sends(uint16_t topic, const uint8_t* p, size_t n) {
  size_t len = stub::rx_len;
  encode(topic, p, n, stub::rx, sizeof(stub::rx), &len);
  stub::rx_len = len;
}

static void run_ms(uint32_t ms) {
  uint32_t end = stub::now_ms + ms;
  while (stub::now_ms < end) loop();
}

// Lit (LOW) or not, per lamp of a head: red, yellow, green.
static bool lit(size_t head, int lamp) { return stub::pin_level[PINS[head][lamp]] == LOW; }

int main() {
  setup();
  for (size_t h = 0; h < HEADS; ++h)
    for (int i = 0; i < 3; ++i) CHECK(stub::pin_output[PINS[h][i]] && !lit(h, i));
  // Connected, not yet told anything: flashing yellow.
  run_ms(50);
  CHECK(stub::connects == 1);
  CHECK(lit(0, 1) && lit(1, 1) && !lit(0, 0) && !lit(0, 2));
  // The RSU asks for topics and sends the states.
  host_sends(ID_PUBLISHER, 0, 0);
  uint8_t green = 1, red = 0;
  host_sends(FIRST_USER, &green, 1);
  host_sends(FIRST_USER + 1, &red, 1);
  run_ms(20);
  CHECK(stub::tx_len > 0);  // its TopicInfo went out
  CHECK(lit(0, 2) && !lit(0, 0) && !lit(0, 1));
  CHECK(lit(1, 0) && !lit(1, 1) && !lit(1, 2));
  // Silence: within LINK_TIMEOUT_MS every yellow, then off half a period later.
  run_ms(LINK_TIMEOUT_MS + 10);
  CHECK(lit(0, 1) && lit(1, 1) && !lit(0, 2) && !lit(1, 0));
  run_ms(FLASH_PERIOD_MS / 2);
  CHECK(!lit(0, 1) && !lit(1, 1));
  // The link drops and comes back: a reconnect, and the new state shown.
  stub::link_up = false;
  run_ms(100);
  stub::link_up = true;
  run_ms(RECONNECT_MS + 50);
  CHECK(stub::connects == 2);
  host_sends(FIRST_USER, &red, 1);
  host_sends(FIRST_USER + 1, &green, 1);
  run_ms(20);
  CHECK(lit(0, 0) && lit(1, 2));
  return report("light_board.ino");
}
