// The firmware's logic on the host (g++): checksums, negotiation, the
// fail-safe's timing, and resync after garbage. Run by rsu/tests/firmware.rs.
#include <stdio.h>
#include <stdlib.h>

#include "../light_board.h"
#include "check.h"

using namespace lightboard;


static const char* const GROUPS[] = {"northbound", "eastbound"};

// Frames the board sent, decoded.
struct Sent {
  uint16_t topics[32];
  size_t sizes[32];
  char text[32][96];
  size_t n;
};

static Sent drain(Board<2>& b) {
  Sent s;
  s.n = 0;
  Decoder d;
  for (size_t i = 0; i < b.tx_len(); ++i) {
    for (bool got = d.push(b.tx()[i]); got && s.n < 32; got = d.again()) {
      s.topics[s.n] = d.topic();
      s.sizes[s.n] = d.length();
      size_t k = 0;
      for (size_t j = 0; j < d.length() && k + 1 < sizeof(s.text[0]); ++j) {
        char c = (char)d.payload()[j];
        s.text[s.n][k++] = (c >= 32 && c < 127) ? c : '.';
      }
      s.text[s.n][k] = 0;
      ++s.n;
    }
  }
  b.clear_tx();
  return s;
}

static void feed(Board<2>& b, uint16_t topic, const uint8_t* p, size_t n, uint32_t now) {
  uint8_t buf[600];
  size_t len = 0;
  CHECK(encode(topic, p, n, buf, sizeof(buf), &len));
  for (size_t i = 0; i < len; ++i) b.receive(buf[i], now);
}

static void state(Board<2>& b, size_t head, bool green, uint32_t now) {
  uint8_t v = green ? 1 : 0;
  feed(b, (uint16_t)(FIRST_USER + head), &v, 1, now);
}

static void test_checksum_and_topic_request() {
  uint8_t out[16];
  size_t len = 0;
  CHECK(encode(ID_PUBLISHER, 0, 0, out, sizeof(out), &len));
  const uint8_t wiki[] = {0xff, 0xfe, 0x00, 0x00, 0xff, 0x00, 0x00, 0xff};
  CHECK(len == sizeof(wiki) && memcmp(out, wiki, len) == 0);
  uint8_t big[MAX_PAYLOAD + 1] = {0};
  uint8_t huge[MAX_PAYLOAD + 16];
  len = 0;
  CHECK(!encode(100, big, sizeof(big), huge, sizeof(huge), &len));
}

static void test_negotiation() {
  Board<2> b(GROUPS, 0);
  feed(b, ID_PUBLISHER, 0, 0, 10);
  Sent s = drain(b);
  CHECK(s.n == 4);  // two subscribers, a log line, a time request
  CHECK(s.topics[0] == ID_SUBSCRIBER && s.topics[1] == ID_SUBSCRIBER);
  CHECK(strstr(s.text[0], "/light/northbound/state") != 0);
  CHECK(strstr(s.text[0], "std_msgs/Bool") != 0);
  CHECK(strstr(s.text[0], BOOL_MD5) != 0);
  CHECK(strstr(s.text[1], "/light/eastbound/state") != 0);
  CHECK(s.topics[2] == ID_LOG && strstr(s.text[2], "2 heads") != 0);
  CHECK(s.topics[3] == ID_TIME && s.sizes[3] == 0);
  // Negotiated, state not yet sent: still flashing.
  CHECK(b.lamp(0, 20) == YELLOW || b.lamp(0, 20) == DARK);
  state(b, 0, true, 30);
  state(b, 1, false, 30);
  CHECK(b.lamp(0, 31) == GREEN && b.lamp(1, 31) == RED);
  CHECK(!b.fallback(31));
  // A time request every second while linked (the host refreshes).
  state(b, 0, true, 500);
  state(b, 0, true, 900);
  b.tick(1009);
  CHECK(drain(b).n == 0);
  b.tick(1010);
  Sent t = drain(b);
  CHECK(t.n == 1 && t.topics[0] == ID_TIME);
}

static void test_fallback_timing() {
  Board<2> b(GROUPS, 0);
  feed(b, ID_PUBLISHER, 0, 0, 0);
  state(b, 0, true, 100);
  state(b, 1, false, 100);
  // Linked until LINK_TIMEOUT_MS after the last frame, then flashing yellow.
  b.tick(100 + LINK_TIMEOUT_MS - 1);
  CHECK(b.lamp(0, 100 + LINK_TIMEOUT_MS - 1) == GREEN);
  uint32_t lost = 100 + LINK_TIMEOUT_MS;
  b.tick(lost);
  CHECK(b.lamp(0, lost) == YELLOW && b.lamp(1, lost) == YELLOW);
  CHECK(b.lamp(0, lost + FLASH_PERIOD_MS / 2 - 1) == YELLOW);
  CHECK(b.lamp(0, lost + FLASH_PERIOD_MS / 2) == DARK);
  CHECK(b.lamp(0, lost + FLASH_PERIOD_MS) == YELLOW);
  CHECK(lost - 100 <= 1000);
  // A frame after the loss does not bring back the old state: only a
  // state sent on the new link does.
  feed(b, ID_TIME, 0, 0, 2000);
  CHECK(b.lamp(0, 2000) == YELLOW || b.lamp(0, 2000) == DARK);
  state(b, 0, false, 2001);
  CHECK(b.lamp(0, 2001) == RED);
  // A closed link and a TX stop fall back at once.
  b.disconnected(2002);
  CHECK(b.lamp(0, 2002) == YELLOW);
  state(b, 0, true, 2100);
  CHECK(b.lamp(0, 2100) == GREEN);
  feed(b, ID_TX_STOP, 0, 0, 2200);
  CHECK(b.lamp(0, 2200) == YELLOW);
}

static void test_resync() {
  Board<2> b(GROUPS, 0);
  feed(b, ID_PUBLISHER, 0, 0, 0);
  drain(b);
  // Garbage with false syncs, a frame with a bad checksum, then a good one.
  const uint8_t junk[] = {0x00, 0xff, 0x13, 0xff, 0xfe, 0x05, 0x42, 0xff, 0xff};
  for (size_t i = 0; i < sizeof(junk); ++i) b.receive(junk[i], 10);
  uint8_t frame[16];
  size_t len = 0;
  uint8_t one = 1;
  CHECK(encode(FIRST_USER, &one, 1, frame, sizeof(frame), &len));
  frame[len - 1] ^= 0x20;
  for (size_t i = 0; i < len; ++i) b.receive(frame[i], 10);
  CHECK(b.lamp(0, 10) != GREEN);
  state(b, 0, true, 20);
  CHECK(b.lamp(0, 20) == GREEN);
  CHECK(b.rejected() >= 1);
  // An oversized length is refused without waiting for 600 bytes.
  const uint8_t over[] = {0xff, 0xfe, 0x58, 0x02, (uint8_t)(255 - 0x5a), 0x64, 0x00};
  for (size_t i = 0; i < sizeof(over); ++i) b.receive(over[i], 30);
  state(b, 1, true, 30);
  CHECK(b.lamp(1, 30) == GREEN);
  // A megabyte of noise, then valid frames: still decoded.
  uint32_t x = 12345;
  for (int i = 0; i < (1 << 20); ++i) {
    x ^= x << 13; x ^= x >> 17; x ^= x << 5;
    b.receive((uint8_t)x, 40);
  }
  uint8_t zeros[MAX_PAYLOAD + OVERHEAD] = {0};
  for (size_t i = 0; i < sizeof(zeros); ++i) b.receive(zeros[i], 40);
  state(b, 0, false, 41);
  state(b, 1, false, 41);
  CHECK(b.lamp(0, 41) == RED && b.lamp(1, 41) == RED);
}

int main() {
  test_checksum_and_topic_request();
  test_negotiation();
  test_fallback_timing();
  test_resync();
  return report("light_board.h");
}
