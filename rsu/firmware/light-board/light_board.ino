// The paper's light board: a Wemos D1 (ESP8266) driving a relay board,
// one red/yellow/green head per approach. It connects over Wi-Fi to the
// RSU's rosserial TCP port and subscribes to /light/<group>/state; the
// protocol and the fail-safe (flashing yellow without a link) are in
// light_board.h, tested on the host with g++.
//
// Before building: copy config.example.h to config.h and fill it in.
// Relays are active-low (the usual relay board): LOW switches a lamp on.
#include <ESP8266WiFi.h>

#include "config.h"
#include "light_board.h"

using namespace lightboard;

static const char* const GROUPS[] = {"northbound", "eastbound"};
const size_t HEADS = 2;
// Relay pins per head: red, yellow, green (Wemos D1 mini pin names).
static const uint8_t PINS[HEADS][3] = {{D1, D2, D3}, {D5, D6, D7}};
const uint32_t RECONNECT_MS = 1000;

static Board<HEADS> board(GROUPS, 0);
static WiFiClient client;
static uint32_t last_attempt = 0;
static bool attempted = false;
static bool was_connected = false;

static void show(size_t head, Lamp lamp) {
  const Lamp order[3] = {RED, YELLOW, GREEN};
  for (int i = 0; i < 3; ++i) digitalWrite(PINS[head][i], lamp == order[i] ? LOW : HIGH);
}

void setup() {
  for (size_t h = 0; h < HEADS; ++h)
    for (int i = 0; i < 3; ++i) {
      pinMode(PINS[h][i], OUTPUT);
      digitalWrite(PINS[h][i], HIGH);
    }
  WiFi.mode(WIFI_STA);
  WiFi.begin(WIFI_SSID, WIFI_PASSWORD);
}

void loop() {
  uint32_t now = millis();
  if (!client.connected()) {
    if (was_connected) board.disconnected(now);
    was_connected = false;
    if (WiFi.status() == WL_CONNECTED && (!attempted || now - last_attempt >= RECONNECT_MS)) {
      attempted = true;
      last_attempt = now;
      if (client.connect(RSU_HOST, RSU_PORT)) {
        client.setNoDelay(true);
        was_connected = true;
      }
    }
  }
  while (client.available()) board.receive((uint8_t)client.read(), now);
  board.tick(now);
  if (board.tx_len()) {
    client.write(board.tx(), board.tx_len());
    board.clear_tx();
  }
  for (size_t h = 0; h < HEADS; ++h) show(h, board.lamp(h, now));
  delay(5);
}
